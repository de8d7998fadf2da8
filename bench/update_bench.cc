// BenchUpdate: updates/s of training's DDPG+HER update at batch 256 on one thread (float32 and
// bf16) with the time split of its phases, beside the update's matrix products alone (its ceiling);
// one whole training cycle of each method split into its phases, each beside its limit
// (cycle_bench.cc); and the batch-1 actor inference time.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "bench/bench.h"
#include "bench/cycle_products.h"
#include "bench/matmul_limits.h"
#include "cfgail/core/phase_times.h"
#include "cfgail/core/rng.h"
#include "cfgail/data/episode.h"
#include "cfgail/nn/blas.h"
#include "cfgail/nn/mlp.h"
#include "cfgail/rl/ddpg.h"
#include "cfgail/rl/replay_buffer.h"
#include "cfgail/train/config.h"
#include "cfgail/train/methods.h"
#include "cfgail/train/rollout.h"

namespace cfgail::bench {
namespace {

using Clock = std::chrono::steady_clock;

// FetchPush shapes (the default config is the baselines schedule: 40 batches of 256, then one
// target update)
constexpr int kObs = 25, kGoal = 3, kAction = 4, kHorizon = 50;

// median time of one call of `f` in microseconds: `repeats` rounds of `calls` calls
double MedianCallUs(const std::function<void()>& f, int repeats, int calls) {
  std::vector<double> us;
  for (int r = 0; r < repeats; ++r) {
    const auto start = Clock::now();
    for (int i = 0; i < calls; ++i) f();
    us.push_back(1e6 * std::chrono::duration<double>(Clock::now() - start).count() / calls);
  }
  return Median(us);
}

// Fetch's sparse reward: 0 within 5 cm of the goal, else -1
void FetchReward(const float* next_achieved, const float* goal, int n, float* reward) {
  for (int i = 0; i < n; ++i) {
    double sq = 0.0;
    for (int d = 0; d < kGoal; ++d) {
      const double diff = next_achieved[i * kGoal + d] - goal[i * kGoal + d];
      sq += diff * diff;
    }
    reward[i] = std::sqrt(sq) < 0.05 ? 0.0f : -1.0f;
  }
}

// `episodes` random episodes of FetchPush shapes in `buffer`, each also added to the learner's
// normalisers as training adds them (goals HER-relabelled)
void FillRandom(train::PolicyLearner& learner, rl::ReplayBuffer& buffer, int episodes) {
  Rng rng(7);
  data::Episode e;
  e.obs_dim = kObs, e.goal_dim = kGoal, e.action_dim = kAction;
  e.observations.resize((kHorizon + 1) * kObs);
  e.achieved_goals.resize((kHorizon + 1) * kGoal);
  e.desired_goals.resize((kHorizon + 1) * kGoal);
  e.actions.resize(kHorizon * kAction);
  e.rewards.assign(kHorizon, -1.0);
  for (int i = 0; i < episodes; ++i) {
    for (auto* v : {&e.observations, &e.achieved_goals, &e.desired_goals, &e.actions}) {
      for (double& x : *v) x = rng.Uniform(-1, 1);
    }
    train::StoreEpisode(e, buffer);
    learner.UpdateNormalisers(e, rng);
  }
}

// the 'her' rows: the policy update of training itself (PolicyLearner::UpdatePolicy: 40 batches of
// sampling with HER relabelling, normalised rows, DDPG's actor and critic steps, then the
// targets) on random FetchPush-shaped data, its time per update split into training's phases
Json BenchHer(const BenchOptions& options, const rl::DdpgConfig& ddpg) {
  train::TrainConfig config;
  config.method = train::Method::kHer;
  config.ddpg = ddpg;
  const std::unique_ptr<train::Learner> learner =
      train::MakeLearner(config, {kObs, kGoal, kAction}, FetchReward);
  rl::ReplayBuffer buffer(kObs, kGoal, kAction, kHorizon, 1000, 1);
  FillRandom(learner->Policy(), buffer, 1000);
  const double round_seconds = options.seconds / std::max(1, options.repeats);
  std::vector<double> update_ms;
  std::map<std::string, std::vector<double>> phase_ms;
  for (int r = 0; r < options.repeats; ++r) {
    PhaseTimes times;
    PhaseTimes* previous = InstallPhaseTimes(&times);
    long updates = 0;
    const auto start = Clock::now();
    while (updates == 0 ||
           std::chrono::duration<double>(Clock::now() - start).count() < round_seconds) {
      learner->Policy().UpdatePolicy(buffer, nullptr);
      updates += config.updates_per_cycle;
    }
    const double wall_ms = 1e3 * std::chrono::duration<double>(Clock::now() - start).count();
    InstallPhaseTimes(previous);
    update_ms.push_back(wall_ms / updates);
    double covered_ms = 0.0;
    for (const auto& [phase, total] : times.Totals()) {
      phase_ms[phase].push_back(1e3 * total.seconds / updates);
      covered_ms += 1e3 * total.seconds;
    }
    phase_ms["other"].push_back((wall_ms - covered_ms) / updates);
  }
  Json split = Json::object();
  for (const auto& [phase, values] : phase_ms) split[phase] = Median(values);
  return Json{{"updates_per_s", 1e3 / Median(update_ms)},
              {"split_ms", split},
              {"batch", config.batch_size},
              {"targets_every", config.updates_per_cycle}};
}

// the 'matmul limit' rows: updates/s if an update were its matrix products only
Json BenchMatmulLimit(const BenchOptions& options, const rl::DdpgConfig& config) {
  const NetShape actor = MakeNetShape(kObs + kGoal, config.hidden, kAction, config.bf16_matmul);
  const NetShape critic =
      MakeNetShape(kObs + kGoal + kAction, config.hidden, 1, config.bf16_matmul);
  const int batch = train::TrainConfig{}.batch_size;
  std::vector<Product> products = DdpgActorStep(actor, critic, batch);
  const std::vector<Product> critic_step = DdpgCriticStep(actor, critic, batch);
  products.insert(products.end(), critic_step.begin(), critic_step.end());
  ProductTimer timer(options.repeats, options.seconds / std::max(1, options.repeats) / 20);
  const double ms = 1e3 * timer.Seconds(products);
  return Json{{"updates_per_s", 1e3 / ms},
              {"split_ms", {{"matmuls", ms}}},
              {"gflop_per_update", Gflop(products)},
              {"gflop_per_s", Gflop(products) / (1e-3 * ms)}};
}

}  // namespace

Json BenchUpdate(const BenchOptions& options) {
  // one thread, fixed seed, the baselines networks (3 x 256) on FetchPush shapes
  nn::SetNumThreads(1);
  torch::manual_seed(0);
  Json methods = Json::object();
  // the bf16 rows: where bfloat16 products are native, or when asked for (options.bf16)
  const nn::Bf16Products& path = nn::Bf16ProductPath();
  const bool with_bf16 = options.bf16 == "on" || (options.bf16 == "auto" && path.native);
  methods["her"] = BenchHer(options, rl::DdpgConfig{});
  methods["her matmul limit"] = BenchMatmulLimit(options, rl::DdpgConfig{});
  if (with_bf16) {
    // the same update with bfloat16 hidden-layer matmuls (ddpg.bf16_matmul), and its products
    // alone: the ceiling of each row
    rl::DdpgConfig bf16;
    bf16.bf16_matmul = true;
    methods["her bf16"] = BenchHer(options, bf16);
    methods["her bf16 matmul limit"] = BenchMatmulLimit(options, bf16);
  }
  // whole cycles of each method split into their phases, in float32 (and with bf16=true)
  Json cycles = Json::object();
  for (const std::string method : {"her", "goalgail", "cf-goalgail"}) {
    cycles[method] = BenchCycle(options, method, {});
    if (with_bf16) {
      cycles[method + " bf16"] =
          BenchCycle(options, method, {"bf16=true", "allow_emulated_bf16=true"});
    }
  }
  // batch-1 actor inference: the cached-weight ActOne and LibTorch's own forward
  rl::Ddpg agent(kObs + kGoal, kObs + kGoal, kAction, rl::DdpgConfig{});
  std::vector<float> in(kObs + kGoal, 0.1f), out(kAction);
  const double act_one_us =
      MedianCallUs([&] { agent.ActOne(in.data(), out.data()); }, options.repeats, 2000);
  const auto input = torch::full({1, kObs + kGoal}, 0.1f);
  torch::InferenceMode inference;
  const double act_torch_us = MedianCallUs([&] { agent.Act(input); }, options.repeats, 2000);
  Json result = {{"methods", methods},          {"cycles", cycles},
                 {"act_one_us", act_one_us},    {"act_torch_us", act_torch_us},
                 {"blas_core", nn::BlasCore()}, {"bf16_products", path.text}};
  if (!with_bf16) {
    result["bf16_skipped"] = options.bf16 == "off" ? "--bf16 off"
                                                   : "bfloat16 products are " + path.text +
                                                         " (--bf16 on measures them anyway)";
  }
  return result;
}

}  // namespace cfgail::bench
