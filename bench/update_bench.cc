// BenchUpdate: updates/s of one training update per method at batch 256 on one thread, with the
// time split of its phases, beside the update's matrix products alone (its ceiling), and the
// batch-1 actor inference time. Rows for further methods are added as functions like BenchHer
// that time their phases with a PhaseTimer.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "bench/bench.h"
#include "cfgail/core/rng.h"
#include "cfgail/nn/blas.h"
#include "cfgail/nn/mlp.h"
#include "cfgail/nn/normaliser.h"
#include "cfgail/rl/ddpg.h"
#include "cfgail/rl/replay_buffer.h"
#include "cfgail/train/agent.h"
#include "cfgail/train/config.h"

namespace cfgail::bench {
namespace {

using Clock = std::chrono::steady_clock;

// FetchPush shapes and the baselines schedule: 40 batches of 256, then one target update
constexpr int kObs = 25, kGoal = 3, kAction = 4, kHorizon = 50, kBatch = 256;
constexpr int kUpdatesPerTargets = 40;

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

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

// One full training cycle of a method through train::Agent (SCM finetuning, D updates with
// counterfactuals, 40 DDPG updates, targets), on random FetchPush-shaped data with 10 expert
// episodes, with the time of each of Algorithm 1's update steps. updates_per_s counts DDPG
// updates, so the rows compare whole methods.
Json BenchMethodCycle(const BenchOptions& options, const std::string& method, RandomData& data,
                      rl::ReplayBuffer& expert) {
  train::TrainConfig config;
  config.method = train::ParseMethod(method);
  train::Agent agent(config, {kObs, kGoal, kAction}, FetchReward);
  rl::ReplayBuffer* demos = config.UsesDemos() ? &expert : nullptr;
  Rng rng(3);
  const char* const steps[] = {"scm", "discriminator", "policy"};
  std::vector<double> cycle_ms;
  std::map<std::string, std::vector<double>> step_ms;
  const double round_seconds = options.seconds / std::max(1, options.repeats);
  for (int r = 0; r < options.repeats; ++r) {
    int cycles = 0;
    double step_s[3] = {0.0, 0.0, 0.0};
    const auto start = Clock::now();
    // Algorithm 1's update steps of one cycle, each timed
    auto timed = [&](int step, auto&& run) {
      const auto t0 = Clock::now();
      run();
      step_s[step] += std::chrono::duration<double>(Clock::now() - t0).count();
    };
    while (cycles == 0 || std::chrono::duration<double>(Clock::now() - start).count() < round_seconds) {
      timed(0, [&] { agent.FinetuneScm(data.buffer, demos); });
      timed(1, [&] { agent.UpdateDiscriminator(data.buffer, demos, rng); });
      timed(2, [&] { agent.UpdatePolicy(data.buffer, demos); });
      ++cycles;
    }
    cycle_ms.push_back(1e3 * std::chrono::duration<double>(Clock::now() - start).count() / cycles);
    for (int k = 0; k < 3; ++k) step_ms[steps[k]].push_back(1e3 * step_s[k] / cycles);
  }
  const double ms = Median(cycle_ms);
  Json split = {{"cycle", ms}};
  for (const char* step : steps) split[step] = Median(step_ms[step]);
  return Json{{"updates_per_s", 1e3 * config.updates_per_cycle / ms},
              {"split_ms", split},
              {"ddpg_updates_per_cycle", config.updates_per_cycle},
              {"d_updates_per_cycle", method == "her" ? 0 : config.discriminator.updates_per_cycle},
              {"scm_updates_per_cycle", method == "cf-goalgail" ? config.scm.updates_per_cycle : 0}};
}

// The matrix products of one DDPG update alone (FetchPush shapes, batch 256, the hidden widths
// of `hidden`): the ceiling of an update that also does elementwise work, casts and Adam. Each
// product is [m, k] x [k, n]; the hidden layers' products run in bfloat16 when `bf16` (as under
// ddpg.bf16_matmul), the output layers' in float32.
struct Matmul {
  int64_t m, k, n;
  bool bf16;
};

std::vector<Matmul> UpdateMatmuls(const std::vector<int>& hidden, bool bf16) {
  const int64_t b = kBatch;
  std::vector<Matmul> products;
  // a network's layer widths in, hidden..., out: layer i maps w[i] to w[i + 1]; all but the last
  // (output) layer run in bfloat16 under `bf16`
  auto widths = [&](int64_t in, int64_t out) {
    std::vector<int64_t> w{in};
    w.insert(w.end(), hidden.begin(), hidden.end());
    w.push_back(out);
    return w;
  };
  const auto actor = widths(kObs + kGoal, kAction), critic = widths(kObs + kGoal + kAction, 1);
  const int last = static_cast<int>(hidden.size());  // the output layer's index
  auto forward = [&](const std::vector<int64_t>& w) {
    for (int i = 0; i <= last; ++i) products.push_back({b, w[i], w[i + 1], bf16 && i < last});
  };
  // gradients of the layers' inputs, from the output back (to the network's input if asked)
  auto input_grads = [&](const std::vector<int64_t>& w, bool to_network_input) {
    for (int i = last; i >= (to_network_input ? 0 : 1); --i) {
      products.push_back({b, w[i + 1], w[i], bf16 && i < last});
    }
  };
  // gradients of the weights, dW = dY^T X, from the output back
  auto weight_grads = [&](const std::vector<int64_t>& w) {
    for (int i = last; i >= 0; --i) products.push_back({w[i + 1], b, w[i], bf16 && i < last});
  };
  // actor step: pi(s), Q(s, pi(s)), dQ/da back through the critic, the actor's backward
  forward(actor), forward(critic), input_grads(critic, true);
  input_grads(actor, false), weight_grads(actor);
  // critic step: pi'(s'), Q'(s', pi'(s')), Q(s, a), the critic's backward
  forward(actor), forward(critic), forward(critic);
  input_grads(critic, false), weight_grads(critic);
  return products;
}

// the 'matmul limit' rows: updates/s if an update were its matrix products only
Json BenchMatmulLimit(const BenchOptions& options, const rl::DdpgConfig& config) {
  const auto products = UpdateMatmuls(config.hidden, config.bf16_matmul);
  std::vector<std::pair<torch::Tensor, torch::Tensor>> operands;
  double flop = 0.0;
  for (const auto& p : products) {
    const auto dtype = p.bf16 ? torch::kBFloat16 : torch::kFloat32;
    operands.emplace_back(torch::randn({p.m, p.k}).to(dtype), torch::randn({p.k, p.n}).to(dtype));
    flop += 2.0 * p.m * p.k * p.n;
  }
  auto update = [&] {
    for (const auto& [a, b] : operands) torch::mm(a, b);
  };
  const int calls = std::max(1, static_cast<int>(options.seconds / options.repeats / 0.01));
  const double ms = 1e-3 * MedianCallUs(update, options.repeats, calls);
  return Json{{"updates_per_s", 1e3 / ms},
              {"split_ms", {{"matmuls", ms}}},
              {"gflop_per_update", 1e-9 * flop},
              {"gflop_per_s", 1e-6 * flop / ms}};
}

}  // namespace

Json BenchUpdate(const BenchOptions& options) {
  // one thread, fixed seed, the baselines networks (3 x 256) on FetchPush shapes
  nn::SetNumThreads(1);
  torch::manual_seed(0);
  RandomData data(1000);
  rl::Ddpg agent(kObs + kGoal, kObs + kGoal, kAction, rl::DdpgConfig{});
  Json methods = Json::object();
  methods["her"] = BenchHer(options, data, agent);
  // the same update with bfloat16 hidden-layer matmuls (ddpg.bf16_matmul)
  rl::DdpgConfig bf16;
  bf16.bf16_matmul = true;
  rl::Ddpg bf16_agent(kObs + kGoal, kObs + kGoal, kAction, bf16);
  methods["her bf16"] = BenchHer(options, data, bf16_agent);
  // the same updates' matrix products alone, the ceiling of the two rows above
  methods["her matmul limit"] = BenchMatmulLimit(options, rl::DdpgConfig{});
  methods["her bf16 matmul limit"] = BenchMatmulLimit(options, bf16);
  // whole cycles of each method, relative to the same cycle of her
  RandomData expert(10);
  for (const std::string method : {"her", "goalgail", "cf-goalgail"}) {
    methods[method + " cycle"] = BenchMethodCycle(options, method, data, expert.buffer);
  }
  // batch-1 actor inference: the cached-weight ActOne and LibTorch's own forward
  std::vector<float> in(kObs + kGoal, 0.1f), out(kAction);
  const double act_one_us =
      MedianCallUs([&] { agent.ActOne(in.data(), out.data()); }, options.repeats, 2000);
  const auto input = torch::full({1, kObs + kGoal}, 0.1f);
  torch::InferenceMode inference;
  const double act_torch_us = MedianCallUs([&] { agent.Act(input); }, options.repeats, 2000);
  return Json{{"methods", methods},
              {"act_one_us", act_one_us},
              {"act_torch_us", act_torch_us},
              {"blas_core", nn::BlasCore()}};
}

}  // namespace cfgail::bench
