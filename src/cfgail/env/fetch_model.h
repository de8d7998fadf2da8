// env/fetch_model: the MJCF of one Fetch task, composed from the embedded assets/fetch_scene.xml
// and assets/fetch_robot.xml plus the task's floor, table, object and actuators (fetch_spec.md 2).
#pragma once

#include <string>

#include "cfgail/env/fetch_task.h"
#include "cfgail/env/mujoco_util.h"

namespace cfgail::env {

// The complete MJCF text of `task`.
std::string FetchModelXml(const FetchTask& task);

// Compiles FetchModelXml(task); throws Error with MuJoCo's message.
ModelPtr LoadFetchModel(const FetchTask& task);

}  // namespace cfgail::env
