#include "cfgail/gail/discriminator_batch.h"

#include <vector>

#include "cfgail/gail/losses.h"

namespace cfgail::gail {

torch::Tensor JoinTuples(const Tuples& rows) { return torch::cat({rows.s, rows.g, rows.a}, 1); }

DiscriminatorBatch AssembleBatch(const Tuples& expert, const Tuples& policy,
                                 const std::vector<torch::Tensor>& counterfactual_in,
                                 double mismatch_p) {
  // eq. 8's policy side D_pi u D_pi^cf, with the mismatched expert rows, joined once
  std::vector<torch::Tensor> policy_side = {JoinTuples(policy)};
  policy_side.insert(policy_side.end(), counterfactual_in.begin(), counterfactual_in.end());
  if (mismatch_p > 0) {
    policy_side.push_back(MismatchedGoalRows(expert.s, expert.g, expert.a, mismatch_p));
  }
  return {JoinTuples(expert), torch::cat(policy_side, 0)};
}

// rows [N, d] -> [N, d]
torch::Tensor WithActionNoise(const torch::Tensor& rows, int action_dim, double std, Rng& rng) {
  TORCH_CHECK(rows.dim() == 2 && action_dim > 0 && rows.size(1) >= action_dim,
              "WithActionNoise: expected rows [N, >= ", action_dim, "], got ", rows.sizes());
  const int64_t n = rows.size(0), d = rows.size(1);
  torch::Tensor noise = torch::empty({n, action_dim});
  float* p = noise.data_ptr<float>();
  for (int64_t i = 0; i < n * action_dim; ++i) p[i] = static_cast<float>(rng.Normal(0.0, std));
  const torch::Tensor actions = (rows.slice(1, d - action_dim) + noise).clamp(-1.0, 1.0);
  return torch::cat({rows.slice(1, 0, d - action_dim), actions}, 1);
}

}  // namespace cfgail::gail
