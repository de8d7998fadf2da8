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
std::unique_ptr<Policy> MakeExpert(env::GoalEnv& env);

}  // namespace cfgail::expert
