// train: --method goalgail, GoalGAIL (Ding et al. 2019): the policy learner on (s, g) with the
// reward r = D(s, g, a) of the reward model, learned on eq. 7 against expert tuples relabelled
// like the policy's (optionally with the env's success term).
#pragma once

#include "cfgail/train/methods.h"
#include "cfgail/train/reward_model.h"

namespace cfgail::train {

class GoalGail final : public Learner {
 public:
  GoalGail(const TrainConfig& config, AgentDims dims, rl::RewardFn env_reward,
           Collective* world = nullptr);

  PolicyLearner& Policy() override { return policy_; }
  const PolicyLearner& Policy() const override { return policy_; }
  RewardModel& Reward() { return reward_; }
  // no SCM: nothing to pretrain or finetune
  Metrics PretrainScm(rl::ReplayBuffer&) override { return {}; }
  Metrics FinetuneScm(rl::ReplayBuffer&, rl::ReplayBuffer&) override { return {}; }
  // eq. 7: D's policy side holds the policy's rows alone
  Metrics UpdateReward(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert, Rng& rng) override;
  RewardSamples ProbeRewards(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert, int rows,
                             Rng& rng) override;
  std::vector<float> ProbeEpisodeRewards(const data::Episode& episode) override;
  // counterfactual goals answered by the plain policy pi(s, g')
  CounterfactualQuality ProbeCounterfactuals(rl::ReplayBuffer& expert, int rows, Rng& rng) override;
  void ResetDiscriminator(const gail::DiscriminatorConfig& config) override {
    reward_.Reset(config);
  }

  NamedTensors PolicyTensors() const override { return policy_.PolicyTensors(); }
  void Save(const std::filesystem::path& dir) const override;
  void Load(const std::filesystem::path& dir) override;
  std::vector<torch::Tensor> StateTensors() const override;

 private:
  // DDPG is initialised before D: policy_ before reward_, which it takes by reference
  StateGoalInput input_;
  PolicyLearner policy_;
  RewardModel reward_;
};

}  // namespace cfgail::train
