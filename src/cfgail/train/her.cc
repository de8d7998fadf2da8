#include "cfgail/train/her.h"

#include "cfgail/core/error.h"
#include "cfgail/train/probes.h"

namespace cfgail::train {

Her::Her(const TrainConfig& config, AgentDims dims, rl::RewardFn env_reward, Collective* world)
    : policy_(config, dims, std::move(env_reward), dims.obs + dims.goal, config.ddpg, world, input_,
              reward_) {}

CounterfactualQuality Her::ProbeCounterfactuals(rl::ReplayBuffer& expert, int rows, Rng& rng) {
  return train::ProbeCounterfactuals(policy_, expert, rows, PlainCounterfactualActions(policy_),
                                     rng);
}

void Her::ResetDiscriminator(const gail::DiscriminatorConfig&) {
  throw Error("method her has no discriminator");
}

}  // namespace cfgail::train
