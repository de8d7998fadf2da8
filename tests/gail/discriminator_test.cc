// Tests of the Discriminator: config validation and JSON, learning to separate two Gaussians,
// goal-mismatched negatives making D goal-specific, the gradient penalty inside Update, and
// checkpoint round trips.
#include "cfgail/gail/discriminator.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <utility>

#include "cfgail/core/error.h"

namespace cfgail::gail {
namespace {
namespace fs = std::filesystem;

constexpr int kDim = 4;

class DiscriminatorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    torch::manual_seed(0);
    torch::set_num_threads(1);
  }

  // expert rows ~ N(+1.5, I), policy rows ~ N(-1.5, I): [n, kDim] each
  static torch::Tensor Expert(int n) { return torch::randn({n, kDim}) + 1.5; }
  static torch::Tensor Policy(int n) { return torch::randn({n, kDim}) - 1.5; }

  static DiscriminatorConfig SmallConfig() {
    DiscriminatorConfig config;
    config.hidden = {32, 32};
    return config;
  }

  static fs::path TempPath(const std::string& name) {
    return fs::temp_directory_path() / ("cfgail_gail_test_" + std::to_string(getpid())) / name;
  }
};

TEST_F(DiscriminatorTest, ConfigRoundTripsThroughJson) {
  DiscriminatorConfig config;
  config.hidden = {64};
  config.lr = 3e-4;
  config.grad_penalty = 10.0;
  const DiscriminatorConfig back = DiscriminatorConfig::FromJson(config.ToJson());
  EXPECT_EQ(back.ToJson(), config.ToJson());
  // missing keys keep their defaults
  EXPECT_EQ(DiscriminatorConfig::FromJson(Json::object()).ToJson(), DiscriminatorConfig{}.ToJson());
}

