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
  for (const char* row : {"her bf16", "her matmul limit", "her bf16 matmul limit", "her cycle",
                          "goalgail cycle", "cf-goalgail cycle"}) {
    EXPECT_GT(result.at("methods").at(row).at("updates_per_s").get<double>(), 0.0) << row;
  }
  // 5 forwards, 3 input-gradient and 2 weight-gradient passes of the 3 x 256 networks, batch 256:
  // 256 x 1,378,816 multiply-adds
  const double gflop = result.at("methods").at("her matmul limit").at("gflop_per_update");
  EXPECT_NEAR(gflop, 0.7059, 1e-4);
  EXPECT_GT(result.at("act_one_us").get<double>(), 0.0);
  EXPECT_GT(result.at("act_torch_us").get<double>(), 0.0);
  EXPECT_FALSE(result.at("blas_core").get<std::string>().empty());
}

}  // namespace
}  // namespace cfgail::bench
