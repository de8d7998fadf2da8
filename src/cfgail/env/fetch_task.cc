#include "cfgail/env/fetch_task.h"

#include <vector>

#include "cfgail/env/goal_env.h"

namespace cfgail::env {
namespace {

// the four presets of fetch_spec.md 3.1, in EnvNames() order
std::vector<FetchTask> MakePresets() {
  FetchTask reach;
  reach.name = "FetchReach";
  reach.scene = FetchScene::kReach;
  reach.gripper_extra_height = 0.2;
  reach.target_in_the_air = true;
  reach.base_slides = {0.4049, 0.48, 0.0};

  FetchTask push;
  push.name = "FetchPush";
  push.scene = FetchScene::kBlock;
  push.has_object = true;

  FetchTask pick = push;
  pick.name = "FetchPickAndPlace";
  pick.block_gripper = false;
  pick.gripper_extra_height = 0.2;
  pick.target_in_the_air = true;

  FetchTask slide = push;
  slide.name = "FetchSlide";
  slide.scene = FetchScene::kPuck;
  slide.gripper_extra_height = -0.02;
  slide.target_offset = {0.4, 0.0, 0.0};
  slide.obj_range = 0.1;
  slide.target_range = 0.3;
  slide.base_slides = {0.05, 0.48, 0.0};
  slide.object_qpos = {1.7, 1.1, 0.41, 1.0, 0.0, 0.0, 0.0};
  return {reach, push, pick, slide};
}

}  // namespace

const FetchTask& FetchTaskByName(const std::string& name) {
  static const std::vector<FetchTask> kPresets = MakePresets();  // in EnvNames() order
  return kPresets.at(EnvIndex(name));
}

}  // namespace cfgail::env
