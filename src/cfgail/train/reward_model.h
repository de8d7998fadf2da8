// train: GoalGAIL's component, the reward model: the discriminator D(s, g, a) learned on eq. 7
// against expert tuples relabelled like the policy's (on eq. 8 with the counterfactual rows a
// method adds to D's policy side), its transformed output as DDPG's reward (eq. 9, optionally
// with the env's success term). Includes LibTorch.
#pragma once

#include <torch/torch.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include "cfgail/core/collective.h"
#include "cfgail/core/rng.h"
#include "cfgail/gail/discriminator.h"
#include "cfgail/gail/discriminator_batch.h"
#include "cfgail/rl/ddpg.h"
#include "cfgail/rl/replay_buffer.h"
#include "cfgail/train/config.h"
#include "cfgail/train/policy_learner.h"

namespace cfgail::train {

// The rows a method adds to D's policy side for the sampled sides of one update: eq. 8's
// counterfactual rows [C, obs + goal + action] (cf-goalgail), or none (eq. 7: goalgail).
using PolicySideRows =
    std::function<std::vector<torch::Tensor>(const Rows& policy, const Rows& expert, Rng& rng)>;

// eq. 7's policy side: no rows beyond the policy's own.
std::vector<torch::Tensor> NoCounterfactualRows(const Rows&, const Rows&, Rng&);

// DDPG's config for a D-rewarded method: its targets clipped to the range of the reward.
rl::DdpgConfig DdpgConfigForDReward(const TrainConfig& config);

class RewardModel final : public BatchReward {
 public:
  // D over the ranks of `world` (rank 0's initial weights, gradients averaged); torch's global
  // RNG initialises it.
  RewardModel(const TrainConfig& config, AgentDims dims, Collective* world);

  // eq. 9's reward r = success_reward * success + d_reward_weight * T(D(s, g, a)), success where
  // the relabelled goal is reached (r_env = 0): [B, 1].
  torch::Tensor Of(const Rows& rows) override;
  // One update's two sides: expert and policy tuples sampled by `learner` as D's config says,
  // `extra` rows added to the policy side, mismatched rows added, and both sides' actions noised
  // (discriminator.action_noise).
  gail::DiscriminatorBatch BatchFor(const PolicyLearner& learner, rl::ReplayBuffer& policy,
                                    rl::ReplayBuffer& expert, const PolicySideRows& extra,
                                    Rng& rng);
  // updates_per_cycle steps of D, each on BatchFor's batch.
  Metrics Update(const PolicyLearner& learner, rl::ReplayBuffer& policy, rl::ReplayBuffer& expert,
                 const PolicySideRows& extra, Rng& rng);
  // A freshly initialised D (torch's global RNG) with `config` in place of the current one, over
  // the same ranks.
  void Reset(const gail::DiscriminatorConfig& config);

  gail::Discriminator& D() { return *disc_; }
  void Save(const std::filesystem::path& dir) const;
  void Load(const std::filesystem::path& dir);
  std::vector<torch::Tensor> Parameters() const { return disc_->Parameters(); }

 private:
  TrainConfig config_;
  AgentDims dims_;
  gail::RewardTransform transform_;
  Collective* world_;  // D's ranks, a reset D's too
  std::unique_ptr<gail::Discriminator> disc_;
};

}  // namespace cfgail::train
