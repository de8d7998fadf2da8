#include "cfgail/gail/discriminator_batch.h"

#include <vector>

#include "cfgail/gail/losses.h"

namespace cfgail::gail {

torch::Tensor JoinTuples(const Tuples& rows) { return torch::cat({rows.s, rows.g, rows.a}, 1); }

DiscriminatorBatch AssembleBatch(const Tuples& expert, const Tuples& policy,
                                 const torch::Tensor& counterfactual_in, double mismatch_p) {
  // eq. 8's policy side D_pi u D_pi^cf, with the mismatched expert rows, joined once
  std::vector<torch::Tensor> policy_side = {JoinTuples(policy)};
  if (counterfactual_in.defined()) policy_side.push_back(counterfactual_in);
  if (mismatch_p > 0) {
    policy_side.push_back(MismatchedGoalRows(expert.s, expert.g, expert.a, mismatch_p));
  }
  return {JoinTuples(expert), torch::cat(policy_side, 0)};
}

}  // namespace cfgail::gail
