// Tests of the pure gail functions: GAIL loss against hand values, reward transforms,
// goal-mismatched rows, the gradient penalty.
#include <gtest/gtest.h>

#include <cmath>

#include "cfgail/core/error.h"
#include "cfgail/gail/discriminator.h"

namespace cfgail::gail {
namespace {

double Softplus(double x) { return std::log1p(std::exp(x)); }

torch::Tensor Column(std::vector<float> values) { return torch::tensor(values).reshape({-1, 1}); }

TEST(GailLossTest, ZeroLogitsGiveLogTwo) {
  const torch::Tensor loss = GailLoss(torch::zeros({5, 1}), torch::zeros({3, 1}));
  EXPECT_NEAR(loss.item<double>(), std::log(2.0), 1e-6);
}

TEST(GailLossTest, MatchesHandValues) {
  // 0.5 * mean_E softplus(-l) + 0.5 * mean_P softplus(l)
  const torch::Tensor loss = GailLoss(Column({2.0f}), Column({-1.0f, 3.0f}));
  const double expected = 0.5 * Softplus(-2.0) + 0.5 * 0.5 * (Softplus(-1.0) + Softplus(3.0));
  EXPECT_NEAR(loss.item<double>(), expected, 1e-6);
}

TEST(GailLossTest, SidesAreWeightedEquallyWhateverTheirSize) {
  // a perfect expert side and a policy side with D = 0.5 everywhere: only half of log 2
  const torch::Tensor loss = GailLoss(Column({50.0f}), torch::zeros({7, 1}));
  EXPECT_NEAR(loss.item<double>(), 0.5 * std::log(2.0), 1e-6);
}

TEST(GailLossTest, IsStableForLargeLogits) {
  const torch::Tensor loss = GailLoss(Column({-100.0f}), Column({100.0f}));
  EXPECT_NEAR(loss.item<double>(), 100.0, 1e-3);
}

TEST(RewardTransformTest, ValuesAtLogitZero) {
  const torch::Tensor zero = torch::zeros({1, 1});
  EXPECT_NEAR(LogitsToReward(zero, RewardTransform::kProb, 10.0).item<double>(), 0.5, 1e-7);
  EXPECT_NEAR(LogitsToReward(zero, RewardTransform::kLogProb, 10.0).item<double>(), std::log(0.5),
              1e-6);
  EXPECT_NEAR(LogitsToReward(zero, RewardTransform::kNegLog1m, 10.0).item<double>(), std::log(2.0),
              1e-6);
}

TEST(RewardTransformTest, LogTransformsAreClipped) {
  const torch::Tensor logits = Column({-50.0f, 1.0f, 50.0f});
  const torch::Tensor log_d = LogitsToReward(logits, RewardTransform::kLogProb, 5.0);
  EXPECT_NEAR(log_d[0].item<double>(), -5.0, 1e-6);
  EXPECT_NEAR(log_d[1].item<double>(), -Softplus(-1.0), 1e-6);
  EXPECT_NEAR(log_d[2].item<double>(), 0.0, 1e-6);
  const torch::Tensor neg_log_1m = LogitsToReward(logits, RewardTransform::kNegLog1m, 5.0);
  EXPECT_NEAR(neg_log_1m[0].item<double>(), 0.0, 1e-6);
  EXPECT_NEAR(neg_log_1m[1].item<double>(), Softplus(1.0), 1e-6);
  EXPECT_NEAR(neg_log_1m[2].item<double>(), 5.0, 1e-6);
  EXPECT_EQ(LogitsToReward(logits, RewardTransform::kProb, 5.0).sizes(), logits.sizes());
}

TEST(RewardTransformTest, NamesRoundTripAndBadNamesAreErrors) {
  for (const auto t :
       {RewardTransform::kProb, RewardTransform::kLogProb, RewardTransform::kNegLog1m}) {
    EXPECT_EQ(ParseEnum<RewardTransform>(EnumName(t), "reward"), t);
  }
  try {
    ParseEnum<RewardTransform>("sigmoid", "reward transform");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'sigmoid'"), std::string::npos) << message;
    EXPECT_NE(message.find("neg-log-1m-d"), std::string::npos) << message;
  }
}

TEST(MismatchedGoalRowsTest, TakeTheShareOfRowsEachWithThePreviousRowsGoal) {
  // 4 rows: s = row index, g = (10 + row, 20 + row), a = -row
  const torch::Tensor s = torch::arange(4, torch::kFloat32).reshape({4, 1});
  const torch::Tensor g = torch::stack({s.squeeze(1) + 10, s.squeeze(1) + 20}, 1);
  const torch::Tensor a = -s;
  const torch::Tensor rows = MismatchedGoalRows(s, g, a, 0.5);
  ASSERT_EQ(rows.sizes(), (std::vector<int64_t>{2, 4}));
  // row 0 has row 3's goal, row 1 row 0's; s and a stay
  EXPECT_TRUE(
      torch::equal(rows, torch::tensor({{0.0f, 13.0f, 23.0f, 0.0f}, {1.0f, 10.0f, 20.0f, -1.0f}})));
  EXPECT_EQ(MismatchedGoalRows(s, g, a, 1.0).size(0), 4);
  EXPECT_EQ(MismatchedGoalRows(s, g, a, 0.0).size(0), 0);
  EXPECT_EQ(MismatchedGoalRows(s, g, a, 0.3).size(0), 1);  // round(1.2)
  EXPECT_THROW(MismatchedGoalRows(s, g, a, 1.5), c10::Error);
  EXPECT_THROW(MismatchedGoalRows(s, g.slice(0, 0, 3), a, 0.5), c10::Error);
}

TEST(GradientPenaltyTest, IsZeroForALinearUnitNormCritic) {
  torch::manual_seed(0);
  torch::Tensor w = torch::randn({6, 1});
  w = w / w.norm();
  const auto linear = [&w](const torch::Tensor& x) { return x.matmul(w); };
  const torch::Tensor penalty = GradientPenalty(linear, torch::randn({8, 6}), torch::randn({5, 6}));
  EXPECT_NEAR(penalty.item<double>(), 0.0, 1e-10);
}

TEST(GradientPenaltyTest, MeasuresTheDistanceOfTheGradientNormFromOne) {
  // logits = 3 * w.x with ||w|| = 1: gradient norm 3 everywhere, penalty (3 - 1)^2
  torch::manual_seed(0);
  const torch::Tensor w = torch::randn({4, 1});
  const auto scaled = [&w](const torch::Tensor& x) { return 3.0 * x.matmul(w / w.norm()); };
  const torch::Tensor penalty = GradientPenalty(scaled, torch::randn({6, 4}), torch::randn({6, 4}));
  EXPECT_NEAR(penalty.item<double>(), 4.0, 1e-5);

  // the penalty is differentiable w.r.t. the critic's parameters
  torch::Tensor v = torch::randn({4, 1}).set_requires_grad(true);
  const auto free = [&v](const torch::Tensor& x) { return x.matmul(v); };
  const torch::Tensor p = GradientPenalty(free, torch::randn({6, 4}), torch::randn({3, 4}));
  p.backward();
  ASSERT_TRUE(v.grad().defined());
  // d/dv (||v|| - 1)^2 = 2 (||v|| - 1) v / ||v||
  const torch::Tensor expected = 2.0 * (v.norm() - 1.0) * v / v.norm();
  EXPECT_TRUE(torch::allclose(v.grad(), expected.detach(), 1e-4, 1e-5));
}

}  // namespace
}  // namespace cfgail::gail
