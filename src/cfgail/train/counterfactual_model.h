// train: the paper's component, the counterfactual model. It owns the structural causal model
// (two VAEs, eq. 4-5: its pretraining on the demos and finetuning on D_E u D_pi), gives the actor
// its input with the motivator m = e_m(s, g, mu_u*) (eq. 9-10), and makes eq. 8's counterfactual
// rows (s, g', a') with a' = pi(s, g', e_m(s, g', e_u(s, g, a))) (eq. 6) for D's policy side.
// Includes LibTorch.
#pragma once

#include <torch/torch.h>

#include <filesystem>
#include <vector>

#include "cfgail/core/collective.h"
#include "cfgail/core/rng.h"
#include "cfgail/rl/replay_buffer.h"
#include "cfgail/scm/causal_model.h"
#include "cfgail/scm/counterfactuals.h"
#include "cfgail/train/config.h"
#include "cfgail/train/policy_learner.h"

namespace cfgail::train {

// The actor's input width with the motivator: (s, g, m) or m alone (policy_input).
int MotivatorActorInDim(const TrainConfig& config, AgentDims dims);

class CounterfactualModel final : public ActorInput {
 public:
  // The SCM over the ranks of `world`; torch's global RNG initialises it. The actor it asks for
  // a' is `learner`'s (kept by reference, first used after construction).
  CounterfactualModel(const TrainConfig& config, AgentDims dims, Collective* world,
                      PolicyLearner& learner);

  // eq. 9-10's actor input for normalised s [B, obs], g [B, goal]: (s, g, m) or m, [B, width].
  torch::Tensor Batch(const torch::Tensor& s, const torch::Tensor& g) override;
  std::vector<float> One(const std::vector<float>& s, const std::vector<float>& g) override;

  // Algorithm 1: D_SCM <- D_E, pretrain_iterations updates of eq. 4 and eq. 5.
  Metrics Pretrain(rl::ReplayBuffer& expert);
  // Section 4.1: D_SCM <- D_E u D_pi, half of each batch from either, eq. 4 and eq. 5.
  Metrics Finetune(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert);
  // eq. 6 for the rows of `source`: counterfactual goals g', motivators m' and actions a'.
  scm::Counterfactuals Counterfactuals(const Rows& source, Rng& rng);
  // eq. 8's rows (s, g', a') [C, obs + goal + action] for D's policy side, made from the policy
  // batch or the expert batch (scm.cf_source).
  torch::Tensor CounterfactualRows(const Rows& policy, const Rows& expert, Rng& rng);

  // e_m's "scm.m_encoder.<Sequential name>" and mu_u* "scm.mu_u_star" [u_dim] (float32).
  NamedTensors PolicyTensors() const;
  void Save(const std::filesystem::path& dir) const;
  void Load(const std::filesystem::path& dir);
  std::vector<torch::Tensor> StateTensors() const { return scm_.State(); }

 private:
  // (s, g, m) or m alone (policy_input), for a given motivator m [B, m_dim]
  torch::Tensor WithMotivator(const torch::Tensor& s, const torch::Tensor& g,
                              const torch::Tensor& m) const;

  TrainConfig config_;
  AgentDims dims_;
  PolicyLearner& learner_;
  scm::CausalModel scm_;
};

}  // namespace cfgail::train
