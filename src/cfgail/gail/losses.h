// gail: the pure functions of the GAIL objective: the loss of eq. 7 (eq. 8 when the policy side
// carries counterfactual rows), goal-mismatched negatives, the gradient penalty, and the
// transforms from D's logits to the DDPG reward (section 4, r = D). Includes LibTorch.
#pragma once

#include <torch/torch.h>

#include <functional>
#include <string>
#include <vector>

#include "cfgail/core/config_fields.h"

namespace cfgail::gail {

// How the reward is made from D's probability p = sigmoid(logit).
enum class RewardTransform {
  kProb,      // r = D                    "d" (the paper, section 4)
  kLogProb,   // r = log D                "log-d" (GoalGAIL's, <= 0)
  kNegLog1m,  // r = -log(1 - D)          "neg-log-1m-d" (>= 0)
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

// Reward from logits [B, 1] -> [B, 1]. With eps > 0 the log transforms are log(D + eps) and
// -log(1 - D + eps) (GoalGAIL's code: log(sigmoid(l) + 1e-8)); clip bounds |r| either way.
torch::Tensor LogitsToReward(const torch::Tensor& logits, RewardTransform transform, double clip,
                             double eps = 0.0);

}  // namespace cfgail::gail

namespace cfgail {
template <>
struct EnumNames<gail::RewardTransform> {
  static const std::vector<std::string>& Get();  // "d", "log-d", "neg-log-1m-d"
};
}  // namespace cfgail
