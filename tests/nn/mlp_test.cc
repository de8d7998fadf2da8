#include "cfgail/nn/mlp.h"

#include <ATen/autocast_mode.h>
#include <gtest/gtest.h>

#include "cfgail/core/error.h"

namespace cfgail::nn {
namespace {

class MlpTest : public ::testing::Test {
 protected:
  void SetUp() override {
    SetNumThreads(1);
    torch::manual_seed(0);
  }
};

TEST_F(MlpTest, ShapesAndLayers) {
  auto net = MakeMlp(5, {7, 9}, 3);
  EXPECT_EQ(net->size(), 5u);  // linear relu linear relu linear
  EXPECT_EQ(net->forward(torch::zeros({4, 5})).sizes(), (std::vector<int64_t>{4, 3}));
  EXPECT_THROW(MakeMlp(5, {0}, 3), Error);
}

TEST_F(MlpTest, CopyAndPolyak) {
  auto a = MakeMlp(3, {4}, 2), b = MakeMlp(3, {4}, 2);
  const auto pa = a->parameters(), pb = b->parameters();
  const auto before = pb[0].clone();
  PolyakUpdate(*a, *b, 0.9);
  // b = 0.9 b + 0.1 a
  EXPECT_TRUE(torch::allclose(pb[0], 0.9 * before + 0.1 * pa[0], 1e-6, 1e-7));
  CopyParameters(*a, *b);
  for (size_t i = 0; i < pa.size(); ++i) EXPECT_TRUE(pa[i].equal(pb[i]));
}

TEST_F(MlpTest, Bf16ForwardIsCloseToFloat32AndFollowsWeightChanges) {
  auto net = MakeMlp(11, {256, 256}, 3);
  net->push_back(torch::nn::Tanh());
  const auto x = torch::randn({64, 11});
  for (int round = 0; round < 2; ++round) {
    const auto exact = net->forward(x);
    const auto mixed = ForwardBf16(net, x);
    // float32 out, bfloat16 rounding (2^-8 relative) only inside the hidden layers
    EXPECT_EQ(mixed.scalar_type(), torch::kFloat);
    EXPECT_LT((mixed - exact).abs().max().item<float>(), 2e-2f);
    EXPECT_GT((mixed - exact).abs().max().item<float>(), 0.0f);  // it did run in bfloat16
    EXPECT_FALSE(at::autocast::is_cpu_enabled());                // autocast is off again
    // gradients reach every parameter; after a weight change no stale bfloat16 copy is used
    net->zero_grad();
    ForwardBf16(net, x).sum().backward();
    for (const auto& p : net->parameters()) {
      ASSERT_TRUE(p.grad().defined());
      EXPECT_GT(p.grad().abs().sum().item<float>(), 0.0f);
    }
    torch::NoGradGuard no_grad;
    for (auto& p : net->parameters()) p.mul_(1.5);
  }
}

// the gradient-penalty forward: same values, same input gradient, and the same weight gradients
// of a function of that input gradient as torch's ReLU gives, bit for bit in float32
TEST_F(MlpTest, ForwardForInputGradientMatchesTheForwardToSecondOrder) {
  auto net = MakeMlp(6, {16, 16}, 1);
  const torch::Tensor x = torch::randn({32, 6});
  auto penalty_grads = [&](bool masked) {
    for (auto& p : net->parameters()) p.mutable_grad() = torch::Tensor();
    const torch::Tensor x_hat = x.clone().requires_grad_(true);
    const torch::Tensor out =
        masked ? ForwardForInputGradient(net, x_hat, false) : net->forward(x_hat);
    const torch::Tensor grad =
        torch::autograd::grad({out.sum()}, {x_hat}, {}, /*retain_graph=*/true,
                              /*create_graph=*/true)[0];
    ((grad.norm(2, 1) - 1.0).pow(2).mean() + out.mean()).backward();
    std::vector<torch::Tensor> result{out.detach(), grad.detach()};
    for (auto& p : net->parameters()) result.push_back(p.grad().clone());
    return result;
  };
  const auto plain = penalty_grads(false), masked = penalty_grads(true);
  ASSERT_EQ(plain.size(), masked.size());
  for (size_t i = 0; i < plain.size(); ++i) EXPECT_TRUE(plain[i].equal(masked[i])) << i;
  // under bf16 the values follow ForwardBf16's
  EXPECT_TRUE(ForwardForInputGradient(net, x, true).equal(ForwardBf16(net, x)));
}

TEST_F(MlpTest, FastMlpMatchesTorch) {
  // odd widths exercise the padded tails; tanh after the last layer like an actor
  auto net = MakeMlp(13, {37, 64}, 5);
  net->push_back(torch::nn::Tanh());
  for (auto& p : net->parameters()) p.data().uniform_(-0.5, 0.5);
  FastMlp fast;
  fast.Refresh(net);
  EXPECT_EQ(fast.InDim(), 13);
  EXPECT_EQ(fast.OutDim(), 5);
  const auto x = torch::randn({3, 13});
  const auto y = net->forward(x);
  for (int r = 0; r < 3; ++r) {
    float out[5];
    fast.Forward(x[r].contiguous().data_ptr<float>(), out);
    for (int o = 0; o < 5; ++o) EXPECT_NEAR(out[o], y[r][o].item<float>(), 1e-5);
  }
}

}  // namespace
}  // namespace cfgail::nn
