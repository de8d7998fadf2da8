// BenchCycle: where one training cycle of a method goes. A real run of the method on FetchPush
// (its default config, 10 recorded demos, 20 SCM pretraining iterations instead of 2000 since
// pretraining happens once and is not timed) trains one warm-up epoch, then `repeats` epochs of
// `seconds` cycles each (at least one) with a PhaseTimes installed. Each phase's time per cycle
// (median over the repeats) stands beside its limit: the time of its matrix products alone
// (bench/cycle_products.h), plus for rollouts the raw mj_step time of the same steps.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>

#include "bench/bench.h"
#include "bench/cycle_products.h"
#include "cfgail/core/phase_times.h"
#include "cfgail/env/goal_env.h"
#include "cfgail/run/trainer.h"

namespace cfgail::bench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr train::AgentDims kPushDims{25, 3, 4};
constexpr int kDefaultCycles = 50;  // cycles per epoch of the default config

bool IsEpochPhase(const std::string& phase) { return phase.rfind("epoch/", 0) == 0; }

// a temporary run directory, removed with this object
struct TempRun {
  explicit TempRun(const std::string& name)
      : dir(fs::temp_directory_path() / ("cfgail-bench-" + std::to_string(getpid()) + "-" + name)) {
    fs::remove_all(dir);
  }
  ~TempRun() {
    std::error_code ignored;
    fs::remove_all(dir, ignored);
  }
  fs::path dir;
};

}  // namespace

Json BenchCycle(const BenchOptions& options, const std::string& method,
                const std::vector<std::string>& overrides) {
  // the method's default config on FetchPush, sized for the bench
  const int cycles = std::max(1, static_cast<int>(std::lround(options.seconds)));
  const int repeats = std::max(1, options.repeats);
  Json j = {{"env", "FetchPush"}, {"method", method}, {"epochs", 1 + repeats}, {"cycles", cycles}};
  for (const std::string& o : overrides) train::ApplyOverride(j, o);
  train::ApplyOverride(j, "scm.pretrain_iterations=20");
  const train::TrainConfig config = train::TrainConfig::FromJson(j);

  // a warm-up epoch, then each repeat one epoch with its phases timed
  TempRun run(method + (overrides.empty() ? "" : "-variant"));
  auto trainer = run::Trainer::Create(config, run.dir, "cfgail bench update");
  trainer->Train(1, /*quiet=*/true);
  std::map<std::string, std::vector<double>> phase_ms;  // per cycle; epoch/ phases per epoch
  std::vector<double> cycle_ms;
  for (int r = 0; r < repeats; ++r) {
    PhaseTimes times;
    PhaseTimes* previous = InstallPhaseTimes(&times);
    const auto start = Clock::now();
    trainer->Train(1, true);
    const double wall_ms = 1e3 * std::chrono::duration<double>(Clock::now() - start).count();
    InstallPhaseTimes(previous);
    // the cycle: everything but the epoch's phases; what no phase covers is "other"
    double epoch_ms = 0.0, covered_ms = 0.0;
    for (const auto& [phase, total] : times.Totals()) {
      const double ms = 1e3 * total.seconds;
      (IsEpochPhase(phase) ? epoch_ms : covered_ms) += ms;
      phase_ms[phase].push_back(IsEpochPhase(phase) ? ms : ms / cycles);
    }
    phase_ms["other"].push_back((wall_ms - epoch_ms - covered_ms) / cycles);
    cycle_ms.push_back((wall_ms - epoch_ms) / cycles);
  }

  // each phase beside its limit
  const int horizon = env::MakeEnv(config.env)->MaxEpisodeSteps();
  const auto products = CycleProducts(config, kPushDims, horizon);
  ProductTimer timer(5, 0.002);
  const double raw_step_ms = 1e3 / RawStepsPerSecond(config.env, 0.5);
  const std::map<std::string, double> physics_steps = {
      {"rollouts", 1.0 * horizon * config.episodes_per_cycle},
      {"epoch/test_episodes", 1.0 * horizon * config.test_episodes}};
  const double cycle = Median(cycle_ms);
  double epoch_ms = kDefaultCycles * cycle;  // an epoch of the default config
  for (const auto& [phase, values] : phase_ms) {
    if (IsEpochPhase(phase)) epoch_ms += Median(values);
  }
  Json phases = Json::object(), epoch_phases = Json::object();
  double limit_ms = 0.0;
  for (const auto& [phase, values] : phase_ms) {
    const double ms = Median(values);
    Json row = {{"ms", ms}};
    const auto p = products.find(phase);
    const auto steps = physics_steps.find(phase);
    if (p != products.end() || steps != physics_steps.end()) {
      const double limit = (p != products.end() ? 1e3 * timer.Seconds(p->second) : 0.0) +
                           (steps != physics_steps.end() ? steps->second * raw_step_ms : 0.0);
      row["gflop"] = p != products.end() ? Gflop(p->second) : 0.0;
      row["limit_ms"] = limit;
      row["limit_ratio"] = limit / ms;
      if (!IsEpochPhase(phase)) limit_ms += limit;
    }
    if (IsEpochPhase(phase)) {
      row["share_of_epoch"] = ms / epoch_ms;
      epoch_phases[phase] = row;
    } else {
      row["share"] = ms / cycle;
      phases[phase] = row;
    }
  }
  return Json{{"cycle_ms", cycle},
              {"limit_ms", limit_ms},
              {"limit_ratio", limit_ms / cycle},
              {"cycles", cycles},
              {"repeats", repeats},
              {"phases", phases},
              {"epoch_phases", epoch_phases},
              {"epoch_s_at_50_cycles", 1e-3 * epoch_ms}};
}

}  // namespace cfgail::bench
