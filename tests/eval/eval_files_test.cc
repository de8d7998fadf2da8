#include "cfgail/eval/eval_files.h"

#include <gtest/gtest.h>

#include "cfgail/env/goal_env.h"
#include "cfgail/expert/policy.h"
#include "cfgail/train/rollout.h"

namespace cfgail::eval {
namespace {

// the goal probe's episode copy: every desired goal replaced, everything else as recorded
TEST(EvalFilesTest, WithDesiredGoalMovesOnlyTheGoal) {
  auto env = env::MakeEnv("FetchPush");
  auto expert = expert::MakeExpert(*env);
  const data::Episode e = train::RunEpisodes(*env, *expert, 1, 5)[0];
  const double goal[3] = {1.1, 0.7, 0.42};
  const data::Episode moved = WithDesiredGoal(e, goal);
  ASSERT_EQ(moved.desired_goals.size(), e.desired_goals.size());
  for (size_t i = 0; i < moved.desired_goals.size(); ++i) {
    EXPECT_EQ(moved.desired_goals[i], goal[i % 3]) << i;
  }
  EXPECT_EQ(moved.observations, e.observations);
  EXPECT_EQ(moved.achieved_goals, e.achieved_goals);
  EXPECT_EQ(moved.actions, e.actions);
  EXPECT_EQ(moved.success, e.success);
}

}  // namespace
}  // namespace cfgail::eval
