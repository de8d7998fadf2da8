#include "cfgail/train/goalgail.h"

#include "cfgail/train/probes.h"

namespace cfgail::train {

GoalGail::GoalGail(const TrainConfig& config, AgentDims dims, rl::RewardFn env_reward,
                   Collective* world)
    : policy_(config, dims, std::move(env_reward), dims.obs + dims.goal,
              DdpgConfigForDReward(config), world, input_, reward_),
      reward_(config, dims, world) {}

Metrics GoalGail::UpdateReward(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert, Rng& rng) {
  return reward_.Update(policy_, policy, expert, NoCounterfactualRows, rng);
}

RewardSamples GoalGail::ProbeRewards(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert, int rows,
                                     Rng& rng) {
  return train::ProbeRewards(policy_, reward_, policy, expert, rows, NoCounterfactualRows, rng);
}

std::vector<float> GoalGail::ProbeEpisodeRewards(const data::Episode& episode) {
  return train::ProbeEpisodeRewards(policy_, reward_, episode);
}

CounterfactualQuality GoalGail::ProbeCounterfactuals(rl::ReplayBuffer& expert, int rows, Rng& rng) {
  return train::ProbeCounterfactuals(policy_, expert, rows, PlainCounterfactualActions(policy_),
                                     rng);
}

void GoalGail::Save(const std::filesystem::path& dir) const {
  policy_.Save(dir);
  reward_.Save(dir);
}

void GoalGail::Load(const std::filesystem::path& dir) {
  policy_.Load(dir);
  reward_.Load(dir);
}

std::vector<torch::Tensor> GoalGail::StateTensors() const {
  std::vector<torch::Tensor> all = policy_.StateTensors();
  for (const torch::Tensor& p : reward_.Parameters()) all.push_back(p);
  return all;
}

}  // namespace cfgail::train
