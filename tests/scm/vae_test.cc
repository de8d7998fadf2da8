// Tests of the VAE maths: the KL and squared-error terms of eq. 4-5 against hand values and the
// reparameterisation trick.
#include "cfgail/scm/vae.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cfgail/scm/causal_model.h"

namespace cfgail::scm {
namespace {

class VaeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    torch::manual_seed(0);
    torch::set_num_threads(1);
  }
};

TEST_F(VaeTest, GaussianKlMatchesHandValues) {
  // N(0, 1) against N(0, 1): 0
  EXPECT_NEAR(GaussianKl(torch::zeros({4, 3}), torch::zeros({4, 3})).item<double>(), 0.0, 1e-7);
  // mu = 1, var = 1: 0.5 per dim, summed over 3 dims
  EXPECT_NEAR(GaussianKl(torch::ones({4, 3}), torch::zeros({4, 3})).item<double>(), 1.5, 1e-6);
  // mu = 0, logvar = log 2 (one dim): 0.5 * (2 - 1 - log 2)
  EXPECT_NEAR(GaussianKl(torch::zeros({1, 1}), torch::full({1, 1}, std::log(2.0))).item<double>(),
              0.5 * (1.0 - std::log(2.0)), 1e-6);
  // averaged over the batch: rows 0 and 0.5 * (4 + 1 - 1) = 2 -> 1
  const torch::Tensor mu = torch::tensor({0.0f, 2.0f}).reshape({2, 1});
  EXPECT_NEAR(GaussianKl(mu, torch::zeros({2, 1})).item<double>(), 1.0, 1e-6);
}

TEST_F(VaeTest, SquaredErrorSumsDimsAndAveragesRows) {
  const torch::Tensor recon = torch::tensor({1.0f, 2.0f, 0.0f, 0.0f}).reshape({2, 2});
  const torch::Tensor target = torch::tensor({0.0f, 0.0f, 3.0f, 0.0f}).reshape({2, 2});
  // rows: 1 + 4 = 5 and 9 -> 7
  EXPECT_NEAR(SquaredError(recon, target).item<double>(), 7.0, 1e-6);
  EXPECT_NEAR(SquaredError(target, target).item<double>(), 0.0, 1e-7);
}

TEST_F(VaeTest, ReparameteriseHasTheRightMomentsAndGradients) {
  // statistics: mu = 1.5, var = 4
  const torch::Tensor mu = torch::full({200000, 1}, 1.5);
  const torch::Tensor logvar = torch::full({200000, 1}, std::log(4.0));
  const torch::Tensor z = Reparameterise(mu, logvar);
  EXPECT_NEAR(z.mean().item<double>(), 1.5, 0.02);
  EXPECT_NEAR(z.var().item<double>(), 4.0, 0.05);

  // gradients reach mu (d z / d mu = 1) and logvar (d z / d logvar = 0.5 * sigma * eps)
  torch::Tensor m = torch::zeros({64, 2}, torch::requires_grad());
  torch::Tensor lv = torch::zeros({64, 2}, torch::requires_grad());
  const torch::Tensor sample = Reparameterise(m, lv);
  sample.pow(2).sum().backward();
  ASSERT_TRUE(m.grad().defined() && lv.grad().defined());
  EXPECT_GT(m.grad().abs().sum().item<double>(), 0.0);
  EXPECT_GT(lv.grad().abs().sum().item<double>(), 0.0);
  // with mu = 0, sigma = 1: z = eps, d(z^2)/d mu = 2 eps, d(z^2)/d logvar = eps^2
  EXPECT_TRUE(torch::allclose(lv.grad(), sample.detach().pow(2), 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(m.grad(), 2.0 * sample.detach(), 1e-5, 1e-6));
}

TEST_F(VaeTest, LossIsReconPlusWeightedKl) {
  Vae vae(5, 2, std::vector<int>{16});
  const torch::Tensor x = torch::randn({32, 5});
  torch::manual_seed(3);
  const VaeLoss loss = vae->Loss(x, 0.25);
  EXPECT_NEAR(loss.total.item<double>(), loss.recon.item<double>() + 0.25 * loss.kl.item<double>(),
              1e-5);
  const auto [mu, logvar] = vae->Encode(x);
  EXPECT_EQ(mu.sizes(), (std::vector<int64_t>{32, 2}));
  EXPECT_NEAR(loss.kl.item<double>(), GaussianKl(mu, logvar).item<double>(), 1e-6);
  EXPECT_EQ(vae->Decode(mu).sizes(), x.sizes());
}

}  // namespace
}  // namespace cfgail::scm
