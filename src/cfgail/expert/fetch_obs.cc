#include "cfgail/expert/fetch_obs.h"

#include <algorithm>
#include <string>

#include "cfgail/core/error.h"
#include "cfgail/env/fetch_env.h"

namespace cfgail::expert {
namespace {

using env::kObjectObsDim;
using env::kReachObsDim;

Vec3 At(const std::vector<double>& v, int i) { return {v[i], v[i + 1], v[i + 2]}; }

}  // namespace

Vec3 UnitXy(const Vec3& v) {
  const double n = v.Xy().Norm();
  if (n < 1e-12) return {1.0, 0.0, 0.0};
  return v.Xy() * (1.0 / n);
}

FetchView ViewOf(const env::GoalObservation& obs) {
  const auto& o = obs.observation;
  const int dim = static_cast<int>(o.size());
  if (dim != kReachObsDim && dim != kObjectObsDim) {
    throw Error("expert: observation has " + std::to_string(dim) + " values, expected " +
                std::to_string(kReachObsDim) + " or " + std::to_string(kObjectObsDim));
  }
  if (static_cast<int>(obs.desired_goal.size()) != env::kFetchGoalDim) {
    throw Error("expert: desired_goal has " + std::to_string(obs.desired_goal.size()) +
                " values, expected 3");
  }
  FetchView view;
  view.goal = At(obs.desired_goal, 0);
  // reach: grip_pos, gripper_state, grip_velp
  if (dim == kReachObsDim) {
    view.grip = At(o, env::kReachObsGripPos);
    view.finger_sum = o[env::kReachObsGripperState] + o[env::kReachObsGripperState + 1];
    view.grip_vel = At(o, env::kReachObsGripVelp) * (1.0 / kEnvDt);
    return view;
  }
  // object tasks: the velocities are per step, the object's relative to the grip site
  view.grip = At(o, env::kObsGripPos);
  view.object = At(o, env::kObsObjectPos);
  view.rel = At(o, env::kObsObjectRelPos);
  view.finger_sum = o[env::kObsGripperState] + o[env::kObsGripperState + 1];
  view.grip_vel = At(o, env::kObsGripVelp) * (1.0 / kEnvDt);
  view.object_vel = (At(o, env::kObsObjectVelp) + At(o, env::kObsGripVelp)) * (1.0 / kEnvDt);
  return view;
}

std::vector<double> ClippedAction(const Vec3& xyz, double gripper) {
  auto clip = [](double v) { return std::clamp(v, -1.0, 1.0); };
  return {clip(xyz.x), clip(xyz.y), clip(xyz.z), clip(gripper)};
}

}  // namespace cfgail::expert
