// End-to-end: DDPG + HER must learn a sparse-reward 2-D point-mass goal-reaching task.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "cfgail/core/rng.h"
#include "cfgail/nn/mlp.h"
#include "cfgail/nn/normaliser.h"
#include "cfgail/rl/ddpg.h"
#include "cfgail/rl/replay_buffer.h"

namespace cfgail::rl {
namespace {

// point mass in [-1, 1]^2: s = ag = position, a = velocity in [-1, 1]^2 times kStep, g uniform in
// the box; reward -1 unless ||ag - g|| < kThreshold, then 0
constexpr int kDim = 2, kT = 25;
constexpr float kStep = 0.2f, kThreshold = 0.1f;

void PointReward(const float* next_achieved, const float* goal, int n, float* reward) {
  for (int i = 0; i < n; ++i) {
    const float dx = next_achieved[2 * i] - goal[2 * i];
    const float dy = next_achieved[2 * i + 1] - goal[2 * i + 1];
    reward[i] = std::sqrt(dx * dx + dy * dy) < kThreshold ? 0.0f : -1.0f;
  }
}

struct Rollout {
  std::vector<float> obs, goals, actions;  // obs doubles as achieved goals
  bool success = false;
};

struct Learner {
  Learner() : agent(2 * kDim, 2 * kDim, kDim, Config()), buffer(kDim, kDim, kDim, kT, 2000, 1) {}

  static DdpgConfig Config() {
    DdpgConfig c;
    c.hidden = {64, 64};
    c.gamma = 1.0 - 1.0 / kT;
    return c;
  }

  // one episode; exploration as baselines: random action with prob 0.3, else pi + N(0, 0.2)
  Rollout Run(bool explore) {
    Rollout r;
    float pos[kDim], goal[kDim];
    for (int d = 0; d < kDim; ++d) {
      pos[d] = static_cast<float>(rng.Uniform(-1, 1));
      goal[d] = static_cast<float>(rng.Uniform(-1, 1));
    }
    for (int t = 0; t <= kT; ++t) {
      r.obs.insert(r.obs.end(), pos, pos + kDim);
      if (t == kT) break;
      float in[2 * kDim], action[kDim];
      obs_norm.Normalise(pos, 1, in);
      goal_norm.Normalise(goal, 1, in + kDim);
      agent.ActOne(in, action);
      const bool random = explore && rng.Uniform01() < 0.3;
      for (int d = 0; d < kDim; ++d) {
        float a = random ? static_cast<float>(rng.Uniform(-1, 1))
                         : action[d] + (explore ? static_cast<float>(rng.Normal(0, 0.2)) : 0.0f);
        a = std::clamp(a, -1.0f, 1.0f);
        r.actions.push_back(a);
        r.goals.push_back(goal[d]);
        pos[d] = std::clamp(pos[d] + kStep * a, -1.0f, 1.0f);
      }
    }
    float reward;
    PointReward(pos, goal, 1, &reward);
    r.success = reward == 0.0f;
    return r;
  }

  double Evaluate(int episodes) {
    int successes = 0;
    for (int i = 0; i < episodes; ++i) successes += Run(false).success;
    return static_cast<double>(successes) / episodes;
  }

  // baselines' cycle: 2 exploring episodes stored, 40 batches, one target update
  void Cycle() {
    for (int e = 0; e < 2; ++e) {
      const Rollout r = Run(true);
      buffer.StoreEpisode(r.obs.data(), r.obs.data(), r.goals.data(), r.actions.data());
      obs_norm.Update(r.obs.data(), kT + 1);
      goal_norm.Update(r.goals.data(), kT);
      goal_norm.Update(r.obs.data(), kT + 1);
    }
    for (int b = 0; b < 40; ++b) {
      agent.Update(MakeHerBatch(buffer.Sample(128, 0.8, PointReward), obs_norm, goal_norm));
    }
    agent.UpdateTargets();
  }

  Ddpg agent;
  ReplayBuffer buffer;
  nn::Normaliser obs_norm{kDim}, goal_norm{kDim};
  Rng rng{12345};
};

TEST(LearningTest, HerDdpgReachesPointMassGoals) {
  nn::SetNumThreads(1);
  torch::manual_seed(0);
  const auto start = std::chrono::steady_clock::now();
  Learner learner;
  const double before = learner.Evaluate(100);
  // epochs of 10 cycles until a 100-episode test passes 0.95, at most 30 epochs
  double rate = 0.0;
  int epoch = 0;
  for (; epoch < 30 && rate < 0.95; ++epoch) {
    for (int c = 0; c < 10; ++c) learner.Cycle();
    rate = learner.Evaluate(100);
  }
  const double final_rate = learner.Evaluate(200);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("point mass: success %.2f before, %.3f after %d epochs (%.1f s)\n", before,
              final_rate, epoch, seconds);
  EXPECT_GE(final_rate, 0.9);
  // a bound on the work, not on wall-clock time (that lives in bench/): 16 epochs measured
  EXPECT_LE(epoch, 24);
}

}  // namespace
}  // namespace cfgail::rl
