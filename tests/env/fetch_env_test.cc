// Contract tests of FetchEnv on every task: dimensions, reward recomputation, determinism, reset
// distributions, snapshots, blocked gripper, and errors on bad input.
#include "cfgail/env/fetch_env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cfgail/core/error.h"
#include "env_test_util.h"

namespace cfgail::env {
namespace {

// every observation, goal and reward of one seeded random-action episode
std::vector<std::vector<double>> Rollout(FetchEnv& env, uint64_t seed) {
  Rng rng(seed + 1);
  std::vector<std::vector<double>> trace;
  GoalObservation obs = env.Reset(seed);
  trace.push_back(obs.observation);
  trace.push_back(obs.desired_goal);
  for (int t = 0; t < env.MaxEpisodeSteps(); ++t) {
    const StepResult r = env.Step(RandomAction(rng));
    trace.push_back(r.obs.observation);
    trace.push_back(r.obs.achieved_goal);
    trace.push_back({r.reward, double(r.is_success), double(r.truncated)});
  }
  return trace;
}

void ExpectThrowsMentioning(const std::function<void()>& call, const std::string& text) {
  try {
    call();
    FAIL() << "expected Error mentioning '" << text << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

using FetchEnvTest = MujocoTaskTest;

TEST_P(FetchEnvTest, Dimensions) {
  FetchEnv env(FetchTaskByName(GetParam()));
  const int obs_dim = GetParam() == "FetchReach" ? 10 : 25;
  EXPECT_EQ(env.ObsDim(), obs_dim);
  EXPECT_EQ(env.GoalDim(), 3);
  EXPECT_EQ(env.ActionDim(), 4);
  EXPECT_EQ(env.MaxEpisodeSteps(), 50);
  EXPECT_EQ(env.DistanceThreshold(), 0.05);
  const GoalObservation obs = env.Reset(0);
  EXPECT_EQ(static_cast<int>(obs.observation.size()), obs_dim);
  EXPECT_EQ(obs.achieved_goal.size(), 3u);
  EXPECT_EQ(obs.desired_goal.size(), 3u);
  const StepResult r = env.Step({0, 0, 0, 0});
  EXPECT_EQ(static_cast<int>(r.obs.observation.size()), obs_dim);
}

TEST_P(FetchEnvTest, StepRewardEqualsRecomputedReward) {
  FetchEnv env(FetchTaskByName(GetParam()));
  Rng rng(11);
  for (uint64_t seed : {1u, 2u}) {
    env.Reset(seed);
    std::vector<double> achieved, desired, rewards;
    for (int t = 1; t <= env.MaxEpisodeSteps(); ++t) {
      const StepResult r = env.Step(RandomAction(rng));
      achieved.insert(achieved.end(), r.obs.achieved_goal.begin(), r.obs.achieved_goal.end());
      desired.insert(desired.end(), r.obs.desired_goal.begin(), r.obs.desired_goal.end());
      rewards.push_back(r.reward);
      EXPECT_FALSE(r.terminated);
      EXPECT_EQ(r.truncated, t == env.MaxEpisodeSteps());
      EXPECT_EQ(r.is_success, GoalReached(r.obs.achieved_goal.data(), r.obs.desired_goal.data(), 3,
                                          env.DistanceThreshold()));
    }
    std::vector<double> recomputed(rewards.size());
    env.ComputeReward(achieved.data(), desired.data(), rewards.size(), recomputed.data());
    EXPECT_EQ(recomputed, rewards);
  }
}

TEST_P(FetchEnvTest, ObservationParts) {
  FetchEnv env(FetchTaskByName(GetParam()));
  env.Reset(4);
  const StepResult r = env.Step({0.5, -0.5, 0.2, 0});
  const std::vector<double>& o = r.obs.observation;
  EXPECT_EQ(r.obs.desired_goal, env.Goal());
  if (!env.Task().has_object) {
    EXPECT_EQ(r.obs.achieved_goal, std::vector<double>(o.begin(), o.begin() + 3));
    return;
  }
  EXPECT_EQ(r.obs.achieved_goal,
            std::vector<double>(o.begin() + kObsObjectPos, o.begin() + kObsObjectPos + 3));
  for (int k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(o[kObsObjectRelPos + k], o[kObsObjectPos + k] - o[kObsGripPos + k]);
  }
}

TEST_P(FetchEnvTest, SameSeedIsBitIdentical) {
  FetchEnv a(FetchTaskByName(GetParam()));
  FetchEnv b(FetchTaskByName(GetParam()));
  const auto first = Rollout(a, 7);
  Rollout(a, 8);  // an episode in between must not leak into the next one
  EXPECT_EQ(Rollout(a, 7), first);
  EXPECT_EQ(Rollout(b, 7), first);
}

TEST_P(FetchEnvTest, DifferentSeedsGiveDifferentGoals) {
  FetchEnv env(FetchTaskByName(GetParam()));
  const std::vector<double> goal = env.Reset(1).desired_goal;
  EXPECT_NE(env.Reset(2).desired_goal, goal);
  EXPECT_NE(env.Reset(3).desired_goal, goal);
}

TEST_P(FetchEnvTest, ResetDistributionsMatchSpec) {
  FetchEnv env(FetchTaskByName(GetParam()));
  const FetchTask& task = env.Task();
  const auto& g0 = env.InitialGripperXpos();
  int in_air = 0;
  const int n = 300;
  for (int seed = 0; seed < n; ++seed) {
    const GoalObservation obs = env.Reset(seed);
    const std::vector<double>& goal = obs.desired_goal;
    for (int k = 0; k < 2; ++k) {
      const double lo = g0[k] + task.target_offset[k] - task.target_range;
      EXPECT_GE(goal[k], lo);
      EXPECT_LE(goal[k], lo + 2 * task.target_range);
    }
    if (!task.has_object) {
      EXPECT_NEAR(goal[2], g0[2], task.target_range);
      continue;
    }
    // object xy within +-obj_range of the gripper, at least 0.1 away
    const double dx = obs.observation[kObsObjectPos] - g0[0];
    const double dy = obs.observation[kObsObjectPos + 1] - g0[1];
    EXPECT_LE(std::fabs(dx), task.obj_range);
    EXPECT_LE(std::fabs(dy), task.obj_range);
    EXPECT_GE(std::hypot(dx, dy), kMinObjectGripperDistance);
    // goal on the table, or (PickAndPlace) up to 0.45 above it
    EXPECT_GE(goal[2], env.HeightOffset());
    EXPECT_LE(goal[2], env.HeightOffset() + (task.target_in_the_air ? kMaxAirGoalHeight : 0.0));
    in_air += goal[2] > env.HeightOffset();
  }
  if (task.has_object && task.target_in_the_air) {
    EXPECT_NEAR(in_air / double(n), 0.5, 0.1);
  } else {
    EXPECT_EQ(in_air, 0);
  }
}

TEST_P(FetchEnvTest, SnapshotRestoreReplays) {
  FetchEnv env(FetchTaskByName(GetParam()));
  Rng rng(3);
  env.Reset(5);
  for (int t = 0; t < 10; ++t) env.Step(RandomAction(rng));
  const FetchEnv::Snapshot snapshot = env.SaveSnapshot();
  std::vector<std::vector<double>> actions, observations;
  for (int t = 0; t < 10; ++t) {
    actions.push_back(RandomAction(rng));
    observations.push_back(env.Step(actions.back()).obs.observation);
  }
  env.RestoreSnapshot(snapshot);
  EXPECT_EQ(env.StepCount(), 10);
  for (int t = 0; t < 10; ++t) {
    EXPECT_EQ(env.Step(actions[t]).obs.observation, observations[t]) << "step " << t;
  }
}

TEST_P(FetchEnvTest, GripperIsBlockedExceptInPickAndPlace) {
  FetchEnv env(FetchTaskByName(GetParam()));
  env.Reset(0);
  const int state = env.Task().has_object ? kObsGripperState : kReachObsGripperState;
  const StepResult r = env.Step({0, 0, 0, 1});
  if (env.Task().block_gripper) {
    EXPECT_EQ(env.Model()->nu, 0);
    EXPECT_EQ(r.obs.observation[state], 0.0);
    EXPECT_EQ(r.obs.observation[state + 1], 0.0);
  } else {
    EXPECT_EQ(env.Model()->nu, 2);
    EXPECT_GT(r.obs.observation[state], 0.03);
    EXPECT_GT(r.obs.observation[state + 1], 0.03);
  }
}

TEST_P(FetchEnvTest, BadInputThrows) {
  FetchEnv env(FetchTaskByName(GetParam()));
  ExpectThrowsMentioning([&] { env.Step({0, 0, 0, 0}); }, "before Reset");
  env.Reset(0);
  ExpectThrowsMentioning([&] { env.Step({0, 0, 0}); }, "action has 3 values, expected 4");
  ExpectThrowsMentioning([&] { env.Step({0, 0, 0, 0, 0}); }, "action has 5 values");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ExpectThrowsMentioning([&] { env.Step({0, nan, 0, 0}); }, "action[1] is not finite");
  ExpectThrowsMentioning([&] { env.Step({0, 0, 0, INFINITY}); }, "action[3] is not finite");
  ExpectThrowsMentioning([&] { env.SetGoal({1, 2}); }, "goal has 2 values");
  FetchEnv::Snapshot snapshot = env.SaveSnapshot();
  snapshot.qpos.pop_back();
  ExpectThrowsMentioning([&] { env.RestoreSnapshot(snapshot); }, "qpos has");
  // the env still works after rejected input
  EXPECT_NO_THROW(env.Step({2, -2, 0, 0}));
}

INSTANTIATE_TEST_SUITE_P(AllTasks, FetchEnvTest, ::testing::ValuesIn(EnvNames()),
                         [](const auto& info) { return info.param; });

// a simulator blow-up surfaces as an Error naming the MuJoCo warning (outside the warning fixture)
TEST(FetchEnvWarningTest, NanStateThrowsNamedWarning) {
  FetchEnv env(FetchTaskByName("FetchPush"));
  env.Reset(0);
  env.Data()->qvel[0] = std::numeric_limits<double>::quiet_NaN();
  try {
    env.Step({0, 0, 0, 0});
    FAIL() << "expected Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("BADQVEL"), std::string::npos) << e.what();
  }
  // a reset makes the env usable again
  env.Reset(0);
  EXPECT_NO_THROW(env.Step({0, 0, 0, 0}));
}

}  // namespace
}  // namespace cfgail::env
