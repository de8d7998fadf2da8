// Runs the update benchmark (DDPG+HER's parts, every method's cycle by phase) with a tiny budget
// and checks its JSON: rates, the phases each method's cycle must have, and the FLOP counts.
#include <gtest/gtest.h>

#include <cstdio>

#include "bench/bench.h"
#include "bench/cycle_products.h"
#include "cfgail/nn/blas.h"

namespace cfgail::bench {
namespace {

TEST(UpdateBenchTest, RatesSplitsAndCyclePhases) {
  BenchOptions options;
  options.seconds = 0.3;
  options.repeats = 2;
  const Json result = BenchUpdate(options);
  std::printf("%s\n", result.dump(2).c_str());
  const Json& her = result.at("methods").at("her");
  EXPECT_GT(her.at("updates_per_s").get<double>(), 0.0);
  // training's own phases: the bench times the path training runs
  for (const char* phase : {"policy/sampling", "policy/actor_inputs", "policy/reward", "ddpg/actor",
                            "ddpg/critic", "ddpg/adam", "ddpg/targets"}) {
    EXPECT_GT(her.at("split_ms").at(phase).get<double>(), 0.0) << phase;
  }
  // the bf16 rows where bfloat16 products are native (--bf16 auto), else a reason in their place
  const bool bf16 = nn::Bf16ProductPath().native;
  EXPECT_EQ(result.at("bf16_products"), nn::Bf16ProductPath().text);
  EXPECT_EQ(result.contains("bf16_skipped"), !bf16);
  std::vector<std::string> rows = {"her matmul limit"};
  if (bf16) rows.insert(rows.end(), {"her bf16", "her bf16 matmul limit"});
  for (const std::string& row : rows) {
    EXPECT_GT(result.at("methods").at(row).at("updates_per_s").get<double>(), 0.0) << row;
  }
  EXPECT_EQ(result.at("methods").contains("her bf16"), bf16);
  // 5 forwards, 3 input-gradient and 2 weight-gradient passes of the 3 x 256 networks, batch 256:
  // 256 x 1,378,816 multiply-adds
  const double gflop = result.at("methods").at("her matmul limit").at("gflop_per_update");
  EXPECT_NEAR(gflop, 0.7059, 1e-4);

  // every method's cycle has its phases, each with a time, and the matmul phases a limit
  const std::map<std::string, std::vector<const char*>> expected = {
      {"her", {"rollouts", "ddpg/actor", "ddpg/critic", "policy/sampling"}},
      {"goalgail",
       {"rollouts", "ddpg/actor", "policy/reward", "d/loss", "d/grad_penalty", "d/backward",
        "d/adam", "d/sampling"}},
      {"cf-goalgail",
       {"rollouts", "ddpg/actor", "policy/actor_inputs", "policy/reward", "d/backward",
        "scm/update", "cf/motivators", "cf/actions"}}};
  for (const auto& [method, phases] : expected) {
    EXPECT_EQ(result.at("cycles").contains(method + " bf16"), bf16) << method;
    for (const std::string variant : {method, method + " bf16"}) {
      if (!result.at("cycles").contains(variant)) continue;
      const Json& cycle = result.at("cycles").at(variant);
      EXPECT_GT(cycle.at("cycle_ms").get<double>(), 0.0) << variant;
      EXPECT_GT(cycle.at("limit_ratio").get<double>(), 0.0) << variant;
      // the cycle and its products alone are timed at different moments, so load on the other
      // core moves their ratio (1.77 measured beside two training runs and a test suite): this
      // bound catches a limit in the wrong units or of the wrong products, not a slow machine
      EXPECT_LT(cycle.at("limit_ratio").get<double>(), 3.0) << variant;
      for (const char* phase : phases) {
        const Json& row = cycle.at("phases").at(phase);
        EXPECT_GT(row.at("ms").get<double>(), 0.0) << variant << " " << phase;
        if (row.contains("limit_ms")) EXPECT_GT(row.at("limit_ms").get<double>(), 0.0);
      }
      EXPECT_TRUE(cycle.at("epoch_phases").contains("epoch/test_episodes")) << variant;
    }
  }
  EXPECT_GT(result.at("act_one_us").get<double>(), 0.0);
  EXPECT_GT(result.at("act_torch_us").get<double>(), 0.0);
  EXPECT_FALSE(result.at("blas_core").get<std::string>().empty());
}

TEST(UpdateBenchTest, Bf16OffLeavesOutTheBf16Rows) {
  BenchOptions options;
  options.seconds = 0.05;
  options.repeats = 1;
  options.bf16 = "off";
  const Json result = BenchUpdate(options);
  EXPECT_EQ(result.at("bf16_skipped"), "--bf16 off");
  EXPECT_FALSE(result.at("methods").contains("her bf16"));
  EXPECT_FALSE(result.at("cycles").contains("cf-goalgail bf16"));
  EXPECT_TRUE(result.at("cycles").contains("cf-goalgail"));
}

// The counts behind the limits, by hand for the default FetchPush configs.
TEST(CycleProductsTest, FlopsOfTheDefaultCycles) {
  const train::AgentDims dims{25, 3, 4};
  train::TrainConfig her;
  her.method = train::Method::kHer;
  auto phases = CycleProducts(her, dims, 50);
  // 40 updates of 0.7059 GFLOP, split between the actor and the critic step
  EXPECT_NEAR(Gflop(phases.at("ddpg/actor")) + Gflop(phases.at("ddpg/critic")), 40 * 0.70595, 1e-3);
  EXPECT_FALSE(phases.count("d/loss"));
  // the rollouts' actor forwards: one per env step, so twice as many at twice the horizon
  EXPECT_NEAR(Gflop(CycleProducts(her, dims, 100).at("rollouts")), 2 * Gflop(phases.at("rollouts")),
              1e-9);

  train::TrainConfig gail = her;
  gail.method = train::Method::kGoalGail;
  phases = CycleProducts(gail, dims, 50);
  // D (32 -> 3 x 256 -> 1) forward per row: 2 x (32*256 + 2*256*256 + 256) multiply-adds
  const double d_forward_row = 2.0 * (32 * 256 + 2 * 256 * 256 + 256) * 1e-9;
  EXPECT_NEAR(Gflop(phases.at("policy/reward")), 40 * 256 * d_forward_row, 1e-6);
  EXPECT_NEAR(Gflop(phases.at("d/loss")), 20 * 512 * d_forward_row, 1e-6);
  // the penalty's forward and input gradient (to the input) on 256 interpolates
  EXPECT_NEAR(Gflop(phases.at("d/grad_penalty")), 20 * 256 * 2 * d_forward_row, 1e-6);

  train::TrainConfig cf = her;
  cf.method = train::Method::kCfGoalGail;
  phases = CycleProducts(cf, dims, 50);
  // the policy side holds 256 policy and 256 counterfactual rows, so 512 interpolates
  EXPECT_NEAR(Gflop(phases.at("d/loss")), 20 * 768 * d_forward_row, 1e-6);
  EXPECT_NEAR(Gflop(phases.at("d/grad_penalty")), 20 * 512 * 2 * d_forward_row, 1e-6);
  // e_m (36 -> 2 x 256 -> 32) on s and s' of each of 40 batches
  const double m_enc_row = 2.0 * (36 * 256 + 256 * 256 + 256 * 32) * 1e-9;
  EXPECT_NEAR(Gflop(phases.at("policy/actor_inputs")), 40 * 512 * m_enc_row, 1e-6);
}

}  // namespace
}  // namespace cfgail::bench
