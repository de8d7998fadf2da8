#include "cfgail/train/config.h"

#include <gtest/gtest.h>

#include <cmath>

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
  c.method = Method::kGoalGail;
  c.scm.cf_sigma = 0.123;
  c.scm.cf_source = scm::CounterfactualSource::kExpert;
  c.policy_input = PolicyInput::kMotivator;
  c.ddpg.gamma = 0.95;
  c.scm.m_dim = 7;
  const TrainConfig back = TrainConfig::FromJson(c.ToJson());
  EXPECT_EQ(back.ToJson(), c.ToJson());
}

TEST(TrainConfigTest, BadValuesNameTheKey) {
  ExpectErrorMentions([] { ParseMethod("ppo"); }, "ppo");
  ExpectErrorMentions(
      [] {
        TrainConfig::FromJson({{"env", "FetchJump"}}).Validate();
      },
      "FetchJump");
  ExpectErrorMentions([] { TrainConfig::FromJson({{"epochz", 3}}); }, "epochz");
  ExpectErrorMentions([] { TrainConfig::FromJson({{"epochs", -1}}).Validate(); }, "epochs");
  ExpectErrorMentions([] { TrainConfig::FromJson({{"epochs", "many"}}); }, "epochs");
  ExpectErrorMentions(
      [] {
        TrainConfig::FromJson({{"scm", {{"cf_source", "both"}}}});
      },
      "'scm.cf_source' must be one of policy, expert, got \"both\"");
  ExpectErrorMentions([] { TrainConfig::FromJson({{"future_p", 1.5}}).Validate(); }, "future_p");
  ExpectErrorMentions([] { TrainConfig::FromJson({{"reward", "exp-d"}}).Validate(); }, "exp-d");
  ExpectErrorMentions([] { TrainConfig::FromJson({{"normaliser", {{"eps2", 1}}}}); }, "eps2");
}

// 100,000 bounds the demos to record; a dataset's count is what it holds, and its run reopens
TEST(TrainConfigTest, ADatasetsDemoCountIsNotBoundedAsARecording) {
  ExpectErrorMentions(
      [] {
        TrainConfig::FromJson({{"num_demos", 100001}}).Validate();
      },
      "'num_demos' must be an integer in [1, 100000]");
  const TrainConfig from_dataset =
      TrainConfig::FromJson({{"demos", "big_dataset"}, {"num_demos", 100001}});
  EXPECT_NO_THROW(from_dataset.Validate());
  EXPECT_NO_THROW(TrainConfig::FromJson(from_dataset.ToJson()).Validate());
}

TEST(TrainConfigTest, OverridesWalkNestedKeys) {
  Json j = TrainConfig().ToJson();
  ApplyOverride(j, "ddpg.gamma=0.9");
  ApplyOverride(j, "scm.cf_source=expert");
  ApplyOverride(j, "trajectory_epochs=[1,2]");
  const TrainConfig c = TrainConfig::FromJson(j);
  EXPECT_DOUBLE_EQ(c.ddpg.gamma, 0.9);
  EXPECT_EQ(c.scm.cf_source, scm::CounterfactualSource::kExpert);
  EXPECT_EQ(c.trajectory_epochs, (std::vector<int>{1, 2}));
  EXPECT_THROW(ApplyOverride(j, "novalue"), Error);
  EXPECT_THROW(ApplyOverride(j, "a..b=1"), Error);
}

TEST(TrainConfigTest, Bf16SetsEveryNetworksProducts) {
  Json j = TrainConfig().ToJson();
  ApplyOverride(j, "bf16=true");
  const TrainConfig c = TrainConfig::FromJson(j);
  EXPECT_TRUE(c.ddpg.bf16_matmul);
  EXPECT_TRUE(c.discriminator.bf16_matmul);
  EXPECT_TRUE(c.scm.bf16_matmul);
  EXPECT_FALSE(j.contains("bf16"));  // a shorthand, not a key of its own
  EXPECT_FALSE(TrainConfig().discriminator.bf16_matmul || TrainConfig().scm.bf16_matmul);
  Json k = TrainConfig().ToJson();
  EXPECT_THROW((ApplyOverride(k, "bf16=maybe"), TrainConfig::FromJson(k)), Error);
}

