// Tests of the task-independent GoalEnv functions: sparse reward, success test, task registry.
#include "cfgail/env/goal_env.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cfgail/core/error.h"

namespace cfgail::env {
namespace {

TEST(SparseGoalRewardTest, BatchedHandValues) {
  // distances 0, 0.03, 0.05 (exactly the threshold), 0.2
  const double achieved[] = {1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  const double desired[] = {1, 1, 1, 0.03, 0, 0, 0, 0.05, 0, 0, 0, 0.2};
  double reward[4];
  SparseGoalReward(achieved, desired, 4, 3, 0.05, reward);
  EXPECT_EQ(reward[0], 0.0);
  EXPECT_EQ(reward[1], 0.0);
  EXPECT_EQ(reward[2], 0.0);  // -(d > threshold)
  EXPECT_EQ(reward[3], -1.0);
}

TEST(SparseGoalRewardTest, ANanGoalIsAFailureAsGoalReachedSays) {
  const double achieved[] = {std::nan(""), 0, 0};
  const double desired[] = {0, 0, 0};
  double reward[1];
  SparseGoalReward(achieved, desired, 1, 3, 0.05, reward);
  EXPECT_EQ(reward[0], -1.0);
  EXPECT_FALSE(GoalReached(achieved, desired, 3, 0.05));
}

TEST(GoalReachedTest, StrictThreshold) {
  const double origin[] = {0, 0, 0};
  const double near[] = {0.02, 0.02, 0.02};
  const double edge[] = {0.05, 0, 0};
  EXPECT_TRUE(GoalReached(origin, near, 3, 0.05));
  EXPECT_FALSE(GoalReached(origin, edge, 3, 0.05));  // d < threshold
}

TEST(EnvNamesTest, FourFetchTasks) {
  EXPECT_EQ(EnvNames(), (std::vector<std::string>{"FetchReach", "FetchPush", "FetchPickAndPlace",
                                                  "FetchSlide"}));
  for (const std::string& name : EnvNames()) EXPECT_EQ(MakeEnv(name)->Name(), name);
}

TEST(MakeEnvTest, UnknownNameListsValidNames) {
  try {
    MakeEnv("FetchPull");
    FAIL() << "expected Error";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("FetchPull"), std::string::npos) << message;
    for (const std::string& name : EnvNames()) {
      EXPECT_NE(message.find(name), std::string::npos) << message;
    }
  }
}

}  // namespace
}  // namespace cfgail::env
