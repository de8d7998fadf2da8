// gail: the batch of eq. 8, D's two sides for one update. The expert side holds expert tuples
// (s, g, a) ~ D_E; the policy side the policy's tuples (s, g, a) ~ D_pi, then eq. 8's
// counterfactual rows D_pi^cf (made by scm/counterfactuals.h, absent for GoalGAIL's eq. 7), then
// goal-mismatched expert rows (discriminator.mismatch_p, beyond the paper); optionally both sides'
// actions blurred by Gaussian noise (discriminator.action_noise, GoalGAIL's code). Includes
// LibTorch.
#pragma once

#include <torch/torch.h>

#include <vector>

#include "cfgail/core/rng.h"

namespace cfgail::gail {

// (s, g, a) rows of one side, normalised: s [B, obs], g [B, goal], a [B, action].
struct Tuples {
  torch::Tensor s, g, a;
};

// D's input (s, g, a) joined: [B, obs + goal + action].
torch::Tensor JoinTuples(const Tuples& rows);

// The two sides of eq. 8.
struct DiscriminatorBatch {
  torch::Tensor expert_in;  // [E, obs + goal + action]
  torch::Tensor policy_in;  // [P + C + M, obs + goal + action]
};

// Expert side: `expert`. Policy side: `policy` [P rows], each of `counterfactual_in` [C, obs +
// goal + action] (eq. 8; none for eq. 7), and MismatchedGoalRows(expert, mismatch_p) [M rows]
// when mismatch_p > 0.
DiscriminatorBatch AssembleBatch(const Tuples& expert, const Tuples& policy,
                                 const std::vector<torch::Tensor>& counterfactual_in,
                                 double mismatch_p);

// `rows` [N, obs + goal + action] with N(0, std^2) noise (drawn from `rng`, row by row) added to
// their last `action_dim` columns, which are then clipped to [-1, 1]: [N, obs + goal + action].
torch::Tensor WithActionNoise(const torch::Tensor& rows, int action_dim, double std, Rng& rng);

}  // namespace cfgail::gail