// numbers are read strictly: no truncation, wrap-around or overflow, and enums by name only
TEST(TrainConfigTest, NumbersAndNamesAreReadStrictly) {
  ExpectErrorMentions(
      [] {
        TrainConfig::FromJson({{"epochs", 1.9}});
      },
      "'epochs' must be an integer in [-2147483648, 2147483647], got 1.9");
  ExpectErrorMentions(
      [] {
        TrainConfig::FromJson({{"epochs", 1e20}});
      },
      "'epochs' must be an integer");
  ExpectErrorMentions(
      [] {
        TrainConfig::FromJson({{"seed", -1}});
      },
      "'seed' must be an integer in [0, ");
  ExpectErrorMentions(
      [] { TrainConfig::FromJson(Json::parse(R"({"seed": 18446744073709551616})")); },
      "'seed' must be an integer");
  ExpectErrorMentions(
      [] {
        TrainConfig::FromJson({{"ddpg", {{"gamma", "0.9"}}}});
      },
      "'ddpg.gamma' must be a finite number");
  ExpectErrorMentions(
      [] {
        TrainConfig::FromJson({{"method", "ppo"}});
      },
      "'method' must be one of her, goalgail, cf-goalgail");
  ExpectErrorMentions(
      [] {
        TrainConfig::FromJson({{"threads", 1000}}).Validate();
      },
      "'threads' must be an integer in [1, 256]");
  ExpectErrorMentions(
      [] {
        TrainConfig::FromJson({{"batch_size", 99999999}}).Validate();
      },
      "'batch_size'");
  // a number JSON cannot hold is a clear error, not an escaped parse exception
  Json j = Json::object();
  ApplyOverride(j, "scm.cf_sigma=1e999");
  ExpectErrorMentions([&j] { TrainConfig::FromJson(j); }, "'scm.cf_sigma' must be a finite number");
  ExpectErrorMentions(
      [] {
        Json k = {{"epochs", 3}};
        ApplyOverride(k, "epochs.x=1");
      },
      "'epochs' is not a group of keys");
  EXPECT_EQ(TrainConfig::FromJson({{"seed", 18446744073709551615ull}}).seed,
            18446744073709551615ull);
}

// configs written before the counterfactual keys moved into scm still read, into scm
TEST(TrainConfigTest, TopLevelCounterfactualKeysAreTheScms) {
  const TrainConfig c = TrainConfig::FromJson({{"cf_sigma", 0.1}, {"cf_source", "expert"}});
  EXPECT_DOUBLE_EQ(c.scm.cf_sigma, 0.1);
  EXPECT_EQ(c.scm.cf_source, scm::CounterfactualSource::kExpert);
  EXPECT_FALSE(c.ToJson().contains("cf_sigma"));
  EXPECT_DOUBLE_EQ(c.ToJson()["scm"]["cf_sigma"].get<double>(), 0.1);
  ExpectErrorMentions(
      [] {
        TrainConfig::FromJson({{"cf_sigma", 0.1}, {"scm", {{"cf_sigma", 0.2}}}});
      },
      "'cf_sigma' and 'scm.cf_sigma' both given");
}

// config.json carries its format: a version-0 file (top-level cf_*) migrates, version 1 has no
// top-level cf_*, and a newer version is refused by name
TEST(TrainConfigTest, ConfigFilesCarryTheirFormat) {
  TrainConfig c;
  c.scm.cf_sigma = 0.2;
  const Json file = c.ToFileJson();
  EXPECT_EQ(file["format_version"], 1);
  EXPECT_EQ(TrainConfig::FromJson(file).ToJson(), c.ToJson());
  Json v1 = file;
  v1["cf_sigma"] = 0.3;
  ExpectErrorMentions([&v1] { TrainConfig::FromJson(v1); }, "unknown key 'cf_sigma'");
  Json newer = file;
  newer["format_version"] = 2;
  ExpectErrorMentions([&newer] { TrainConfig::FromJson(newer); },
                      "config.json format 2 is newer than this cfgail reads (1)");
}

// every member of every config struct is in its Fields list (so saved, read, checked and listed)
TEST(TrainConfigTest, EveryMemberIsAField) {
  EXPECT_EQ(CountMembers<TrainConfig>(), CountFields<TrainConfig>());
  EXPECT_EQ(CountMembers<rl::DdpgConfig>(), CountFields<rl::DdpgConfig>());
  EXPECT_EQ(CountMembers<gail::DiscriminatorConfig>(), CountFields<gail::DiscriminatorConfig>());
  EXPECT_EQ(CountMembers<scm::ScmConfig>(), CountFields<scm::ScmConfig>());
  EXPECT_EQ(CountMembers<nn::NormaliserConfig>(), CountFields<nn::NormaliserConfig>());
}

// a value just outside a declared range: at the open or closed end, below or above
Json OutsideOf(const Bounds& b, bool integer) {
  const double step = integer ? 1.0 : 0.5;
  const double value =
      std::isfinite(b.lo) ? (b.lo_open ? b.lo : b.lo - step) : (b.hi_open ? b.hi : b.hi + step);
  return integer ? Json(static_cast<int64_t>(value)) : Json(value);
}

// each key's declared range is what Validate enforces, by the key's name; every key has help
TEST(TrainConfigTest, EveryDeclaredRangeIsEnforced) {
  int ranged = 0;
  for (const KeyDoc& key : DescribeKeys(TrainConfig{})) {
    EXPECT_FALSE(key.help.empty()) << key.key;
    if (key.range.empty()) continue;
    ++ranged;
    const bool list = key.values.rfind("a list", 0) == 0;
    const bool integer = key.values.find("integer") != std::string::npos;
    const Json outside = OutsideOf(ParseBounds(key.range), integer);
    Json j = Json::object();
    ApplyOverride(j, key.key + "=" + (list ? Json::array({outside}) : outside).dump());
    ExpectErrorMentions([&j] { TrainConfig::FromJson(j).Validate(); },
                        "'" + key.key + (list ? "[0]'" : "'") + " must be");
  }
  EXPECT_GE(ranged, 40);
  ExpectErrorMentions(
      [] {
        TrainConfig::FromJson({{"ddpg", {{"hidden", Json::array()}}}}).Validate();
      },
      "'ddpg.hidden' must be a list of at least 1 value(s), got []");
}

}  // namespace
}  // namespace cfgail::train
