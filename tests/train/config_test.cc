#include "cfgail/train/config.h"

#include <gtest/gtest.h>

#include "cfgail/core/error.h"

namespace cfgail::train {
namespace {

// "<expected> in the message of the Error thrown by f"
template <typename F>
void ExpectErrorMentions(F f, const std::string& expected) {
  try {
    f();
    FAIL() << "no error; expected one mentioning " << expected;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
}

TEST(TrainConfigTest, DefaultsAreTheBaselinesSettings) {
  const TrainConfig c;
  c.Validate();
  EXPECT_EQ(c.cycles, 50);
  EXPECT_EQ(c.episodes_per_cycle, 2);
  EXPECT_EQ(c.updates_per_cycle, 40);
  EXPECT_EQ(c.batch_size, 256);
  EXPECT_EQ(c.test_episodes, 10);
  EXPECT_DOUBLE_EQ(c.noise_eps, 0.2);
  EXPECT_DOUBLE_EQ(c.random_eps, 0.3);
  EXPECT_DOUBLE_EQ(c.future_p, 0.8);
  EXPECT_DOUBLE_EQ(c.ddpg.gamma, 0.98);
  EXPECT_DOUBLE_EQ(c.ddpg.polyak, 0.95);
  EXPECT_DOUBLE_EQ(c.ddpg.action_l2, 1.0);
  EXPECT_DOUBLE_EQ(c.ddpg.actor_lr, 1e-3);
  EXPECT_DOUBLE_EQ(c.normaliser.clip_raw, 200.0);
  EXPECT_DOUBLE_EQ(c.normaliser.clip_range, 5.0);
}

TEST(TrainConfigTest, JsonRoundTrip) {
  TrainConfig c;
  c.env = "FetchReach";
  c.method = "goalgail";
  c.cf_sigma = 0.123;
  c.ddpg.gamma = 0.95;
  c.scm.m_dim = 7;
  const TrainConfig back = TrainConfig::FromJson(c.ToJson());
  EXPECT_EQ(back.ToJson(), c.ToJson());
}

TEST(TrainConfigTest, BadValuesNameTheKey) {
  ExpectErrorMentions([] { ParseMethod("ppo"); }, "ppo");
  ExpectErrorMentions([] { TrainConfig::FromJson({{"env", "FetchJump"}}).Validate(); },
                      "FetchJump");
  ExpectErrorMentions([] { TrainConfig::FromJson({{"epochz", 3}}); }, "epochz");
  ExpectErrorMentions([] { TrainConfig::FromJson({{"epochs", -1}}).Validate(); }, "epochs");
  ExpectErrorMentions([] { TrainConfig::FromJson({{"epochs", "many"}}); }, "epochs");
  ExpectErrorMentions([] { TrainConfig::FromJson({{"cf_source", "both"}}).Validate(); },
                      "cf_source");
  ExpectErrorMentions([] { TrainConfig::FromJson({{"future_p", 1.5}}).Validate(); }, "future_p");
  ExpectErrorMentions([] { TrainConfig::FromJson({{"reward", "exp-d"}}).Validate(); }, "exp-d");
  ExpectErrorMentions([] { TrainConfig::FromJson({{"normaliser", {{"eps2", 1}}}}); }, "eps2");
}

TEST(TrainConfigTest, OverridesWalkNestedKeys) {
  Json j = TrainConfig().ToJson();
  ApplyOverride(j, "ddpg.gamma=0.9");
  ApplyOverride(j, "cf_source=expert");
  ApplyOverride(j, "trajectory_epochs=[1,2]");
  const TrainConfig c = TrainConfig::FromJson(j);
  EXPECT_DOUBLE_EQ(c.ddpg.gamma, 0.9);
  EXPECT_EQ(c.cf_source, "expert");
  EXPECT_EQ(c.trajectory_epochs, (std::vector<int>{1, 2}));
  EXPECT_THROW(ApplyOverride(j, "novalue"), Error);
  EXPECT_THROW(ApplyOverride(j, "a..b=1"), Error);
}

}  // namespace
}  // namespace cfgail::train
