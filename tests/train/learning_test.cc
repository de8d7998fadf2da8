// End-to-end learning bars on FetchReach: each method must reach >= 0.9 test success within a
// small budget. The env, expert, buffers, networks and updates are all the real ones.
#include <gtest/gtest.h>

#include <filesystem>

#include "cfgail/nn/blas.h"
#include "cfgail/run/trainer.h"
#include "cfgail/train/presets.h"

namespace cfgail::train {
namespace {
using run::Trainer;
namespace fs = std::filesystem;

// `preset` (non-empty) is applied to the config first, as `cfgail train --preset` does
double TrainReach(const std::string& method, int epochs, int cycles, bool bf16 = false,
                  const std::string& preset = "") {
  TrainConfig c;
  if (!preset.empty()) {
    Json j = c.ToJson();
    j["method"] = method;
    ApplyPreset(j, preset);
    c = TrainConfig::FromJson(j);
  }
  c.ddpg.bf16_matmul = bf16;
  c.env = "FetchReach";
  c.method = ParseMethod(method);
  c.seed = 1;
  c.epochs = epochs;
  c.cycles = cycles;
  c.test_episodes = 20;
  c.scm.pretrain_iterations = 300;
  const fs::path run =
      fs::temp_directory_path() / ("cfgail_learning_" + method + (bf16 ? "_bf16" : "") + preset);
  fs::remove_all(run);
  auto trainer = Trainer::Create(c, run);
  trainer->Train(0, true);
  const double success = trainer->Evaluate(50, 12345);
  std::printf("%s%s%s on FetchReach: last epoch test success %.2f, 50-episode eval %.2f\n",
              method.c_str(), bf16 ? " (bf16 matmuls)" : "",
              preset.empty() ? "" : (" " + preset).c_str(), trainer->LastTestSuccess(), success);
  return success;
}

// budgets: epochs of 10 cycles (1,000 env steps each); the imitation methods get no env reward
TEST(LearningTest, HerLearnsFetchReach) { EXPECT_GE(TrainReach("her", 3, 10), 0.9); }
// bfloat16 hidden matmuls: with seed 1, 3 epochs gave 0.90 (float32: 1.00), 4 epochs 1.00
// (where bfloat16 products are native only: emulated, this test takes 20x its time)
TEST(LearningTest, HerWithBf16MatmulsLearnsFetchReach) {
  if (!nn::Bf16ProductPath().native)
    GTEST_SKIP() << "bf16 products: " << nn::Bf16ProductPath().text;
  EXPECT_GE(TrainReach("her", 4, 10, true), 0.9);
}
TEST(LearningTest, GoalGailLearnsFetchReachFromTenDemos) {
  EXPECT_GE(TrainReach("goalgail", 8, 10), 0.9);
}
TEST(LearningTest, CfGoalGailLearnsFetchReachFromTenDemos) {
  EXPECT_GE(TrainReach("cf-goalgail", 8, 10), 0.9);
}
// the goalgail-authors preset (success term, lr 1e-4, D after the policy, noise on D's actions):
// slower than the defaults (lr 1e-4): with seed 1, test success 0.5 at epoch 18, 0.9 at 20, 1.0
// from 22
TEST(LearningTest, GoalGailOnTheAuthorsPresetLearnsFetchReach) {
  EXPECT_GE(TrainReach("goalgail", 24, 10, false, "goalgail-authors"), 0.9);
}

}  // namespace
}  // namespace cfgail::train