TEST_F(DiscriminatorTest, ConfigErrorsNameTheKey) {
  const auto message = [](const Json& j) {
    try {
      DiscriminatorConfig::FromJson(j);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({{"learning_rate", 0.1}}).find("'learning_rate'"), std::string::npos);
  EXPECT_NE(message({{"lr", -1.0}}).find("lr"), std::string::npos);
  EXPECT_NE(message({{"lr", "fast"}}).find("'lr'"), std::string::npos);
  EXPECT_NE(message({{"hidden", Json::array()}}).find("hidden"), std::string::npos);
  EXPECT_NE(message({{"grad_penalty", -0.5}}).find("grad_penalty"), std::string::npos);
  EXPECT_NE(message({{"reward_clip", 0.0}}).find("reward_clip"), std::string::npos);
  EXPECT_NE(message({{"relabel_p", 1.5}}).find("relabel_p' must be in [0, 1], got 1.5"),
            std::string::npos);
  EXPECT_NE(message({{"mismatch_p", -0.1}}).find("mismatch_p' must be in [0, 1], got -0.1"),
            std::string::npos);
  DiscriminatorConfig bad;
  bad.batch_size = 0;
  EXPECT_THROW(Discriminator(kDim, bad), Error);
}

TEST_F(DiscriminatorTest, SeparatesTwoGaussians) {
  Discriminator d(kDim, SmallConfig());
  DiscriminatorMetrics metrics;
  for (int step = 0; step < 300; ++step) metrics = d.Update(Expert(64), Policy(64));
  EXPECT_GT(metrics.accuracy, 0.95);
  EXPECT_GT(metrics.d_expert, 0.9);
  EXPECT_LT(metrics.d_policy, 0.1);

  // held-out rows
  const torch::Tensor p_expert = d.Prob(Expert(1000));
  const torch::Tensor p_policy = d.Prob(Policy(1000));
  const double accuracy =
      ((p_expert > 0.5).sum().item<double>() + (p_policy < 0.5).sum().item<double>()) / 2000.0;
  EXPECT_GT(accuracy, 0.95);
  EXPECT_LT(metrics.loss, 0.1);

  // rewards follow D: expert rows score higher under every transform
  for (const auto t :
       {RewardTransform::kProb, RewardTransform::kLogProb, RewardTransform::kNegLog1m}) {
    EXPECT_GT(d.Reward(Expert(100), t).mean().item<double>(),
              d.Reward(Policy(100), t).mean().item<double>());
  }
}

// Rows (s, g, a) of a toy goal task: s, g ~ N(0, 1), a = (g - s, style), the style +1 for the
// expert and -1 for the policy, which heads to its goal as well as the expert does. Without
// mismatched negatives D tells the sides apart by style alone and scores the expert's action
// under another goal as expert; with them it must check a0 = g - s too.
TEST_F(DiscriminatorTest, MismatchedGoalsTeachDTheGoal) {
  const auto rows = [](int n, float style) {
    const torch::Tensor s = torch::randn({n, 1}), g = torch::randn({n, 1});
    return std::array<torch::Tensor, 3>{s, g, torch::cat({g - s, torch::full({n, 1}, style)}, 1)};
  };
  const auto d_in = [](const std::array<torch::Tensor, 3>& r) {
    return torch::cat({r[0], r[1], r[2]}, 1);
  };
  const auto train = [&](double mismatch_p) {
    torch::manual_seed(2);
    Discriminator d(kDim, SmallConfig());
    for (int step = 0; step < 600; ++step) {
      const auto expert = rows(64, 1.0f);
      const torch::Tensor policy_side = torch::cat(
          {d_in(rows(64, -1.0f)), MismatchedGoalRows(expert[0], expert[1], expert[2], mismatch_p)},
          0);
      d.Update(d_in(expert), policy_side);
    }
    // mean D on held-out expert rows with their own goals and with mismatched ones
    const auto held_out = rows(1000, 1.0f);
    const torch::Tensor mismatched = MismatchedGoalRows(held_out[0], held_out[1], held_out[2], 1.0);
    return std::pair<double, double>{d.Prob(d_in(held_out)).mean().item<double>(),
                                     d.Prob(mismatched).mean().item<double>()};
  };
  const auto [own_plain, other_plain] = train(0.0);
  const auto [own, other] = train(1.0);
  EXPECT_GT(own_plain, 0.9);
  EXPECT_GT(other_plain, 0.9) << "own goal " << own_plain;  // goal-indifferent
  EXPECT_GT(own, 0.7);
  EXPECT_LT(other, 0.3) << "own goal " << own;  // goal-specific
}

TEST_F(DiscriminatorTest, GradientPenaltyEntersTheUpdate) {
  DiscriminatorConfig with_penalty = SmallConfig();
  with_penalty.grad_penalty = 10.0;
  const torch::Tensor expert = Expert(32), policy = Policy(48), probe = Expert(16);

  // two discriminators from one seed, one step each on the same batch
  torch::manual_seed(1);
  Discriminator plain(kDim, SmallConfig());
  torch::manual_seed(1);
  Discriminator penalised(kDim, with_penalty);
  ASSERT_TRUE(torch::equal(plain.Prob(probe), penalised.Prob(probe)));
  const DiscriminatorMetrics plain_metrics = plain.Update(expert, policy);
  const DiscriminatorMetrics metrics = penalised.Update(expert, policy);

  EXPECT_EQ(plain_metrics.grad_penalty, 0.0);
  EXPECT_GT(metrics.grad_penalty, 0.0);
  EXPECT_TRUE(std::isfinite(metrics.grad_penalty));
  EXPECT_NEAR(metrics.loss, plain_metrics.loss, 1e-6);  // loss is the GAIL term alone
  EXPECT_FALSE(torch::allclose(plain.Prob(probe), penalised.Prob(probe)));
}

// discriminator.bf16_matmul: bfloat16 hidden products, close to float32, the penalty included
TEST_F(DiscriminatorTest, Bf16IsCloseToFloat32) {
  DiscriminatorConfig f32 = SmallConfig(), bf16 = SmallConfig();
  f32.grad_penalty = bf16.grad_penalty = 10.0;
  bf16.bf16_matmul = true;
  const torch::Tensor expert = Expert(32), policy = Policy(32), probe = Expert(16);
  torch::manual_seed(2);
  Discriminator a(kDim, f32);
  torch::manual_seed(2);
  Discriminator b(kDim, bf16);
  EXPECT_FALSE(torch::equal(a.Prob(probe), b.Prob(probe)));
  EXPECT_TRUE(torch::allclose(a.Prob(probe), b.Prob(probe), 0.02, 0.02));
  const DiscriminatorMetrics ma = a.Update(expert, policy), mb = b.Update(expert, policy);
  EXPECT_NEAR(ma.loss, mb.loss, 0.02);
  EXPECT_NEAR(ma.grad_penalty, mb.grad_penalty, 0.05 * ma.grad_penalty + 0.01);
}

TEST_F(DiscriminatorTest, ActivationIsTheConfiguredOne) {
  // tanh hidden units lie in [-1, 1], so |logit| <= |b| + sum |w| of the output layer whatever
  // the input; ReLU's grow with the input's scale past that bound
  const torch::Tensor x = torch::randn({16, kDim}) * 1e6;
  for (const nn::Activation activation : {nn::Activation::kTanh, nn::Activation::kRelu}) {
    DiscriminatorConfig config = SmallConfig();
    config.activation = activation;
    Discriminator d(kDim, config);
    torch::NoGradGuard no_grad;
    const std::vector<torch::Tensor> p = d.Parameters();
    const double bound =
        p.back().abs().sum().item<double>() + p[p.size() - 2].abs().sum().item<double>();
    const double largest = d.Logits(x).abs().max().item<double>();
    if (activation == nn::Activation::kTanh) {
      EXPECT_LE(largest, bound + 1e-4);
    } else {
      EXPECT_GT(largest, 100 * bound);
    }
  }
}

TEST_F(DiscriminatorTest, RewardEpsSetsTheLogFloor) {
  // a D that says ~0 everywhere (output bias -100): log(D + 1e-8) = -18.42, log D clipped at -100
  for (const double eps : {1e-8, 0.0}) {
    DiscriminatorConfig config = SmallConfig();
    config.reward_clip = 100;
    config.reward_eps = eps;
    Discriminator d(kDim, config);
    {
      torch::NoGradGuard no_grad;
      d.Parameters().back().fill_(-100.0);
    }
    const double r = d.Reward(torch::zeros({1, kDim}), RewardTransform::kLogProb).item<double>();
    EXPECT_NEAR(r, eps > 0 ? std::log(1e-8) : -100.0, 1e-3) << "eps " << eps;
  }
}

TEST_F(DiscriminatorTest, SaveLoadRoundTrip) {
  const fs::path path = TempPath("d.pt");
  Discriminator d(kDim, SmallConfig());
  for (int step = 0; step < 5; ++step) d.Update(Expert(32), Policy(32));
  d.Save(path.string());

  Discriminator loaded(kDim, SmallConfig());
  loaded.Load(path.string());
  const torch::Tensor probe = torch::randn({20, kDim});
  EXPECT_TRUE(torch::equal(d.Prob(probe), loaded.Prob(probe)));

  // the optimiser state travels too: the next step is the same
  const torch::Tensor expert = Expert(32), policy = Policy(32);
  d.Update(expert, policy);
  loaded.Update(expert, policy);
  EXPECT_TRUE(torch::allclose(d.Prob(probe), loaded.Prob(probe)));
  fs::remove_all(path.parent_path());
}

TEST_F(DiscriminatorTest, LoadRejectsMismatchesAndMissingFiles) {
  const fs::path path = TempPath("d.pt");
  Discriminator(kDim, SmallConfig()).Save(path.string());
  Discriminator other_dim(kDim + 1, SmallConfig());
  try {
    other_dim.Load(path.string());
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("\"in_dim\":5"), std::string::npos) << e.what();
  }
  DiscriminatorConfig wider = SmallConfig();
  wider.hidden = {64, 32};
  Discriminator other_width(kDim, wider);
  EXPECT_THROW(other_width.Load(path.string()), Error);
  EXPECT_THROW(other_width.Load((path.parent_path() / "missing.pt").string()), Error);
  fs::remove_all(path.parent_path());
}

}  // namespace
}  // namespace cfgail::gail
