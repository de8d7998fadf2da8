#include "cfgail/rl/ddpg.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "cfgail/core/error.h"
#include "cfgail/nn/mlp.h"

namespace cfgail::rl {
namespace {

constexpr int kActorIn = 6, kCriticIn = 5, kAct = 2;

class DdpgTest : public ::testing::Test {
 protected:
  void SetUp() override {
    nn::SetNumThreads(1);
    torch::manual_seed(0);
    config_.hidden = {16, 16};
  }

  DdpgBatch RandomBatch(int n) const {
    DdpgBatch b;
    b.actor_in = torch::randn({n, kActorIn});
    b.critic_in = torch::randn({n, kCriticIn});
    b.actions = torch::rand({n, kAct}) * 2 - 1;
    b.rewards = -torch::randint(0, 2, {n, 1}).to(torch::kFloat32);
    b.next_actor_in = torch::randn({n, kActorIn});
    b.next_critic_in = torch::randn({n, kCriticIn});
    return b;
  }

  // sets the last layer of `net` to output the constant `value`
  static void SetConstantOutput(torch::nn::Sequential net, float value) {
    torch::NoGradGuard no_grad;
    auto params = net->parameters();
    params[params.size() - 2].zero_();
    params.back().fill_(value);
  }

  DdpgConfig config_;
};

TEST_F(DdpgTest, TargetIsClippedToTheReturnRange) {
  Ddpg agent(kActorIn, kCriticIn, kAct, config_);
  auto batch = RandomBatch(8);
  // Q' = +100: y = r + 0.98 * 100 clips to 0; Q' = -1000 clips to -1/(1-0.98) = -50
  SetConstantOutput(agent.CriticTarget(), 100.0f);
  EXPECT_TRUE(agent.TargetQ(batch).eq(0.0).all().item<bool>());
  SetConstantOutput(agent.CriticTarget(), -1000.0f);
  EXPECT_TRUE(torch::allclose(agent.TargetQ(batch), torch::full({8, 1}, -50.0), 1e-4));
  // stop_bootstrap leaves y = r; without clipping y = r + gamma Q'
  batch.stop_bootstrap = torch::ones({8, 1});
  EXPECT_TRUE(agent.TargetQ(batch).equal(batch.rewards));
  batch.stop_bootstrap = torch::Tensor();
  DdpgConfig unclipped = config_;
  unclipped.clip_target = false;
  Ddpg free_agent(kActorIn, kCriticIn, kAct, unclipped);
  SetConstantOutput(free_agent.CriticTarget(), -1000.0f);
  EXPECT_TRUE(torch::allclose(free_agent.TargetQ(batch), batch.rewards - 980.0, 1e-4));
  // explicit bounds, in units of 1/(1-gamma) = 50
  DdpgConfig bounded = config_;
  bounded.clip_target_low = -0.06;
  bounded.clip_target_high = 0.02;
  Ddpg bounded_agent(kActorIn, kCriticIn, kAct, bounded);
  SetConstantOutput(bounded_agent.CriticTarget(), -1000.0f);
  EXPECT_TRUE(torch::allclose(bounded_agent.TargetQ(batch), torch::full({8, 1}, -3.0), 1e-4));
  SetConstantOutput(bounded_agent.CriticTarget(), 1000.0f);
  EXPECT_TRUE(torch::allclose(bounded_agent.TargetQ(batch), torch::full({8, 1}, 1.0), 1e-4));
}

TEST_F(DdpgTest, LossesMatchHandComputation) {
  config_.action_l2 = 0.7;
  Ddpg agent(kActorIn, kCriticIn, kAct, config_);
  const auto batch = RandomBatch(32);
  // both losses use the networks before the step
  const auto pi = agent.Act(batch.actor_in);
  const double expected_actor =
      (-agent.Q(batch.critic_in, pi).mean() + 0.7 * pi.pow(2).mean()).item<double>();
  const auto q = agent.Q(batch.critic_in, batch.actions);
  const double expected_critic = (q - agent.TargetQ(batch)).pow(2).mean().item<double>();
  const auto metrics = agent.Update(batch);
  EXPECT_NEAR(metrics.actor_loss, expected_actor, 1e-5);
  EXPECT_NEAR(metrics.critic_loss, expected_critic, 1e-5);
  EXPECT_NEAR(metrics.q_mean, q.mean().item<double>(), 1e-6);
  EXPECT_EQ(metrics.bc_loss, 0.0);
}

TEST_F(DdpgTest, BehaviourCloningTermIsAdded) {
  config_.bc_weight = 2.0;
  Ddpg agent(kActorIn, kCriticIn, kAct, config_);
  auto batch = RandomBatch(16);
  batch.bc_actor_in = torch::randn({4, kActorIn});
  batch.bc_actions = torch::rand({4, kAct}) * 2 - 1;
  const auto pi = agent.Act(batch.actor_in);
  const double bc = (agent.Act(batch.bc_actor_in) - batch.bc_actions).pow(2).mean().item<double>();
  const double expected =
      (-agent.Q(batch.critic_in, pi).mean() + pi.pow(2).mean()).item<double>() + 2.0 * bc;
  const auto metrics = agent.Update(batch);
  EXPECT_NEAR(metrics.bc_loss, bc, 1e-6);
  EXPECT_NEAR(metrics.actor_loss, expected, 1e-5);
}

TEST_F(DdpgTest, UpdateMovesOnlineNetworksAndPolyakMovesTargets) {
  Ddpg agent(kActorIn, kCriticIn, kAct, config_);
  const auto batch = RandomBatch(32);
  std::vector<torch::Tensor> target_before;
  for (const auto& p : agent.CriticTarget()->parameters()) target_before.push_back(p.clone());
  const auto actor_before = agent.Actor()->parameters()[0].clone();
  agent.Update(batch);
  EXPECT_FALSE(agent.Actor()->parameters()[0].equal(actor_before));
  const auto online = agent.Critic()->parameters();
  const auto target = agent.CriticTarget()->parameters();
  for (size_t i = 0; i < target.size(); ++i) EXPECT_TRUE(target[i].equal(target_before[i]));
  agent.UpdateTargets();
  for (size_t i = 0; i < target.size(); ++i) {
    EXPECT_TRUE(torch::allclose(target[i], 0.95 * target_before[i] + 0.05 * online[i], 1e-6, 1e-7));
  }
}

TEST_F(DdpgTest, Bf16UpdatesFitTheCriticLikeFloat32) {
  // y = r (stop_bootstrap) on a fixed batch: both precisions drive the critic loss down alike
  config_.hidden = {64, 64};
  auto batch = RandomBatch(64);
  batch.stop_bootstrap = torch::ones({64, 1});
  double final_loss[2];
  for (int bf16 = 0; bf16 < 2; ++bf16) {
    torch::manual_seed(0);
    config_.bf16_matmul = bf16 == 1;
    Ddpg agent(kActorIn, kCriticIn, kAct, config_);
    DdpgMetrics first, last;
    agent.StepCritic(batch, first);
    for (int k = 0; k < 300; ++k) agent.StepCritic(batch, last);
    EXPECT_LT(last.critic_loss, 0.1 * first.critic_loss) << "bf16_matmul " << bf16;
    final_loss[bf16] = last.critic_loss;
  }
  EXPECT_LT(final_loss[1], 3.0 * final_loss[0] + 1e-3);
}

TEST_F(DdpgTest, ActOneEqualsAct) {
  config_.hidden = {256, 256, 256};
  Ddpg agent(kActorIn, kCriticIn, kAct, config_);
  const auto x = torch::randn({5, kActorIn});
  for (int round = 0; round < 2; ++round) {
    const auto y = agent.Act(x);
    for (int r = 0; r < 5; ++r) {
      float out[kAct];
      agent.ActOne(x[r].contiguous().data_ptr<float>(), out);
      for (int k = 0; k < kAct; ++k) EXPECT_NEAR(out[k], y[r][k].item<float>(), 1e-5);
    }
    // after an update the cached weights follow the new ones
    agent.Update(RandomBatch(16));
  }
}

TEST_F(DdpgTest, SaveLoadRestoresNetworksAndOptimisers) {
  const auto dir = std::filesystem::temp_directory_path() / "cfgail_ddpg_test";
  const std::string path = (dir / "agent.pt").string();
  Ddpg a(kActorIn, kCriticIn, kAct, config_);
  a.Update(RandomBatch(16));
  a.Save(path);
  Ddpg b(kActorIn, kCriticIn, kAct, config_);
  b.Load(path);
  const auto batch = RandomBatch(16);
  EXPECT_TRUE(a.Act(batch.actor_in).equal(b.Act(batch.actor_in)));
  EXPECT_TRUE(a.TargetQ(batch).equal(b.TargetQ(batch)));
  // equal Adam states give equal next steps
  const auto ma = a.Update(batch), mb = b.Update(batch);
  EXPECT_EQ(ma.critic_loss, mb.critic_loss);
  EXPECT_TRUE(a.Act(batch.actor_in).equal(b.Act(batch.actor_in)));
  EXPECT_TRUE(a.Q(batch.critic_in, batch.actions).equal(b.Q(batch.critic_in, batch.actions)));
  // a missing file or other shapes are errors naming the file
  EXPECT_THROW(b.Load((dir / "missing.pt").string()), Error);
  DdpgConfig wide = config_;
  wide.hidden = {32, 16};
  Ddpg c(kActorIn, kCriticIn, kAct, wide);
  try {
    c.Load(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  Ddpg d(kActorIn + 1, kCriticIn, kAct, config_);
  EXPECT_THROW(d.Load(path), Error);
}

TEST_F(DdpgTest, SameSeedSameRun) {
  auto run = [this]() {
    torch::manual_seed(7);
    Ddpg agent(kActorIn, kCriticIn, kAct, config_);
    for (int i = 0; i < 3; ++i) {
      agent.Update(RandomBatch(16));
      agent.UpdateTargets();
    }
    return agent.Act(torch::ones({1, kActorIn}));
  };
  EXPECT_TRUE(run().equal(run()));
}

// the message of the Error thrown by `f`, or "" when none is thrown
template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(DdpgConfigTest, ValidationNamesTheKey) {
  auto bad = [](auto edit) {
    DdpgConfig c;
    edit(c);
    return ErrorOf([&] { c.Validate(); });
  };
  EXPECT_EQ(ErrorOf([] { DdpgConfig().Validate(); }), "");
  EXPECT_NE(bad([](DdpgConfig& c) { c.gamma = 1.0; }).find("gamma"), std::string::npos);
  EXPECT_NE(bad([](DdpgConfig& c) { c.actor_lr = 0.0; }).find("actor_lr"), std::string::npos);
  EXPECT_NE(bad([](DdpgConfig& c) { c.critic_lr = -1.0; }).find("critic_lr"), std::string::npos);
  EXPECT_NE(bad([](DdpgConfig& c) { c.polyak = 1.5; }).find("polyak"), std::string::npos);
  EXPECT_NE(bad([](DdpgConfig& c) { c.hidden = {}; }).find("hidden"), std::string::npos);
  EXPECT_NE(bad([](DdpgConfig& c) { c.action_l2 = -1; }).find("action_l2"), std::string::npos);
  EXPECT_NE(bad([](DdpgConfig& c) { c.clip_target_low = 1.0; }).find("clip_target_low"),
            std::string::npos);
}

TEST(DdpgConfigTest, JsonRoundTripAndUnknownKeys) {
  DdpgConfig c;
  c.hidden = {64, 32};
  c.gamma = 0.99;
  c.bc_weight = 0.5;
  c.bf16_matmul = true;
  const DdpgConfig d = DdpgConfig::FromJson(c.ToJson());
  EXPECT_EQ(d.ToJson(), c.ToJson());
  EXPECT_EQ(DdpgConfig::FromJson(Json::object()).ToJson(), DdpgConfig().ToJson());
  EXPECT_NE(ErrorOf([] { DdpgConfig::FromJson({{"gama", 0.9}}); }).find("gama"), std::string::npos);
  EXPECT_NE(ErrorOf([] {
              DdpgConfig::FromJson({{"gamma", "high"}});
            }).find("gamma"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              DdpgConfig::FromJson({{"gamma", 2.0}});
            }).find("gamma"),
            std::string::npos);
}

}  // namespace
}  // namespace cfgail::rl
