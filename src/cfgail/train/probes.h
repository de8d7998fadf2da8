// train: the probes of a learner, measured once per epoch into progress.csv and rewards/: D on
// fresh relabelled expert, policy and counterfactual rows (Fig. 5), D along one episode (Fig. 6),
// and the counterfactual actions' distance to the scripted expert's true action for the
// counterfactual goal. Includes LibTorch (Agent forwards to these).
#pragma once

#include <string>
#include <vector>

#include "cfgail/data/episode.h"
#include "cfgail/rl/replay_buffer.h"
#include "cfgail/train/methods.h"

namespace cfgail::train {

// D on `rows` rows of each side relabelled at DDPG's share (future_p: D as the reward the policy
// is trained on), and on eq. 8's counterfactual rows of them; empty without D.
RewardSamples ProbeRewards(Learner& learner, rl::ReplayBuffer& policy, rl::ReplayBuffer& expert,
                           int rows, Rng& rng);

// D(s_t, g, a_t) along `episode` with its own desired goal: [T]; empty without D.
std::vector<float> ProbeEpisodeRewards(Learner& learner, const data::Episode& episode);

// Mean L2 distances, over `rows` expert rows with counterfactual goals g', from the scripted
// expert's action for (s, g') to the method's counterfactual action (with abduction, eq. 6, for
// cf-goalgail), to the plain pi(s, g') and to a uniform random action, in the task's compared
// action dims (expert::ComparedActionDims).
CounterfactualQuality ProbeCounterfactuals(Learner& learner, rl::ReplayBuffer& expert, int rows,
                                           Rng& rng);

}  // namespace cfgail::train
