// BenchEnv: env steps/s of each Fetch task with its scripted expert acting, beside the limit of
// 20 raw mj_step calls from the very states the env stepped from, measured in the same run.
// Only Step and the raw calls are timed, one step after the other: Reset, the expert's Act (the
// Slide expert's strike planning included) and the snapshots taken for the limit are not.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include "bench.h"
#include "cfgail/env/fetch_env.h"
#include "cfgail/expert/policy.h"

namespace cfgail::bench {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point from) {
  return std::chrono::duration<double>(Clock::now() - from).count();
}

// One measurement: env steps/s over whole episodes (at least one) for `seconds`, and the raw
// limit from the state each step started from, timed right after that step so that both see
// the same load of the machine.
struct Rates {
  double env_steps_per_s;
  double limit_steps_per_s;
};

Rates MeasureOnce(env::FetchEnv& fetch, expert::Policy& expert, double seconds, uint64_t& seed) {
  const mjModel* model = fetch.Model();
  mjData* data = fetch.Data();
  const int substeps = fetch.Task().n_substeps;
  double step_time = 0.0, raw_time = 0.0;
  int steps = 0;
  const auto start = Clock::now();
  while (steps == 0 || Seconds(start) < seconds) {
    env::GoalObservation obs = fetch.Reset(seed++);
    expert.Reset();
    for (int t = 0; t < fetch.MaxEpisodeSteps(); ++t, ++steps) {
      const std::vector<double> action = expert.Act(obs);
      // the env step
      const env::FetchEnv::Snapshot before = fetch.SaveSnapshot();
      const auto step_start = Clock::now();
      obs = fetch.Step(action).obs;
      step_time += Seconds(step_start);
      // the limit: n_substeps raw mj_step calls from the same state, then back to the episode
      const env::FetchEnv::Snapshot after = fetch.SaveSnapshot();
      fetch.RestoreSnapshot(before);
      const auto raw_start = Clock::now();
      for (int i = 0; i < substeps; ++i) mj_step(model, data);
      raw_time += Seconds(raw_start);
      fetch.RestoreSnapshot(after);
    }
  }
  return {steps / step_time, steps / raw_time};
}

}  // namespace

double RawStepsPerSecond(const std::string& task, double seconds) {
  env::FetchEnv fetch(env::FetchTaskByName(task));
  std::unique_ptr<expert::Policy> expert = expert::MakeExpert(fetch);
  uint64_t seed = 0;
  return MeasureOnce(fetch, *expert, seconds, seed).limit_steps_per_s;
}

Json BenchEnv(const BenchOptions& options) {
  Json tasks = Json::object();
  for (const std::string& name : env::EnvNames()) {
    env::FetchEnv fetch(env::FetchTaskByName(name));
    std::unique_ptr<expert::Policy> expert = expert::MakeExpert(fetch);
    // repeat and take the medians of the env rate, the limit and their ratio
    std::vector<double> env_rates, limit_rates, ratios;
    const int repeats = std::max(1, options.repeats);
    uint64_t seed = 0;
    for (int r = 0; r < repeats; ++r) {
      const Rates rates = MeasureOnce(fetch, *expert, options.seconds / repeats, seed);
      env_rates.push_back(rates.env_steps_per_s);
      limit_rates.push_back(rates.limit_steps_per_s);
      ratios.push_back(rates.env_steps_per_s / rates.limit_steps_per_s);
    }
    tasks[name] = {{"env_steps_per_s", Median(env_rates)},
                   {"limit_steps_per_s", Median(limit_rates)},
                   {"ratio", Median(ratios)}};
  }
  return {{"tasks", tasks}};
}

}  // namespace cfgail::bench
