// expert: the Policy interface (goal observation -> action) and the scripted experts of each task.
// Any policy, a trained one included, can be recorded through this interface. Never includes
// LibTorch.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "cfgail/env/goal_env.h"

namespace cfgail::expert {

class Policy {
 public:
  virtual ~Policy() = default;
  // Called at the start of every episode.
  virtual void Reset() {}
  // obs -> action [action_dim] in [-1, 1].
  virtual std::vector<double> Act(const env::GoalObservation& obs) = 0;
  // Name stored in datasets as algorithm_name.
  virtual std::string Name() const = 0;
};

// The scripted expert for env.Name(). It may keep a pointer to `env` (the Slide expert plans on a
// copy of the simulator state), so `env` must outlive it. Throws Error for an env with no expert.
// Reach, Push and PickAndPlace experts are stateless: Act(obs) == ExpertAction(env.Name(), obs).
// The Slide expert (FetchSlide, on a FetchEnv) approaches like ExpertAction, then plans its strike
// once per episode by simulating candidate strikes from snapshots of `env`.
std::unique_ptr<Policy> MakeExpert(env::GoalEnv& env);

// The stateless scripted expert of task `env_name`: a pure function of one goal observation
// (state and goal), the script's phase read off the observation. This is the expert's true action
// for any goal, the target of counterfactual-quality measurements ("what would the expert do in
// state s for goal g'"). For FetchSlide it is the plain striker (fetch_spec.md 8.5), which needs no
// simulator. Returns [4] in [-1, 1]; throws Error for an unknown task or a wrong observation size.
std::vector<double> ExpertAction(const std::string& env_name, const env::GoalObservation& obs);

// The leading action dims in which ExpertAction is the expert's true choice: the gripper (dim 3)
// only for FetchPickAndPlace, where it grasps; the other tasks keep it blocked. Throws Error for
// an unknown task.
int ComparedActionDims(const std::string& env_name);

}  // namespace cfgail::expert
