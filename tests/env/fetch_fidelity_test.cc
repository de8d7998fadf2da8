// Fidelity regression tests against fetch_spec.md sections 2, 3 and 6: compiled model layout,
// settled setup state, gripper motion, finger servos, object behaviour and trivial-policy success.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cfgail/env/fetch_env.h"
#include "env_test_util.h"

namespace cfgail::env {
namespace {

using FetchFidelityTest = MujocoTest;

struct ModelSizes {
  const char* task;
  int nq, nv, nu, nbody, njnt, nsite, nmocap, neq;
};

// fetch_spec.md 2.2, measured compiled sizes
TEST_F(FetchFidelityTest, CompiledSizes) {
  const ModelSizes expected[] = {{"FetchReach", 15, 15, 0, 32, 15, 2, 1, 1},
                                 {"FetchPush", 22, 21, 0, 33, 16, 3, 1, 1},
                                 {"FetchSlide", 22, 21, 0, 33, 16, 3, 1, 1},
                                 {"FetchPickAndPlace", 22, 21, 2, 33, 16, 3, 1, 1}};
  for (const ModelSizes& e : expected) {
    FetchEnv env(FetchTaskByName(e.task));
    const mjModel* m = env.Model();
    EXPECT_EQ(m->nq, e.nq) << e.task;
    EXPECT_EQ(m->nv, e.nv) << e.task;
    EXPECT_EQ(m->nu, e.nu) << e.task;
    EXPECT_EQ(m->nbody, e.nbody) << e.task;
    EXPECT_EQ(m->njnt, e.njnt) << e.task;
    EXPECT_EQ(m->nsite, e.nsite) << e.task;
    EXPECT_EQ(m->nmocap, e.nmocap) << e.task;
    EXPECT_EQ(m->neq, e.neq) << e.task;
  }
}

// fetch_spec.md 2.2: joint order fixes the qpos layout
TEST_F(FetchFidelityTest, QposLayout) {
  const char* joints[] = {"robot0:slide0",
                          "robot0:slide1",
                          "robot0:slide2",
                          "robot0:torso_lift_joint",
                          "robot0:head_pan_joint",
                          "robot0:head_tilt_joint",
                          "robot0:shoulder_pan_joint",
                          "robot0:shoulder_lift_joint",
                          "robot0:upperarm_roll_joint",
                          "robot0:elbow_flex_joint",
                          "robot0:forearm_roll_joint",
                          "robot0:wrist_flex_joint",
                          "robot0:wrist_roll_joint",
                          "robot0:r_gripper_finger_joint",
                          "robot0:l_gripper_finger_joint",
                          "object0:joint"};
  FetchEnv env(FetchTaskByName("FetchPickAndPlace"));
  const mjModel* m = env.Model();
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, joints[i])], i) << joints[i];
  }
  EXPECT_STREQ(mj_id2name(m, mjOBJ_ACTUATOR, 0), "robot0:l_gripper_finger_joint");
  EXPECT_STREQ(mj_id2name(m, mjOBJ_ACTUATOR, 1), "robot0:r_gripper_finger_joint");
}

struct SetupState {
  const char* task;
  double grip[3];
  double height_offset;  // 0 for Reach
};

// fetch_spec.md 3.2, measured with the original mesh model
TEST_F(FetchFidelityTest, SettledSetupState) {
  const SetupState expected[] = {{"FetchReach", {1.34186, 0.74910, 0.53471}, 0.0},
                                 {"FetchPush", {1.34821, 0.74895, 0.41362}, 0.42470},
                                 {"FetchPickAndPlace", {1.34196, 0.74910, 0.53471}, 0.42470},
                                 {"FetchSlide", {0.99612, 0.74891, 0.41267}, 0.41402}};
  for (const SetupState& e : expected) {
    FetchEnv env(FetchTaskByName(e.task));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(env.InitialGripperXpos()[k], e.grip[k], 2e-3) << e.task;
    if (e.height_offset > 0) EXPECT_NEAR(env.HeightOffset(), e.height_offset, 1e-3) << e.task;
    // gripper pointing down: xquat close to (0.7071, 0, 0.7071, 0)
    const int body = mj_name2id(env.Model(), mjOBJ_BODY, "robot0:gripper_link");
    const double* q = env.Data()->xquat + 4 * body;
    EXPECT_NEAR(q[0], M_SQRT1_2, 1e-3) << e.task;
    EXPECT_NEAR(q[2], M_SQRT1_2, 1e-3) << e.task;
  }
}

