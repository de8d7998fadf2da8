// gail: the discriminator D(s, g, a) of GoalGAIL (Ding et al. 2019) and of the paper, its loss
// (eq. 7, and eq. 8 when the policy side carries counterfactuals), an optional gradient penalty
// and the transforms from D to the DDPG reward (section 4, r = D). Includes LibTorch.
#pragma once

#include <torch/torch.h>

#include <functional>
#include <string>
#include <vector>

#include "cfgail/core/json.h"

namespace cfgail::gail {

// How the reward is made from D's probability p = sigmoid(logit).
enum class RewardTransform {
  kProb,       // r = D                    (paper, section 4; default)
  kLogProb,    // r = log D                (GoalGAIL's default, <= 0)
  kNegLog1m,   // r = -log(1 - D)          (>= 0)
};
RewardTransform ParseRewardTransform(const std::string& name);  // "d", "log-d", "neg-log-1m-d"
std::string RewardTransformName(RewardTransform t);

struct DiscriminatorConfig {
  std::vector<int> hidden = {256, 256, 256};
  double lr = 1e-3;
  int batch_size = 256;
  int updates_per_cycle = 40;
  double grad_penalty = 0.0;   // lambda of the gradient penalty on expert/policy interpolates (0 = off)
  double reward_clip = 10.0;   // |r| clip of the log transforms
  double relabel_p = 0.8;      // HER 'future' share of the expert and policy tuples D trains on
  // share of each expert batch also put on D's policy side with another row's goal
  // (MismatchedGoalRows): the expert's action under a goal it was not heading to is not expert
  // behaviour for that goal. 0: GoalGAIL and the paper. Beyond the paper.
  double mismatch_p = 0.0;

  void Validate() const;
  Json ToJson() const;
  static DiscriminatorConfig FromJson(const Json& j);
};

// eq. 7 / eq. 8 as binary cross-entropy on logits: expert tuples towards 1, policy (and
// counterfactual) tuples towards 0. expert_logits [E, 1], policy_logits [P, 1] -> scalar
// = mean_E softplus(-l) / 2 + mean_P softplus(l) / 2 (each side weighted equally).
torch::Tensor GailLoss(const torch::Tensor& expert_logits, const torch::Tensor& policy_logits);

// Goal-mismatched rows for D's policy side: the first round(share * B) rows of an expert batch,
// each with the goal of the row before it (the batch's goals rolled by one).
// s [B, obs], g [B, goal], a [B, act], share in [0, 1] -> [round(share * B), obs + goal + act]
torch::Tensor MismatchedGoalRows(const torch::Tensor& s, const torch::Tensor& g,
                                 const torch::Tensor& a, double share);

// WGAN-GP style penalty (Gulrajani et al. 2017, as GoalGAIL used):
// mean over x_hat = eps * expert + (1 - eps) * policy, eps ~ U(0, 1) per row, of
// (||grad_x logits(x_hat)|| - 1)^2. When E != P, max(E, P) pairs are drawn with replacement.
// expert_in [E, d], policy_in [P, d] -> scalar (differentiable w.r.t. the parameters of `logits`)
torch::Tensor GradientPenalty(const std::function<torch::Tensor(const torch::Tensor&)>& logits,
                              const torch::Tensor& expert_in, const torch::Tensor& policy_in);

// Reward from logits [B, 1] -> [B, 1].
torch::Tensor LogitsToReward(const torch::Tensor& logits, RewardTransform transform, double clip);

struct DiscriminatorMetrics {
  double loss = 0.0;
  double accuracy = 0.0;      // share of expert with D > 0.5 and policy with D < 0.5
  double d_expert = 0.0;      // mean D on the expert batch
  double d_policy = 0.0;      // mean D on the policy batch
  double grad_penalty = 0.0;
};

class Discriminator {
 public:
  Discriminator(int in_dim, const DiscriminatorConfig& config);

  // logits [B, in_dim] -> [B, 1] (with gradient)
  torch::Tensor Logits(const torch::Tensor& x);
  // probability D, no gradient: [B, in_dim] -> [B, 1]
  torch::Tensor Prob(const torch::Tensor& x);
  // reward, no gradient: [B, in_dim] -> [B, 1]
  torch::Tensor Reward(const torch::Tensor& x, RewardTransform transform);

  // One Adam step on eq. 7 (eq. 8 when policy_in includes counterfactual rows).
  // expert_in [E, in_dim], policy_in [P, in_dim].
  DiscriminatorMetrics Update(const torch::Tensor& expert_in, const torch::Tensor& policy_in);

  void Save(const std::string& path);
  void Load(const std::string& path);
  const DiscriminatorConfig& Config() const { return config_; }

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
  DiscriminatorConfig config_;
};

}  // namespace cfgail::gail
