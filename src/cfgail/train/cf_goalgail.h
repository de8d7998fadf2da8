// train: --method cf-goalgail, the paper's method: GoalGAIL with the counterfactual model. The
// SCM is pretrained on the demos and finetuned on D_E u D_pi (eq. 4-5), the actor acts on the
// motivator m = e_m(s, g, mu_u*) (eq. 9-10), and D's policy side holds eq. 8's counterfactual
// rows (eq. 6) beside the policy's.
#pragma once

#include "cfgail/train/counterfactual_model.h"
#include "cfgail/train/methods.h"
#include "cfgail/train/reward_model.h"

namespace cfgail::train {

class CfGoalGail final : public Learner {
 public:
  CfGoalGail(const TrainConfig& config, AgentDims dims, rl::RewardFn env_reward,
             Collective* world = nullptr);

  PolicyLearner& Policy() override { return policy_; }
  const PolicyLearner& Policy() const override { return policy_; }
  RewardModel& Reward() { return reward_; }
  CounterfactualModel& Scm() { return scm_; }
  Metrics PretrainScm(rl::ReplayBuffer& expert) override { return scm_.Pretrain(expert); }
  Metrics FinetuneScm(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert) override {
    return scm_.Finetune(policy, expert);
  }
  // eq. 8: D's policy side holds the policy's rows and their counterfactual rows
  Metrics UpdateReward(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert, Rng& rng) override;
  RewardSamples ProbeRewards(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert, int rows,
                             Rng& rng) override;
  std::vector<float> ProbeEpisodeRewards(const data::Episode& episode) override;
  // eq. 6's actions beside the plain pi(s, g', e_m(s, g', mu_u*)) without abduction
  CounterfactualQuality ProbeCounterfactuals(rl::ReplayBuffer& expert, int rows, Rng& rng) override;
  void ResetDiscriminator(const gail::DiscriminatorConfig& config) override {
    reward_.Reset(config);
  }

  NamedTensors PolicyTensors() const override;
  void Save(const std::filesystem::path& dir) const override;
  void Load(const std::filesystem::path& dir) override;
  std::vector<torch::Tensor> StateTensors() const override;

 private:
  // eq. 8's counterfactual rows for one D update's sides
  PolicySideRows CounterfactualSide();

  // initialised in this order (DDPG, D, then the SCM, from torch's global RNG); policy_ takes
  // scm_ (its actor input) and reward_ by reference
  PolicyLearner policy_;
  RewardModel reward_;
  CounterfactualModel scm_;
};

}  // namespace cfgail::train
