// BenchUpdate: updates/s of one DDPG+HER update at batch 256 on one thread (float32 and bf16)
// with the time split of its parts, beside the update's matrix products alone (its ceiling); one
// whole training cycle of each method split into its phases, each beside its limit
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
#include "cfgail/core/rng.h"
#include "cfgail/nn/blas.h"
#include "cfgail/nn/mlp.h"
#include "cfgail/nn/normaliser.h"
#include "cfgail/rl/ddpg.h"
#include "cfgail/rl/replay_buffer.h"
#include "cfgail/train/config.h"

namespace cfgail::bench {
namespace {

using Clock = std::chrono::steady_clock;

// FetchPush shapes and the baselines schedule: 40 batches of 256, then one target update
constexpr int kObs = 25, kGoal = 3, kAction = 4, kHorizon = 50, kBatch = 256;
constexpr int kUpdatesPerTargets = 40;

// Times named phases of a repeated unit of work: Time(name, f) runs f and adds its duration to
// the phase; EndRound(units) closes a repeat. Results are per unit, median over repeats, in ms.
class PhaseTimer {
 public:
  template <typename F>
  auto Time(const std::string& phase, F&& f) {
    const auto start = Clock::now();
    struct Stop {
      PhaseTimer* timer;
      const std::string& phase;
      Clock::time_point start;
      ~Stop() {
        timer->round_[phase] += std::chrono::duration<double>(Clock::now() - start).count();
      }
    } stop{this, phase, start};
    return f();
  }

  void EndRound(long units) {
    double total = 0.0;
    for (const auto& [phase, seconds] : round_) {
      rounds_[phase].push_back(1e3 * seconds / units);
      total += seconds;
    }
    totals_.push_back(1e3 * total / units);
    round_.clear();
  }

  Json SplitMs() const {
    Json split = Json::object();
    for (const auto& [phase, values] : rounds_) split[phase] = Median(values);
    return split;
  }
  double TotalMs() const { return Median(totals_); }

