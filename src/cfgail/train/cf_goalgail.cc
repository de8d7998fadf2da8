#include "cfgail/train/cf_goalgail.h"

#include "cfgail/train/probes.h"

namespace cfgail::train {

CfGoalGail::CfGoalGail(const TrainConfig& config, AgentDims dims, rl::RewardFn env_reward,
                       Collective* world)
    : policy_(config, dims, std::move(env_reward), MotivatorActorInDim(config, dims),
              DdpgConfigForDReward(config), world, scm_, reward_),
      reward_(config, dims, world),
      scm_(config, dims, world, policy_) {}

PolicySideRows CfGoalGail::CounterfactualSide() {
  return [this](const Rows& policy, const Rows& expert, Rng& rng) {
    return std::vector<torch::Tensor>{scm_.CounterfactualRows(policy, expert, rng)};
  };
}

Metrics CfGoalGail::UpdateReward(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert, Rng& rng) {
  return reward_.Update(policy_, policy, expert, CounterfactualSide(), rng);
}

RewardSamples CfGoalGail::ProbeRewards(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert, int rows,
                                       Rng& rng) {
  return train::ProbeRewards(policy_, reward_, policy, expert, rows, CounterfactualSide(), rng);
}

std::vector<float> CfGoalGail::ProbeEpisodeRewards(const data::Episode& episode) {
  return train::ProbeEpisodeRewards(policy_, reward_, episode);
}

CounterfactualQuality CfGoalGail::ProbeCounterfactuals(rl::ReplayBuffer& expert, int rows,
                                                       Rng& rng) {
  // eq. 6's a', and the plain pi(s, g', e_m(s, g', mu_u*)) for the same g'
  const CounterfactualActionsFn actions = [this](const Rows& source, Rng& r) {
    CounterfactualActions out;
    out.cf = scm_.Counterfactuals(source, r);
    out.plain = policy_.ActOn(out.cf.s, out.cf.goals.normalised);
    out.abducted = true;
    return out;
  };
  return train::ProbeCounterfactuals(policy_, expert, rows, actions, rng);
}

NamedTensors CfGoalGail::PolicyTensors() const {
  NamedTensors named = policy_.PolicyTensors();
  for (auto& entry : scm_.PolicyTensors()) named.push_back(std::move(entry));
  return named;
}

void CfGoalGail::Save(const std::filesystem::path& dir) const {
  policy_.Save(dir);
  reward_.Save(dir);
  scm_.Save(dir);
}

void CfGoalGail::Load(const std::filesystem::path& dir) {
  policy_.Load(dir);
  reward_.Load(dir);
  scm_.Load(dir);
}

std::vector<torch::Tensor> CfGoalGail::StateTensors() const {
  std::vector<torch::Tensor> all = policy_.StateTensors();
  for (const torch::Tensor& p : reward_.Parameters()) all.push_back(p);
  for (const torch::Tensor& t : scm_.StateTensors()) all.push_back(t);
  return all;
}

}  // namespace cfgail::train
