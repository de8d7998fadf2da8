// The matrix products of every phase of one training cycle of a method, counted from its
// config's layer shapes and batch sizes, under the phase names the library marks with
// ScopedPhase. Per cycle, except the epoch/ phases: per epoch.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "bench/matmul_limits.h"
#include "cfgail/train/agent.h"
#include "cfgail/train/config.h"

namespace cfgail::bench {

// DDPG's actor step (pi(s), Q(s, pi(s)), dQ/da back through the critic, the actor's backward) and
// critic step (pi'(s'), Q'(s', pi'(s')), Q(s, a), the critic's backward) at batch `rows`.
std::vector<Product> DdpgActorStep(const NetShape& actor, const NetShape& critic, int64_t rows);
std::vector<Product> DdpgCriticStep(const NetShape& actor, const NetShape& critic, int64_t rows);

// phase -> its products, for every phase with products (the others, e.g. sampling, have none);
// `horizon`: the task's steps per episode (its max_episode_steps)
std::map<std::string, std::vector<Product>> CycleProducts(const train::TrainConfig& config,
                                                          train::AgentDims dims, int horizon);

}  // namespace cfgail::bench
