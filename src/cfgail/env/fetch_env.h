// env/fetch_env: FetchEnv, the four Gymnasium-Robotics Fetch tasks (v4 semantics) on the MuJoCo
// 2.2.2 C API as presets (FetchTask) of one class. fetch_spec.md gives every number.
//
// Observation, float64, world frame, velocities multiplied by dt = 0.04 s (metres or radians per
// env step). Push, PickAndPlace and Slide (25 values):
//   index  content                                      unit
//   0-2    grip_pos: site robot0:grip                   m
//   3-5    object_pos: site object0                     m
//   6-8    object_rel_pos = object_pos - grip_pos       m
//   9-10   gripper_state: finger qpos (r, l)            m (0 closed, 0.05 open)
//   11-13  object_rot: Euler (x, y, z) of object0       rad (GR rotations.mat2euler)
//   14-16  object_velp - grip_velp (relative)           m per step
//   17-19  object_velr: angular velocity                rad per step
//   20-22  grip_velp: grip site linear velocity         m per step
//   23-24  gripper_vel: finger qvel (r, l)              m per step
// Reach (10 values): grip_pos 0-2, gripper_state 3-4, grip_velp 5-7, gripper_vel 8-9.
// achieved_goal is object_pos (grip_pos in Reach); desired_goal is the goal (3 values).
//
// Like the reference, PickAndPlace runs no mj_forward after stepping, so its positions describe
// the state before the last substep's integration (fetch_spec.md 1.1); the other tasks are
// consistent. MuJoCo warnings are thrown as cfgail::Error.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <string>
#include <vector>

#include "cfgail/core/rng.h"
#include "cfgail/env/fetch_task.h"
#include "cfgail/env/goal_env.h"
#include "cfgail/env/mujoco_util.h"

namespace cfgail::env {

// observation offsets of the 25-D layout
inline constexpr int kObsGripPos = 0;
inline constexpr int kObsObjectPos = 3;
inline constexpr int kObsObjectRelPos = 6;
inline constexpr int kObsGripperState = 9;
inline constexpr int kObsObjectRot = 11;
inline constexpr int kObsObjectVelp = 14;
inline constexpr int kObsObjectVelr = 17;
inline constexpr int kObsGripVelp = 20;
inline constexpr int kObsGripperVel = 23;
inline constexpr int kObjectObsDim = 25;
// observation offsets of the 10-D Reach layout
inline constexpr int kReachObsGripPos = 0;
inline constexpr int kReachObsGripperState = 3;
inline constexpr int kReachObsGripVelp = 5;
inline constexpr int kReachObsGripperVel = 8;
inline constexpr int kReachObsDim = 10;

inline constexpr int kFetchGoalDim = 3;
inline constexpr int kFetchActionDim = 4;  // dx, dy, dz, gripper

class FetchEnv : public GoalEnv {
 public:
  // Full simulator state plus the step counter, and the gripper_link pose (xpos 3, xquat 4) the
  // next Step anchors the mocap on (stale in PickAndPlace, 1.1).
  struct Snapshot {
    std::vector<double> qpos, qvel, act, mocap_pos, mocap_quat, ctrl, qacc_warmstart;
    double time;
    int step;
    std::vector<double> gripper_anchor;
  };

  // Builds the model of `task` and runs the setup of fetch_spec.md 3.2. Call Reset before Step.
  explicit FetchEnv(const FetchTask& task);

  const std::string& Name() const override { return task_.name; }
  int ObsDim() const override { return task_.has_object ? kObjectObsDim : kReachObsDim; }
  int GoalDim() const override { return kFetchGoalDim; }
  int ActionDim() const override { return kFetchActionDim; }
  int MaxEpisodeSteps() const override { return task_.max_episode_steps; }
  double DistanceThreshold() const override { return task_.distance_threshold; }

  GoalObservation Reset(uint64_t seed) override;
  StepResult Step(const std::vector<double>& action) override;
  void ComputeReward(const double* achieved, const double* desired, int n,
                     double* reward) const override;

  // The current observation, without stepping.
  GoalObservation Observe() const;
  // Replaces the desired goal ([3], finite).
  void SetGoal(const std::vector<double>& goal);
  const std::vector<double>& Goal() const { return goal_; }

  // Saves / restores the simulator state and step counter; the goal is unchanged. Restoring runs
  // mj_forward; replaying the same actions afterwards is bit-identical in every task. (In
  // PickAndPlace, Observe() right after a restore shows fresh positions, not the stale ones.)
  Snapshot SaveSnapshot() const;
  void RestoreSnapshot(const Snapshot& snapshot);

  const mjModel* Model() const { return model_.get(); }
  mjData* Data() { return data_.get(); }
  const mjData* Data() const { return data_.get(); }
  const FetchTask& Task() const { return task_; }
  // env steps taken since Reset
  int StepCount() const { return step_; }
  // grip site position and object height recorded at setup (fetch_spec.md 3.2 step 5)
  const std::array<double, 3>& InitialGripperXpos() const { return initial_gripper_xpos_; }
  double HeightOffset() const { return height_offset_; }

 private:
  void ResolveIds();
  void Setup();
  void Simulate(int n_steps);
  void PlaceObject();
  std::vector<double> SampleGoal();
  void SetMocapFromAction(const std::array<double, 4>& action);

  FetchTask task_;
  ModelPtr model_;
  DataPtr data_;

  // ids resolved once at construction
  int grip_site_ = -1;
  int object_site_ = -1;  // -1 in Reach
  int gripper_body_ = -1;
  int mocap_ = -1;
  int weld_ = -1;
  int r_finger_qpos_ = -1, l_finger_qpos_ = -1;
  int r_finger_dof_ = -1, l_finger_dof_ = -1;
  int object_qpos_ = -1;  // first qpos of object0:joint, -1 in Reach

  // state recorded at setup
  std::array<double, 3> initial_gripper_xpos_{};
  double height_offset_ = 0.0;
  double initial_time_ = 0.0;
  std::vector<double> initial_qpos_, initial_qvel_;

  std::vector<double> goal_;
  Rng rng_;
  int step_ = 0;
  bool started_ = false;
};

}  // namespace cfgail::env
