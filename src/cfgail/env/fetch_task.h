// env/fetch_task: the constants that make the four Fetch tasks presets of one FetchEnv
// (fetch_spec.md section 3.1), and the constants of the action mapping and setup (1.2, 3.2, 3.3).
#pragma once

#include <array>
#include <string>

namespace cfgail::env {

// Table, floor and object variant of the scene (fetch_spec.md 2.1).
enum class FetchScene {
  kReach,  // standard table, no object
  kBlock,  // standard table, 5 cm cube of 2 kg (Push, PickAndPlace)
  kPuck,   // long low-friction table, cylinder puck of 2 kg (Slide)
};

struct FetchTask {
  std::string name;
  FetchScene scene = FetchScene::kReach;
  bool has_object = false;
  bool block_gripper = true;          // fingers held closed, no actuators
  double gripper_extra_height = 0.0;  // added to the mocap target z at setup (m)
  bool target_in_the_air = false;     // goals lifted by U(0, 0.45) with probability 0.5
  std::array<double, 3> target_offset = {0.0, 0.0, 0.0};  // added to sampled goals (m)
  double obj_range = 0.15;           // object xy drawn within +-obj_range of the gripper (m)
  double target_range = 0.15;        // goal drawn within +-target_range of the gripper (m)
  double distance_threshold = 0.05;  // success when ||achieved - desired|| < this (m)
  std::array<double, 3> base_slides = {0.405, 0.48, 0.0};  // initial qpos of slide0..2 (m)
  std::array<double, 7> object_qpos = {1.25, 0.53, 0.4, 1.0, 0.0, 0.0, 0.0};  // pos + quat
  int n_substeps = 20;  // mj_step calls per env step
  int max_episode_steps = 50;
};

// action mapping (1.2): metres of mocap lead per unit action, and the added quaternion (w,x,y,z)
inline constexpr double kActionPositionScale = 0.05;
inline constexpr std::array<double, 4> kGripperDownQuat = {1.0, 0.0, 1.0, 0.0};
// setup (3.2): mocap target relative to the qpos0 grip site, and settle length in env steps
inline constexpr std::array<double, 3> kInitialMocapOffset = {-0.498, 0.005, -0.431};
inline constexpr int kSettleEnvSteps = 10;
// reset (3.3): minimum object distance from the gripper, air-goal probability and height
inline constexpr double kMinObjectGripperDistance = 0.1;
inline constexpr double kAirGoalProbability = 0.5;
inline constexpr double kMaxAirGoalHeight = 0.45;

// The preset for FetchReach, FetchPush, FetchPickAndPlace or FetchSlide; throws Error listing the
// valid names otherwise.
const FetchTask& FetchTaskByName(const std::string& name);

}  // namespace cfgail::env
