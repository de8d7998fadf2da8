#include "cfgail/train/rollout.h"

#include <gtest/gtest.h>

#include "cfgail/core/rng.h"
#include "cfgail/env/goal_env.h"
#include "cfgail/expert/policy.h"

namespace cfgail::train {
namespace {

// recording the same seed twice gives identical arrays; another seed gives other goals
TEST(RolloutTest, RecordingIsReproducible) {
  for (const std::string& name : env::EnvNames()) {
    auto env = env::MakeEnv(name);
    auto expert = expert::MakeExpert(*env);
    const auto a = RunEpisodes(*env, *expert, 2, 5);
    const auto b = RunEpisodes(*env, *expert, 2, 5);
    const auto c = RunEpisodes(*env, *expert, 2, 6);
    ASSERT_EQ(a.size(), 2u);
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].observations, b[i].observations) << name;
      EXPECT_EQ(a[i].actions, b[i].actions) << name;
      EXPECT_EQ(a[i].desired_goals, b[i].desired_goals) << name;
      EXPECT_NE(a[i].desired_goals, c[i].desired_goals) << name;
      EXPECT_EQ(a[i].Steps(), env->MaxEpisodeSteps());
      EXPECT_EQ(a[i].observations.size(), static_cast<size_t>(a[i].Steps() + 1) * env->ObsDim());
      EXPECT_EQ(a[i].truncations.back(), 1);
    }
  }
}

TEST(RolloutTest, ExplorationKeepsActionsInRange) {
  auto env = env::MakeEnv("FetchPush");
  auto expert = expert::MakeExpert(*env);
  Rng rng(1);
  ExplorationPolicy explorer(*expert, 0.2, 0.3, rng);
  const data::Episode e = RunEpisode(*env, explorer, 3);
  for (double a : e.actions) {
    EXPECT_GE(a, -1.0);
    EXPECT_LE(a, 1.0);
  }
  EXPECT_EQ(SuccessRate({e, e}), e.FinalSuccess() ? 1.0 : 0.0);
}

}  // namespace
}  // namespace cfgail::train
