// gail: the discriminator D(s, g, a) of GoalGAIL (Ding et al. 2019) and of the paper: its config,
// network and Adam update on the loss of losses.h (eq. 7, and eq. 8 when the policy side carries
// counterfactuals; discriminator_batch.h assembles the two sides), and its checkpoint file.
// Includes LibTorch.
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

#include "cfgail/core/collective.h"
#include "cfgail/core/config_fields.h"
#include "cfgail/core/json.h"
#include "cfgail/gail/losses.h"
#include "cfgail/nn/mlp.h"

namespace cfgail::gail {

// Which goals D's policy side carries: relabelled with future achieved goals at relabel_p, as the
// expert side ("relabelled"), or each transition's own desired goal ("own", GoalGAIL's code).
enum class PolicyGoals { kRelabelled, kOwn };

struct DiscriminatorConfig {
  std::vector<int> hidden = {256, 256, 256};
  nn::Activation activation = nn::Activation::kRelu;  // between the hidden layers: relu | tanh
  double lr = 1e-3;
  int batch_size = 256;
  int updates_per_cycle = 40;
  double grad_penalty =
      0.0;  // lambda of the gradient penalty on expert/policy interpolates (0 = off)
  double reward_clip = 10.0;  // |r| clip of the log transforms
  // eps inside the log transforms: log(D + eps), -log(1 - D + eps); 0: the exact logs (from the
  // logits), floored by reward_clip alone
  double reward_eps = 0.0;
  double relabel_p = 0.8;  // HER 'future' share of the expert tuples D trains on
  PolicyGoals policy_goals = PolicyGoals::kRelabelled;  // and of the policy tuples: see PolicyGoals
  // std of the Gaussian noise added to the actions of both sides (expert, policy, counterfactual
  // and mismatched rows) before each update, then clipped to [-1, 1]; 0: none
  double action_noise = 0.0;
  // share of each expert batch also put on D's policy side with another row's goal
  // (MismatchedGoalRows): the expert's action under a goal it was not heading to is not expert
  // behaviour for that goal. 0: GoalGAIL and the paper. Beyond the paper.
  double mismatch_p = 0.0;
  // D's hidden-layer products in bfloat16 (nn::ForwardBf16; float32 weights, Adam and output
  // layer), as ddpg.bf16_matmul for DDPG; `--set bf16=true` sets all three
  bool bf16_matmul = false;

  template <typename Self, typename Visit>
  static void Fields(Self& c, Visit&& visit) {
    visit("hidden", c.hidden, {"[1, 1048576]", "hidden-layer widths of D", 1});
    visit("activation", c.activation, {"", "activation between D's hidden layers"});
    visit("lr", c.lr, {"(0, inf)", "Adam learning rate of D"});
    visit("batch_size", c.batch_size, {"[1, 1048576]", "rows of each side of a D batch"});
    visit("updates_per_cycle", c.updates_per_cycle, {"[0, 1000000]", "D updates per cycle"});
    visit("grad_penalty", c.grad_penalty,
          {"[0, inf)", "lambda of the gradient penalty on expert/policy interpolates (0: off)"});
    visit("reward_clip", c.reward_clip, {"(0, inf)", "|r| clip of the log transforms of D"});
    visit("reward_eps", c.reward_eps,
          {"[0, 1)", "eps inside the log transforms, log(D + eps) (0: exact logs)"});
    visit("relabel_p", c.relabel_p,
          {"[0, 1]", "HER 'future' share of the goals of D's expert rows"});
    visit("policy_goals", c.policy_goals,
          {"", "goals of D's policy rows: relabelled as the expert's, or each row's own"});
    visit("action_noise", c.action_noise,
          {"[0, inf)", "std of Gaussian noise on the actions of both sides of D (0: none)"});
    visit("mismatch_p", c.mismatch_p,
          {"[0, 1]", "share of expert rows also on D's policy side with another row's goal"});
    visit("bf16_matmul", c.bf16_matmul, {"", "D's hidden-layer products in bfloat16"});
  }

  void Validate() const;
  Json ToJson() const;
  static DiscriminatorConfig FromJson(const Json& j);
};

struct DiscriminatorMetrics {
  double loss = 0.0;
  double accuracy = 0.0;  // share of expert with D > 0.5 and policy with D < 0.5
  double d_expert = 0.0;  // mean D on the expert batch
  double d_policy = 0.0;  // mean D on the policy batch
  double grad_penalty = 0.0;
};

class Discriminator {
 public:
  // With a `world` of several ranks (core/collective.h) D starts from rank 0's initial weights
  // and every step averages its gradients over the ranks first.
  Discriminator(int in_dim, const DiscriminatorConfig& config, Collective* world = nullptr);

  // logits [B, in_dim] -> [B, 1] (with gradient)
  torch::Tensor Logits(const torch::Tensor& x);
  // probability D, no gradient: [B, in_dim] -> [B, 1]
  torch::Tensor Prob(const torch::Tensor& x);
  // reward, no gradient: [B, in_dim] -> [B, 1]
  torch::Tensor Reward(const torch::Tensor& x, RewardTransform transform);

  // One Adam step on eq. 7 (eq. 8 when policy_in includes counterfactual rows).
  // expert_in [E, in_dim], policy_in [P, in_dim].
  DiscriminatorMetrics Update(const torch::Tensor& expert_in, const torch::Tensor& policy_in);

  void Save(const std::string& path) const;
  void Load(const std::string& path);
  const DiscriminatorConfig& Config() const { return config_; }
  // the network's parameters
  std::vector<torch::Tensor> Parameters() const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
  DiscriminatorConfig config_;
};

}  // namespace cfgail::gail

namespace cfgail {
template <>
struct EnumNames<gail::PolicyGoals> {
  static const std::vector<std::string>& Get();  // "relabelled", "own"
};
}  // namespace cfgail
