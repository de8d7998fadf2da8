// Tests of the goalgail-authors preset and the keys it sets: the preset's keys and name in the
// resolved config, its refusals, and the cycle order as one run sees it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cfgail/core/error.h"
#include "cfgail/run/trainer.h"
#include "cfgail/train/presets.h"
#include "tests/test_fixtures.h"
#include "tiny_run.h"

namespace cfgail::train {
namespace {
using run::Trainer;
namespace fs = std::filesystem;

// `config` with preset `name` applied (as cfgail train --preset does), then `overrides`
TrainConfig WithPreset(const TrainConfig& config, const std::string& name,
                       const std::vector<std::string>& overrides = {}) {
  Json j = config.ToJson();
  ApplyPreset(j, name);
  for (const std::string& o : overrides) ApplyOverride(j, o);
  TrainConfig c = TrainConfig::FromJson(j);
  c.Validate();
  return c;
}

TEST(PresetTest, GoalGailAuthorsSetsItsKeysAndItsName) {
  const TrainConfig c = WithPreset(TinyConfig("goalgail"), "goalgail-authors");
  EXPECT_EQ(c.preset, "goalgail-authors");
  EXPECT_EQ(c.success_reward, 1.0);
  EXPECT_EQ(c.d_reward_weight, 0.1);
  EXPECT_EQ(c.discriminator.reward_eps, 1e-8);
  EXPECT_EQ(c.target_clip, TargetClip::kNonPositive);
  EXPECT_EQ(c.expert_mix, 96);
  EXPECT_EQ(c.cycle_order, CycleOrder::kPolicyFirst);
  EXPECT_EQ(c.discriminator.hidden, (std::vector<int>{256, 256}));
  EXPECT_EQ(c.discriminator.activation, nn::Activation::kTanh);
  EXPECT_EQ(c.discriminator.policy_goals, gail::PolicyGoals::kOwn);
  EXPECT_EQ(c.discriminator.action_noise, 0.15);
  EXPECT_EQ(c.ddpg.hidden, (std::vector<int>{256, 256}));
  EXPECT_EQ(c.ddpg.actor_lr, 1e-4);
  EXPECT_EQ(c.ddpg.critic_lr, 1e-4);
  EXPECT_EQ(c.ddpg.gamma, 0.99);
  EXPECT_EQ(c.ddpg.action_l2, 0.0);
  EXPECT_EQ(c.noise_eps, 0.15);
  // what the preset leaves alone stays as it was
  EXPECT_EQ(c.episodes_per_cycle, TinyConfig("goalgail").episodes_per_cycle);
  // config.json round trip keeps every key and the name
  EXPECT_EQ(TrainConfig::FromJson(c.ToJson()).ToJson(), c.ToJson());
  // every key of the preset has its source
  for (const PresetKey& key : PresetKeys("goalgail-authors")) EXPECT_FALSE(key.source.empty());
}

TEST(PresetTest, SetOverridesAPresetKey) {
  const TrainConfig c =
      WithPreset(TinyConfig("cf-goalgail"), "goalgail-authors", {"discriminator.action_noise=0"});
  EXPECT_EQ(c.discriminator.action_noise, 0.0);
  EXPECT_EQ(c.preset, "goalgail-authors");
  // --set preset=NAME is the preset at its place among the --set
  Json j = TinyConfig("cf-goalgail").ToJson();
  ApplyOverride(j, "preset=goalgail-authors");
  ApplyOverride(j, "discriminator.action_noise=0");
  EXPECT_EQ(TrainConfig::FromJson(j).ToJson(), c.ToJson());
}

TEST(PresetTest, UnknownNamesAndHerAreRefused) {
  Json j = TinyConfig("goalgail").ToJson();
  ExpectError([&] { ApplyPreset(j, "goalgail-author"); },
              {"unknown preset 'goalgail-author'", "goalgail-authors"});
  ExpectError([] { WithPreset(TinyConfig("her"), "goalgail-authors"); },
              {"preset 'goalgail-authors'", "goalgail, cf-goalgail", "not her"});
  TrainConfig c = TinyConfig("goalgail");
  c.preset = "nonsense";
  ExpectError([&] { c.Validate(); }, {"unknown preset 'nonsense'"});
}

TEST(PresetTest, NewKeysAreValidated) {
  for (const auto& [assignment, part] : std::vector<std::pair<std::string, std::string>>{
           {"success_reward=-1", "'success_reward' must be >= 0"},
           {"d_reward_weight=-0.1", "'d_reward_weight' must be >= 0"},
           {"target_clip=none", "one of reward-range, nonpositive"},
           {"cycle_order=random", "one of d-then-policy, policy-then-d"},
           {"discriminator.activation=gelu", "one of relu, tanh"},
           {"discriminator.policy_goals=mine", "one of relabelled, own"},
           {"discriminator.reward_eps=1", "reward_eps' must be in [0, 1)"},
           {"discriminator.action_noise=-0.1", "action_noise' must be >= 0"}}) {
    Json j = TinyConfig("goalgail").ToJson();
    ApplyOverride(j, assignment);
    ExpectError([&] { TrainConfig::FromJson(j).Validate(); }, {part});
  }
}

// the values of `column` in <run>/progress.csv, one per epoch
std::vector<std::string> ProgressColumn(const fs::path& run, const std::string& column) {
  std::ifstream in(run / "progress.csv");
  std::string line, cell;
  std::getline(in, line);
  std::istringstream header(line);
  size_t index = 0;
  while (std::getline(header, cell, ',') && cell != column) ++index;
  std::vector<std::string> values;
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    for (size_t c = 0; std::getline(cells, cell, ','); ++c) {
      if (c == index) values.push_back(cell);
    }
  }
  return values;
}

// the policy update's reward and critic loss of a one-cycle, one-epoch goalgail run
std::vector<std::string> FirstPolicyUpdate(const std::string& name, CycleOrder order,
                                           int d_updates) {
  TrainConfig c = TinyConfig("goalgail");
  c.epochs = 1, c.cycles = 1;
  c.cycle_order = order;
  c.discriminator.updates_per_cycle = d_updates;
  const fs::path run = FreshDir("preset_test", name);
  Trainer::Create(c, run)->Train(0, true);
  std::vector<std::string> values = ProgressColumn(run, "train/reward_mean");
  for (const std::string& v : ProgressColumn(run, "losses/critic")) values.push_back(v);
  return values;
}

TEST(CycleOrderTest, PolicyThenDUpdatesThePolicyOnTheDOfBeforeTheCycle) {
  // policy-then-d: the first cycle's policy update sees the initial D, as when D never updates
  const auto never = FirstPolicyUpdate("never", CycleOrder::kDiscriminatorFirst, 0);
  const auto policy_first = FirstPolicyUpdate("policy_first", CycleOrder::kPolicyFirst, 2);
  const auto d_first = FirstPolicyUpdate("d_first", CycleOrder::kDiscriminatorFirst, 2);
  ASSERT_EQ(never.size(), 2u);
  EXPECT_EQ(policy_first, never);
  // d-then-policy: the policy update sees D after its two steps
  EXPECT_NE(d_first[0], never[0]);
}

}  // namespace
}  // namespace cfgail::train
