// train: the probes of a method's components, measured once per epoch into progress.csv and
// rewards/: D on fresh relabelled expert, policy and counterfactual rows (Fig. 5), D along one
// episode (Fig. 6), and the counterfactual actions' distance to the scripted expert's true action
// for the counterfactual goal. Each method calls those of the components it has (methods.h).
// Includes LibTorch.
#pragma once

#include <functional>
#include <vector>

#include "cfgail/data/episode.h"
#include "cfgail/rl/replay_buffer.h"
#include "cfgail/scm/counterfactuals.h"
#include "cfgail/train/policy_learner.h"
#include "cfgail/train/reward_model.h"

namespace cfgail::train {

// D on `rows` rows of each side relabelled at DDPG's share (future_p: D as the reward the policy
// is trained on), and on the counterfactual rows `extra` makes of them (none for goalgail).
RewardSamples ProbeRewards(const PolicyLearner& learner, RewardModel& reward,
                           rl::ReplayBuffer& policy, rl::ReplayBuffer& expert, int rows,
                           const PolicySideRows& extra, Rng& rng);

// D(s_t, g, a_t) along `episode` with its own desired goal: [T].
std::vector<float> ProbeEpisodeRewards(const PolicyLearner& learner, RewardModel& reward,
                                       const data::Episode& episode);

// A method's actions for counterfactual goals of source rows: `cf` (its goals g', source states
// and a' [N, action]) and the plain policy's action for (s, g') without abduction [N, action].
struct CounterfactualActions {
  scm::Counterfactuals cf;
  torch::Tensor plain;
  bool abducted = false;  // a' comes from eq. 6's abduction (the method has an SCM)
};
using CounterfactualActionsFn = std::function<CounterfactualActions(const Rows& source, Rng& rng)>;

// Without an SCM: g' by eq. 8's intervention and a' = plain = pi(s, g') of `learner` (kept by
// reference).
CounterfactualActionsFn PlainCounterfactualActions(PolicyLearner& learner);

// Mean L2 distances, over `rows` expert rows with counterfactual goals g', from the scripted
// expert's action for (s, g') to the method's counterfactual action (`actions`), to the plain
// pi(s, g') and to a uniform random action, in the task's compared action dims
// (expert::ComparedActionDims).
CounterfactualQuality ProbeCounterfactuals(const PolicyLearner& learner, rl::ReplayBuffer& expert,
                                           int rows, const CounterfactualActionsFn& actions,
                                           Rng& rng);

}  // namespace cfgail::train