 private:
  std::map<std::string, double> round_;
  std::map<std::string, std::vector<double>> rounds_;
  std::vector<double> totals_;
};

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

// a buffer of `episodes` random episodes of FetchPush shapes, and normalisers fitted to it
struct RandomData {
  explicit RandomData(int episodes) : buffer(kObs, kGoal, kAction, kHorizon, episodes, 1) {
    Rng rng(7);
    std::vector<float> obs((kHorizon + 1) * kObs), ag((kHorizon + 1) * kGoal);
    std::vector<float> goals(kHorizon * kGoal), actions(kHorizon * kAction);
    for (int e = 0; e < episodes; ++e) {
      for (auto* v : {&obs, &ag, &goals, &actions}) {
        for (float& x : *v) x = static_cast<float>(rng.Uniform(-1, 1));
      }
      buffer.StoreEpisode(obs.data(), ag.data(), goals.data(), actions.data());
      obs_norm.Update(obs.data(), kHorizon + 1);
      goal_norm.Update(goals.data(), kHorizon);
    }
  }
  rl::ReplayBuffer buffer;
  nn::Normaliser obs_norm{kObs}, goal_norm{kGoal};
};

// the 'her' row: sample + HER relabel, normalise into tensors, actor and critic steps, targets
Json BenchHer(const BenchOptions& options, RandomData& data, rl::Ddpg& agent) {
  PhaseTimer timer;
  const double round_seconds = options.seconds / std::max(1, options.repeats);
  for (int r = 0; r < options.repeats; ++r) {
    long updates = 0;
    const auto start = Clock::now();
    while (updates == 0 ||
           std::chrono::duration<double>(Clock::now() - start).count() < round_seconds) {
      for (int u = 0; u < kUpdatesPerTargets; ++u, ++updates) {
        const auto transitions =
            timer.Time("sampling", [&] { return data.buffer.Sample(kBatch, 0.8, FetchReward); });
        const auto batch = timer.Time("batch_tensors", [&] {
          return rl::MakeHerBatch(transitions, data.obs_norm, data.goal_norm);
        });
        rl::DdpgMetrics metrics;
        timer.Time("actor", [&] { agent.StepActor(batch, metrics); });
        timer.Time("critic", [&] { agent.StepCritic(batch, metrics); });
      }
      timer.Time("targets", [&] { agent.UpdateTargets(); });
    }
    timer.EndRound(updates);
  }
  return Json{{"updates_per_s", 1e3 / timer.TotalMs()},
              {"split_ms", timer.SplitMs()},
              {"batch", kBatch},
              {"targets_every", kUpdatesPerTargets}};
}

// the 'matmul limit' rows: updates/s if an update were its matrix products only
Json BenchMatmulLimit(const BenchOptions& options, const rl::DdpgConfig& config) {
  const NetShape actor = MakeNetShape(kObs + kGoal, config.hidden, kAction, config.bf16_matmul);
  const NetShape critic =
      MakeNetShape(kObs + kGoal + kAction, config.hidden, 1, config.bf16_matmul);
  std::vector<Product> products = DdpgActorStep(actor, critic, kBatch);
  const std::vector<Product> critic_step = DdpgCriticStep(actor, critic, kBatch);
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
  RandomData data(1000);
  rl::Ddpg agent(kObs + kGoal, kObs + kGoal, kAction, rl::DdpgConfig{});
  Json methods = Json::object();
  // the bf16 rows: where bfloat16 products are native, or when asked for (options.bf16)
  const nn::Bf16Products& path = nn::Bf16ProductPath();
  const bool with_bf16 = options.bf16 == "on" || (options.bf16 == "auto" && path.native);
  methods["her"] = BenchHer(options, data, agent);
  methods["her matmul limit"] = BenchMatmulLimit(options, rl::DdpgConfig{});
  if (with_bf16) {
    // the same update with bfloat16 hidden-layer matmuls (ddpg.bf16_matmul), and its products
    // alone: the ceiling of each row
    rl::DdpgConfig bf16;
    bf16.bf16_matmul = true;
    rl::Ddpg bf16_agent(kObs + kGoal, kObs + kGoal, kAction, bf16);
    methods["her bf16"] = BenchHer(options, data, bf16_agent);
    methods["her bf16 matmul limit"] = BenchMatmulLimit(options, bf16);
  }
  // whole cycles of each method split into their phases, in float32 (and with bf16=true)
  Json cycles = Json::object();
  for (const std::string method : {"her", "goalgail", "cf-goalgail"}) {
    cycles[method] = BenchCycle(options, method, {});
    if (with_bf16) {
      cycles[method + " bf16"] = BenchCycle(options, method, {"bf16=true", "allow_emulated_bf16=true"});
    }
  }
  // batch-1 actor inference: the cached-weight ActOne and LibTorch's own forward
  std::vector<float> in(kObs + kGoal, 0.1f), out(kAction);
  const double act_one_us =
      MedianCallUs([&] { agent.ActOne(in.data(), out.data()); }, options.repeats, 2000);
  const auto input = torch::full({1, kObs + kGoal}, 0.1f);
  torch::InferenceMode inference;
  const double act_torch_us = MedianCallUs([&] { agent.Act(input); }, options.repeats, 2000);
  Json result = {{"methods", methods},
                 {"cycles", cycles},
                 {"act_one_us", act_one_us},
                 {"act_torch_us", act_torch_us},
                 {"blas_core", nn::BlasCore()},
                 {"bf16_products", path.text}};
  if (!with_bf16) {
    result["bf16_skipped"] = options.bf16 == "off" ? "--bf16 off"
                                                   : "bfloat16 products are " + path.text +
                                                         " (--bf16 on measures them anyway)";
  }
  return result;
}

}  // namespace cfgail::bench