// fetch_spec.md 3.2: settled Reach arm qpos (GR issue #251)
TEST_F(FetchFidelityTest, SettledReachQpos) {
  const double expected[] = {0.4049,  0.48,    0.0,      0.00125,  0.0,
                             0.06003, 0.00969, -0.82613, -0.00309, 1.44487,
                             0.00257, 0.95200, 0.00593,  0.0,      0.0};
  FetchEnv env(FetchTaskByName("FetchReach"));
  for (int i = 0; i < 15; ++i) EXPECT_NEAR(env.Data()->qpos[i], expected[i], 2e-3) << i;
}

// fetch_spec.md 6: saturated +x moves the grip about 0.032 m per step until the reach limit
TEST_F(FetchFidelityTest, SaturatedMotion) {
  FetchEnv env(FetchTaskByName("FetchReach"));
  env.Reset(0);
  const double expected_x[] = {1.371, 1.403, 1.435, 1.465, 1.494, 1.516};
  double previous = env.Observe().observation[kReachObsGripPos];
  for (int t = 0; t < 6; ++t) {
    const double x = env.Step({1, 0, 0, 0}).obs.observation[kReachObsGripPos];
    EXPECT_NEAR(x, expected_x[t], 3e-3) << "step " << t;
    if (t < 4) EXPECT_NEAR(x - previous, 0.032, 4e-3) << "step " << t;
    previous = x;
  }
  for (int t = 0; t < 10; ++t) env.Step({1, 0, 0, 0});
  EXPECT_NEAR(env.Observe().observation[kReachObsGripPos], 1.54, 0.02);  // reach limit
  // saturated +z climbs about 0.033 per step
  env.Reset(0);
  const double z0 = env.Observe().observation[kReachObsGripPos + 2];
  for (int t = 1; t <= 3; ++t) {
    const double z = env.Step({0, 0, 1, 0}).obs.observation[kReachObsGripPos + 2];
    EXPECT_NEAR((z - z0) / t, 0.033, 4e-3) << "step " << t;
  }
}

// fetch_spec.md 1.2: with zero action the gripper sags from 0.5347 to about 0.526 in 50 steps
TEST_F(FetchFidelityTest, ZeroActionSag) {
  FetchEnv env(FetchTaskByName("FetchReach"));
  env.Reset(0);
  for (int t = 0; t < 50; ++t) env.Step({0, 0, 0, 0});
  EXPECT_NEAR(env.Observe().observation[kReachObsGripPos + 2], 0.526, 2e-3);
}

// fetch_spec.md 1.4: finger servo response, opening from closed then closing from open
TEST_F(FetchFidelityTest, FingerServoResponse) {
  FetchEnv env(FetchTaskByName("FetchPickAndPlace"));
  env.Reset(0);
  const double opening[] = {0.041, 0.052, 0.050};
  for (double q : opening) {
    const StepResult r = env.Step({0, 0, 0, 1});
    EXPECT_NEAR(r.obs.observation[kObsGripperState], q, 2e-3);
    EXPECT_NEAR(r.obs.observation[kObsGripperState + 1], q, 2e-3);
  }
  const double closing[] = {0.040, 0.018, 0.0};
  for (double q : closing) {
    EXPECT_NEAR(env.Step({0, 0, 0, -1}).obs.observation[kObsGripperState], q, 3e-3);
  }
}

// fetch_spec.md 6: the block rests at 0.4247 and stays put under zero action
TEST_F(FetchFidelityTest, PushBlockStaysStillUnderZeroAction) {
  FetchEnv env(FetchTaskByName("FetchPush"));
  for (uint64_t seed : {0u, 1u, 2u}) {
    const GoalObservation start = env.Reset(seed);
    EXPECT_NEAR(start.observation[kObsObjectPos + 2], 0.4247, 1e-3);
    StepResult r;
    for (int t = 0; t < 50; ++t) r = env.Step({0, 0, 0, 0});
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(r.obs.observation[kObsObjectPos + k], start.observation[kObsObjectPos + k], 1e-3);
    }
  }
}

