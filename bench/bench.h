// bench: throughput measurements behind `cfgail bench`, each beside its limit measured in the same
// run. Every function returns a JSON object and prints nothing; the CLI prints the table.
#pragma once

#include "cfgail/core/json.h"

namespace cfgail::bench {

struct BenchOptions {
  double seconds = 2.0;  // measuring time per row (each row repeats and reports the median)
  int repeats = 5;
};

// Env steps/s per task with its scripted expert acting, beside the raw limit (20 x mj_step on the
// same model and states) and their ratio. JSON: {"tasks": {name: {"env_steps_per_s",
// "limit_steps_per_s", "ratio"}}}
Json BenchEnv(const BenchOptions& options);

// Updates/s per method at batch 256 on one thread and the time split of one update
// (sampling, critic, actor, targets, ...); batch-1 actor inference time.
// JSON: {"methods": {name: {"updates_per_s", "split_ms": {...}}}, "act_one_us": ...,
// "blas_core": the OpenBLAS kernels the products ran on (nn::BlasCore)}
Json BenchUpdate(const BenchOptions& options);

}  // namespace cfgail::bench
