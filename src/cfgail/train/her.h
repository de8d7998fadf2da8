// train: --method her, DDPG + Hindsight Experience Replay on the environment's sparse reward
// (Andrychowicz et al. 2017, as baselines HER): the policy learner alone, with no demos, no D
// and no SCM.
#pragma once

#include "cfgail/train/methods.h"

namespace cfgail::train {

class Her final : public Learner {
 public:
  Her(const TrainConfig& config, AgentDims dims, rl::RewardFn env_reward,
      Collective* world = nullptr);

  PolicyLearner& Policy() override { return policy_; }
  const PolicyLearner& Policy() const override { return policy_; }
  // no SCM and no reward model: nothing to pretrain, finetune or update
  Metrics PretrainScm(rl::ReplayBuffer&) override { return {}; }
  Metrics FinetuneScm(rl::ReplayBuffer&, rl::ReplayBuffer&) override { return {}; }
  Metrics UpdateReward(rl::ReplayBuffer&, rl::ReplayBuffer&, Rng&) override { return {}; }
  // no D to probe; counterfactual goals answered by the plain policy pi(s, g')
  RewardSamples ProbeRewards(rl::ReplayBuffer&, rl::ReplayBuffer&, int, Rng&) override {
    return {};
  }
  std::vector<float> ProbeEpisodeRewards(const data::Episode&) override { return {}; }
  CounterfactualQuality ProbeCounterfactuals(rl::ReplayBuffer& expert, int rows, Rng& rng) override;
  void ResetDiscriminator(const gail::DiscriminatorConfig& config) override;

  NamedTensors PolicyTensors() const override { return policy_.PolicyTensors(); }
  void Save(const std::filesystem::path& dir) const override { policy_.Save(dir); }
  void Load(const std::filesystem::path& dir) override { policy_.Load(dir); }
  std::vector<torch::Tensor> StateTensors() const override { return policy_.StateTensors(); }

 private:
  StateGoalInput input_;
  EnvBatchReward reward_;
  PolicyLearner policy_;
};

}  // namespace cfgail::train
