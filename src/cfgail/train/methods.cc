// train: the registry of methods, one line per method (methods.h).
#include "cfgail/train/methods.h"

#include <functional>
#include <map>

#include "cfgail/train/cf_goalgail.h"
#include "cfgail/train/goalgail.h"
#include "cfgail/train/her.h"

namespace cfgail::train {

std::unique_ptr<Learner> MakeLearner(const TrainConfig& config, AgentDims dims,
                                     rl::RewardFn env_reward, Collective* world) {
  using Factory = std::function<std::unique_ptr<Learner>(const TrainConfig&, AgentDims,
                                                         rl::RewardFn, Collective*)>;
  static const std::map<Method, Factory> methods = {
      {Method::kHer, [](auto... a) { return std::make_unique<Her>(a...); }},
      {Method::kGoalGail, [](auto... a) { return std::make_unique<GoalGail>(a...); }},
      {Method::kCfGoalGail, [](auto... a) { return std::make_unique<CfGoalGail>(a...); }},
  };
  return methods.at(config.method)(config, dims, std::move(env_reward), world);
}

}  // namespace cfgail::train
