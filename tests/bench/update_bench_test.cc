// Runs the update benchmark (her phases, every method's cycle) with a tiny budget and checks its JSON shape.
#include <gtest/gtest.h>

#include <cstdio>

#include "bench/bench.h"

namespace cfgail::bench {
namespace {

TEST(UpdateBenchTest, HerRowHasRatesAndSplit) {
  BenchOptions options;
  options.seconds = 0.3;
  options.repeats = 3;
  const Json result = BenchUpdate(options);
  std::printf("%s\n", result.dump(2).c_str());
  const Json& her = result.at("methods").at("her");
  EXPECT_GT(her.at("updates_per_s").get<double>(), 0.0);
  for (const char* phase : {"sampling", "batch_tensors", "actor", "critic", "targets"}) {
    EXPECT_GT(her.at("split_ms").at(phase).get<double>(), 0.0) << phase;
  }
  for (const char* row : {"her bf16", "her cycle", "goalgail cycle", "cf-goalgail cycle"}) {
    EXPECT_GT(result.at("methods").at(row).at("updates_per_s").get<double>(), 0.0) << row;
  }
  EXPECT_GT(result.at("act_one_us").get<double>(), 0.0);
  EXPECT_GT(result.at("act_torch_us").get<double>(), 0.0);
}

}  // namespace
}  // namespace cfgail::bench
