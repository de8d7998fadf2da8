#include <gtest/gtest.h>

#include <cstdio>

#include "bench/bench.h"
#include "cfgail/env/goal_env.h"

namespace cfgail::bench {
namespace {

TEST(EnvBenchTest, ReportsEveryTaskBesideItsLimit) {
  // a short run: the rates and their ratio are positive, and the env cannot beat its own raw
  // simulation by far (an env step is the limit's 20 mj_step calls and more, so only fewer
  // substeps could make it 3x faster; the two are timed apart, and beside two trainings the
  // load's swings between them gave a ratio of 1.26, so no tighter bound is a test of the code)
  BenchOptions options;
  options.seconds = 0.5;
  options.repeats = 3;
  const Json result = BenchEnv(options);
  for (const std::string& name : env::EnvNames()) {
    const Json& row = result.at("tasks").at(name);
    const double env_rate = row.at("env_steps_per_s"), limit = row.at("limit_steps_per_s");
    const double ratio = row.at("ratio");
    std::printf("%-18s env %8.0f steps/s  limit %8.0f steps/s  ratio %.3f\n", name.c_str(),
                env_rate, limit, ratio);
    EXPECT_GT(env_rate, 0.0) << name;
    EXPECT_GT(limit, 0.0) << name;
    EXPECT_GT(ratio, 0.0) << name;
    EXPECT_LT(ratio, 3.0) << name;
  }
}

}  // namespace
}  // namespace cfgail::bench
