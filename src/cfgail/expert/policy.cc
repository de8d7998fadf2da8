#include "cfgail/expert/policy.h"

#include <map>

#include "cfgail/core/error.h"
#include "cfgail/env/fetch_env.h"
#include "cfgail/expert/scripted.h"
#include "cfgail/expert/slide_expert.h"

namespace cfgail::expert {
namespace {

using Rule = std::vector<double> (*)(const env::GoalObservation&);

struct ScriptedRule {
  Rule rule;
  const char* name;   // the algorithm_name of recorded datasets
  int compared_dims;  // ComparedActionDims
};

// the stateless rule and expert name of each task
const std::map<std::string, ScriptedRule>& Rules() {
  static const std::map<std::string, ScriptedRule> rules = {
      {"FetchReach", {ReachAction, "scripted_reach", 3}},
      {"FetchPush", {PushAction, "scripted_push", 3}},
      {"FetchPickAndPlace", {PickAndPlaceAction, "scripted_pick_and_place", 4}},
      {"FetchSlide", {SlideAction, "scripted_slide", 3}},
  };
  return rules;
}

const ScriptedRule& RuleFor(const std::string& env_name) {
  const auto it = Rules().find(env_name);
  if (it == Rules().end()) {
    std::string names;
    for (const auto& [name, rule] : Rules()) names += (names.empty() ? "" : ", ") + name;
    throw Error("expert: no scripted expert for env '" + env_name + "' (have: " + names + ")");
  }
  return it->second;
}

// A Policy that applies one stateless rule.
class StatelessExpert : public Policy {
 public:
  explicit StatelessExpert(const ScriptedRule& rule) : rule_(rule) {}
  std::vector<double> Act(const env::GoalObservation& obs) override { return rule_.rule(obs); }
  std::string Name() const override { return rule_.name; }

 private:
  ScriptedRule rule_;
};

}  // namespace

std::unique_ptr<Policy> MakeExpert(env::GoalEnv& env) {
  const ScriptedRule& rule = RuleFor(env.Name());
  if (env.Name() != "FetchSlide") return std::make_unique<StatelessExpert>(rule);
  // the Slide expert plans its strike on the simulator
  auto* fetch = dynamic_cast<env::FetchEnv*>(&env);
  if (fetch == nullptr) throw Error("expert: the FetchSlide expert needs a FetchEnv to plan on");
  return std::make_unique<SlideExpert>(*fetch);
}

std::vector<double> ExpertAction(const std::string& env_name, const env::GoalObservation& obs) {
  return RuleFor(env_name).rule(obs);
}

int ComparedActionDims(const std::string& env_name) { return RuleFor(env_name).compared_dims; }

}  // namespace cfgail::expert
