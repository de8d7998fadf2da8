// bench: throughput measurements behind `cfgail bench`, each beside its limit measured in the same
// run. Every function returns a JSON object and prints nothing; the CLI prints the table.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "cfgail/core/json.h"

namespace cfgail::bench {

// The median of `values` (the mean of the middle two for an even count); every bench reports it.
inline double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

struct BenchOptions {
  double seconds = 2.0;  // measuring time per row (each row repeats and reports the median)
  int repeats = 5;
  // BenchUpdate's bf16 rows: "auto" where bfloat16 products are native (nn::Bf16ProductPath),
  // "on" always (emulated ones take ~22x float32's time), "off" never
  std::string bf16 = "auto";
};

// Env steps/s per task with its scripted expert acting, beside the raw limit (20 x mj_step on the
// same model and states) and their ratio. JSON: {"tasks": {name: {"env_steps_per_s",
// "limit_steps_per_s", "ratio"}}}
Json BenchEnv(const BenchOptions& options);
// The raw limit alone: steps/s of n_substeps mj_step calls along `task`'s expert episodes.
double RawStepsPerSecond(const std::string& task, double seconds);

// Updates/s of DDPG+HER at batch 256 on one thread and the time split of one update
// (sampling, critic, actor, targets, ...), beside its matmul limit; BenchCycle of every method in
// float32 and bf16 (options.bf16); batch-1 actor inference time.
// JSON: {"methods": {name: {"updates_per_s", "split_ms": {...}}}, "cycles": {name: BenchCycle},
// "act_one_us": ...,
// "blas_core": the OpenBLAS kernels the products ran on (nn::BlasCore),
// "bf16_products": native or emulated, and why (nn::Bf16ProductPath),
// "bf16_skipped": why the bf16 rows are absent (only when they are)}
Json BenchUpdate(const BenchOptions& options);

// One training cycle of `method` on FetchPush (the run's own config, 10 demos, rollouts
// included), split into the phases the library marks (core/phase_times.h): per phase its ms per
// cycle, share of the cycle, GFLOP, and limit (the time of its matrix products alone, plus raw
// physics for rollouts) with limit/time; the epoch/ phases (test episodes, probes, checkpoint)
// per epoch. `overrides` are --set assignments (e.g. "bf16=true").
// JSON: {"cycle_ms", "limit_ms", "limit_ratio", "cycles", "phases": {name: {...}},
// "epoch_phases": {name: {...}}}
Json BenchCycle(const BenchOptions& options, const std::string& method,
                const std::vector<std::string>& overrides);

}  // namespace cfgail::bench
