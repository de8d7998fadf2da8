#include "cfgail/gail/losses.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "cfgail/core/error.h"

namespace cfgail::gail {
namespace F = torch::nn::functional;

// eq. 7 / eq. 8: -log D on expert rows, -log(1 - D) on policy rows, with
// -log sigmoid(l) = softplus(-l) and -log(1 - sigmoid(l)) = softplus(l).
// expert_logits [E, 1], policy_logits [P, 1] -> scalar
torch::Tensor GailLoss(const torch::Tensor& expert_logits, const torch::Tensor& policy_logits) {
  TORCH_CHECK(expert_logits.numel() > 0 && policy_logits.numel() > 0,
              "GailLoss: empty expert or policy batch");
  const torch::Tensor expert_term = F::softplus(-expert_logits).mean();
  const torch::Tensor policy_term = F::softplus(policy_logits).mean();
  return 0.5 * (expert_term + policy_term);
}

// the first round(share * B) rows, each with the goal of the row before it (row 0 takes row B-1's)
// s [B, obs], g [B, goal], a [B, act] -> [round(share * B), obs + goal + act]
torch::Tensor MismatchedGoalRows(const torch::Tensor& s, const torch::Tensor& g,
                                 const torch::Tensor& a, double share) {
  TORCH_CHECK(s.dim() == 2 && g.dim() == 2 && a.dim() == 2 && s.size(0) == g.size(0) &&
                  s.size(0) == a.size(0),
              "MismatchedGoalRows: s, g and a must be [B, *] with the same B");
  TORCH_CHECK(share >= 0.0 && share <= 1.0, "MismatchedGoalRows: share must be in [0, 1], got ",
              share);
  const int64_t k = std::llround(share * static_cast<double>(s.size(0)));
  return torch::cat({s.slice(0, 0, k), torch::roll(g, 1, 0).slice(0, 0, k), a.slice(0, 0, k)}, 1);
}

// expert_in [E, d], policy_in [P, d] -> scalar
torch::Tensor GradientPenalty(const std::function<torch::Tensor(const torch::Tensor&)>& logits,
                              const torch::Tensor& expert_in, const torch::Tensor& policy_in) {
  TORCH_CHECK(
      expert_in.dim() == 2 && policy_in.dim() == 2 && expert_in.size(1) == policy_in.size(1),
      "GradientPenalty: expert and policy rows must be [N, d] with the same d");
  // pair the rows: one to one when the batches match, else max(E, P) pairs drawn at random
  torch::Tensor expert = expert_in.detach();
  torch::Tensor policy = policy_in.detach();
  const int64_t e = expert.size(0), p = policy.size(0);
  if (e != p) {
    const int64_t n = std::max(e, p);
    expert = expert.index_select(0, torch::randint(e, {n}, torch::kLong));
    policy = policy.index_select(0, torch::randint(p, {n}, torch::kLong));
  }

  // random interpolates and the gradient of the logits there, kept in the graph
  const torch::Tensor eps = torch::rand({expert.size(0), 1}, expert.options());
  const torch::Tensor x_hat = (eps * expert + (1.0 - eps) * policy).requires_grad_(true);
  const torch::Tensor out = logits(x_hat);
  const torch::Tensor grad = torch::autograd::grad({out.sum()}, {x_hat}, /*grad_outputs=*/{},
                                                   /*retain_graph=*/true,
                                                   /*create_graph=*/true)[0];
  return (grad.norm(2, /*dim=*/1) - 1.0).pow(2).mean();
}

// logits [B, 1] -> [B, 1]
torch::Tensor LogitsToReward(const torch::Tensor& logits, RewardTransform transform, double clip,
                             double eps) {
  switch (transform) {
    case RewardTransform::kProb:
      return torch::sigmoid(logits);
    case RewardTransform::kLogProb:
      // log sigmoid(l) = -softplus(-l), in [-clip, 0]; log(sigmoid(l) + eps) with eps
      if (eps > 0) return torch::log(torch::sigmoid(logits) + eps).clamp(-clip, clip);
      return (-F::softplus(-logits)).clamp_min(-clip);
    case RewardTransform::kNegLog1m:
      // -log(1 - sigmoid(l)) = softplus(l), in [0, clip]; -log(1 - sigmoid(l) + eps) with eps
      if (eps > 0) return (-torch::log(1.0 - torch::sigmoid(logits) + eps)).clamp(-clip, clip);
      return F::softplus(logits).clamp_max(clip);
  }
  throw Error("reward transform: unknown enum value " +
              std::to_string(static_cast<int>(transform)));
}

}  // namespace cfgail::gail

namespace cfgail {
const std::vector<std::string>& EnumNames<gail::RewardTransform>::Get() {
  static const std::vector<std::string> names = {"d", "log-d", "neg-log-1m-d"};
  return names;
}
}  // namespace cfgail