// fetch_spec.md 6: the puck rests near 0.414 and slides on the low-friction table
TEST_F(FetchFidelityTest, PuckSlides) {
  FetchEnv env(FetchTaskByName("FetchSlide"));
  const GoalObservation start = env.Reset(3);
  EXPECT_NEAR(start.observation[kObsObjectPos + 2], 0.414, 3e-3);
  // launch the puck at 1 m/s along +x
  const int joint = mj_name2id(env.Model(), mjOBJ_JOINT, "object0:joint");
  env.Data()->qvel[env.Model()->jnt_dofadr[joint]] = 1.0;
  const double dt = 0.04;
  double speed_at_1 = 0;
  double speed_at_11 = 0;
  for (int t = 1; t <= 30; ++t) {
    const std::vector<double> o = env.Step({0, 0, 0, 0}).obs.observation;
    const double speed = (o[kObsObjectVelp] + o[kObsGripVelp]) / dt;  // absolute, m/s
    if (t == 1) speed_at_1 = speed;
    if (t == 11) speed_at_11 = speed;
  }
  const double deceleration = (speed_at_1 - speed_at_11) / (10 * dt);
  EXPECT_GT(deceleration, 0.5);  // reference 0.7 m/s^2 after a strike, mu g = 0.98
  EXPECT_LT(deceleration, 1.2);
  const double travel = env.Observe().observation[kObsObjectPos] - start.observation[kObsObjectPos];
  EXPECT_GT(travel, 0.4);
  EXPECT_LT(travel, 0.8);
}

// the gripper, lowered behind the puck, strikes it along +x and the puck slides away
TEST_F(FetchFidelityTest, PuckSlidesWhenStruck) {
  FetchEnv env(FetchTaskByName("FetchSlide"));
  GoalObservation obs = env.Reset(0);
  const double start_x = obs.observation[kObsObjectPos];
  const double gain = 10.0;
  // target: 6 cm behind the puck (-x), first 6 cm above it, then down at table height
  auto track = [&](double height, int steps) {
    for (int t = 0; t < steps; ++t) {
      const std::vector<double>& o = obs.observation;
      const double target[3] = {o[kObsObjectPos] - 0.06, o[kObsObjectPos + 1],
                                o[kObsObjectPos + 2] + height};
      std::vector<double> action(4, 0.0);
      for (int k = 0; k < 3; ++k) action[k] = gain * (target[k] - o[kObsGripPos + k]);
      obs = env.Step(action).obs;
    }
  };
  track(0.06, 15);
  track(0.0, 6);
  ASSERT_LT(obs.observation[kObsGripPos + 2] - obs.observation[kObsObjectPos + 2], 0.01);
  // strike, then pull back and watch
  for (int t = 0; t < 3; ++t) obs = env.Step({1, 0, 0, 0}).obs;
  double peak_speed = 0.0;
  for (int t = 0; t < 8; ++t) {
    obs = env.Step({t == 0 ? -0.3 : 0.0, 0, 0, 0}).obs;
    const double v = (obs.observation[kObsObjectVelp] + obs.observation[kObsGripVelp]) / 0.04;
    peak_speed = std::max(peak_speed, v);
  }
  EXPECT_GT(peak_speed, 0.5);
  EXPECT_GT(obs.observation[kObsObjectPos] - start_x, 0.15);
  EXPECT_NEAR(obs.observation[kObsObjectPos + 2], 0.414, 5e-3);  // still on the table
}

// fetch_spec.md 6: zero-action and uniform-random success at the final step stay rare
class TrivialPolicyTest : public MujocoTaskTest {};

TEST_P(TrivialPolicyTest, SuccessRatesAreLow) {
  FetchEnv env(FetchTaskByName(GetParam()));
  Rng rng(17);
  const int episodes = 100;
  int zero = 0;
  int random = 0;
  for (int e = 0; e < episodes; ++e) {
    zero += FinalSuccess(env, 1000 + e, nullptr);
    random += FinalSuccess(env, 1000 + e, &rng);
  }
  RecordProperty("zero_success", zero);
  RecordProperty("random_success", random);
  EXPECT_LE(zero, 15) << "zero-action successes out of " << episodes;
  EXPECT_LE(random, 15) << "random-action successes out of " << episodes;
}

INSTANTIATE_TEST_SUITE_P(AllTasks, TrivialPolicyTest, ::testing::ValuesIn(EnvNames()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace cfgail::env
