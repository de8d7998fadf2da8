// Shared helpers of the env tests: a fixture that fails on any MuJoCo warning, and seeded rollouts.
#pragma once

#include <gtest/gtest.h>

#include <vector>

#include "cfgail/core/rng.h"
#include "cfgail/env/fetch_env.h"
#include "cfgail/env/mujoco_util.h"

namespace cfgail::env {

// Fails the test if MuJoCo reported any warning while it ran.
class MujocoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    InstallMujocoHandlers();
    warnings_at_start_ = MujocoWarningCount();
  }
  void TearDown() override {
    EXPECT_EQ(MujocoWarningCount(), warnings_at_start_) << "MuJoCo reported a warning";
  }

 private:
  int warnings_at_start_ = 0;
};

// The same, parameterised by task name.
class MujocoTaskTest : public ::testing::WithParamInterface<std::string>, public MujocoTest {};

// a uniform action in [-1, 1]^4
inline std::vector<double> RandomAction(Rng& rng) {
  return {rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1)};
}

// success at the final step of one episode of `policy` (zero action, or uniform random from `rng`)
inline bool FinalSuccess(FetchEnv& env, uint64_t seed, Rng* rng) {
  env.Reset(seed);
  StepResult result;
  for (int t = 0; t < env.MaxEpisodeSteps(); ++t) {
    result = env.Step(rng ? RandomAction(*rng) : std::vector<double>{0, 0, 0, 0});
  }
  return result.is_success;
}

}  // namespace cfgail::env
