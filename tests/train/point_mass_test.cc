// End-to-end: training's DDPG + HER update (PolicyLearner::UpdatePolicy, the path every run takes)
// must learn a sparse-reward 2-D point-mass goal-reaching task, with nothing of Fetch in the way.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "cfgail/core/rng.h"
#include "cfgail/nn/blas.h"
#include "cfgail/rl/replay_buffer.h"
#include "cfgail/train/methods.h"
#include "cfgail/train/rollout.h"

namespace cfgail::train {
namespace {

// point mass in [-1, 1]^2: s = ag = position, a = velocity in [-1, 1]^2 times kStep, g uniform in
// the box; reward -1 unless ||ag - g|| < kThreshold, then 0
constexpr int kDim = 2, kT = 25;
constexpr double kStep = 0.2, kThreshold = 0.1;

void PointReward(const float* next_achieved, const float* goal, int n, float* reward) {
  for (int i = 0; i < n; ++i) {
    const float dx = next_achieved[2 * i] - goal[2 * i];
    const float dy = next_achieved[2 * i + 1] - goal[2 * i + 1];
    reward[i] = std::sqrt(dx * dx + dy * dy) < kThreshold ? 0.0f : -1.0f;
  }
}

// her with small networks, the horizon's discount and batches of 128
TrainConfig PointConfig() {
  TrainConfig c;
  c.method = Method::kHer;
  c.batch_size = 128;
  c.ddpg.hidden = {64, 64};
  c.ddpg.gamma = 1.0 - 1.0 / kT;
  return c;
}

struct PointMass {
  PointMass()
      : learner(MakeLearner(PointConfig(), {kDim, kDim, kDim}, PointReward)),
        buffer(kDim, kDim, kDim, kT, 2000, 1) {}

  // one episode; exploration as baselines: random action with prob 0.3, else pi + N(0, 0.2)
  data::Episode Run(bool explore) {
    data::Episode e;
    e.obs_dim = kDim, e.goal_dim = kDim, e.action_dim = kDim;
    env::GoalObservation obs;
    obs.observation = {rng.Uniform(-1, 1), rng.Uniform(-1, 1)};
    obs.desired_goal = {rng.Uniform(-1, 1), rng.Uniform(-1, 1)};
    for (int t = 0; t <= kT; ++t) {
      e.observations.insert(e.observations.end(), obs.observation.begin(), obs.observation.end());
      e.achieved_goals.insert(e.achieved_goals.end(), obs.observation.begin(),
                              obs.observation.end());
      e.desired_goals.insert(e.desired_goals.end(), obs.desired_goal.begin(),
                             obs.desired_goal.end());
      if (t == kT) break;
      const std::vector<double> action = learner->Policy().Act(obs);
      const bool random = explore && rng.Uniform01() < 0.3;
      for (int d = 0; d < kDim; ++d) {
        double a = random ? rng.Uniform(-1, 1) : action[d] + (explore ? rng.Normal(0, 0.2) : 0.0);
        a = std::clamp(a, -1.0, 1.0);
        e.actions.push_back(a);
        obs.observation[d] = std::clamp(obs.observation[d] + kStep * a, -1.0, 1.0);
      }
      e.rewards.push_back(-1.0);
    }
    const double dx = obs.observation[0] - obs.desired_goal[0];
    const double dy = obs.observation[1] - obs.desired_goal[1];
    e.rewards.back() = std::sqrt(dx * dx + dy * dy) < kThreshold ? 0.0 : -1.0;
    return e;
  }

  double Evaluate(int episodes) {
    int successes = 0;
    for (int i = 0; i < episodes; ++i) successes += Run(false).rewards.back() == 0.0;
    return static_cast<double>(successes) / episodes;
  }

  // baselines' cycle as training runs it: 2 exploring episodes stored and added to the
  // normalisers, then the policy update (40 batches, one target update)
  void Cycle() {
    for (int k = 0; k < 2; ++k) {
      const data::Episode e = Run(true);
      StoreEpisode(e, buffer);
      learner->Policy().UpdateNormalisers(e, rng);
    }
    learner->Policy().UpdatePolicy(buffer, nullptr);
  }

  std::unique_ptr<Learner> learner;
  rl::ReplayBuffer buffer;
  Rng rng{12345};
};

TEST(PointMassTest, HerUpdateReachesPointMassGoals) {
  nn::SetNumThreads(1);
  torch::manual_seed(0);
  const auto start = std::chrono::steady_clock::now();
  PointMass task;
  const double before = task.Evaluate(100);
  // epochs of 10 cycles until a 100-episode test passes 0.95, at most 30 epochs
  double rate = 0.0;
  int epoch = 0;
  for (; epoch < 30 && rate < 0.95; ++epoch) {
    for (int c = 0; c < 10; ++c) task.Cycle();
    rate = task.Evaluate(100);
  }
  const double final_rate = task.Evaluate(200);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("point mass: success %.2f before, %.3f after %d epochs (%.1f s)\n", before,
              final_rate, epoch, seconds);
  EXPECT_LE(before, 0.3);
  EXPECT_GE(final_rate, 0.9);
  // a bound on the work, not on wall-clock time (that lives in bench/)
  EXPECT_LE(epoch, 24);
}

}  // namespace
}  // namespace cfgail::train
