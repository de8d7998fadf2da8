// train: the component every method has, DDPG + HER on normalised (s, g) (--method her is this
// alone). What the methods change in it are two parts it is given: the actor's input (ActorInput:
// (s, g), or cf-goalgail's motivator, eq. 9-10) and the reward of a batch (BatchReward: the env's,
// or GoalGAIL's D). Includes LibTorch.
#pragma once

#include <torch/torch.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "cfgail/core/collective.h"
#include "cfgail/core/rng.h"
#include "cfgail/data/episode.h"
#include "cfgail/env/goal_env.h"
#include "cfgail/gail/discriminator_batch.h"
#include "cfgail/nn/normaliser.h"
#include "cfgail/rl/ddpg.h"
#include "cfgail/rl/replay_buffer.h"
#include "cfgail/train/agent.h"
#include "cfgail/train/config.h"

namespace cfgail::train {

// A transition batch, normalised: s, s' [B, obs], g [B, goal], a [B, action], r_env [B, 1].
struct Rows {
  int n = 0;
  torch::Tensor s, s_next, g, a, r_env;
  std::vector<float> g_raw;  // [B * goal] g in env units
  gail::Tuples Tuples() const { return {s, g, a}; }
};

// Named tensors, e.g. {"actor.0.weight", [256, 13]}.
using NamedTensors = std::vector<std::pair<std::string, torch::Tensor>>;

// What the actor sees of normalised s [B, obs] and g [B, goal]: [B, width].
class ActorInput {
 public:
  virtual ~ActorInput() = default;
  virtual torch::Tensor Batch(const torch::Tensor& s, const torch::Tensor& g) = 0;
  // The same for one row, s [obs] ++ g [goal] normalised (the rollouts' batch-1 path).
  virtual std::vector<float> One(const std::vector<float>& s, const std::vector<float>& g) = 0;
};

// (s, g) itself: her and goalgail.
class StateGoalInput final : public ActorInput {
 public:
  torch::Tensor Batch(const torch::Tensor& s, const torch::Tensor& g) override;
  std::vector<float> One(const std::vector<float>& s, const std::vector<float>& g) override;
};

// DDPG's reward of a batch of rows: [B, 1].
class BatchReward {
 public:
  virtual ~BatchReward() = default;
  virtual torch::Tensor Of(const Rows& rows) = 0;
};

// The environment's sparse reward, HER-relabelled (rows.r_env): her.
class EnvBatchReward final : public BatchReward {
 public:
  torch::Tensor Of(const Rows& rows) override { return rows.r_env; }
};

// DDPG + HER with the normalisers. With a `world` of several ranks (core/collective.h) every
// network starts from rank 0's weights and averages its gradients over the ranks, and the
// normalisers count every rank's rows: the ranks hold the same learnable state throughout.
class PolicyLearner {
 public:
  // The actor takes `actor_in_dim` columns from `input`; DDPG's targets are `reward`'s. Both are
  // kept by reference (the method owns them) and first used after construction.
  PolicyLearner(const TrainConfig& config, AgentDims dims, rl::RewardFn env_reward,
                int actor_in_dim, const rl::DdpgConfig& ddpg, Collective* world, ActorInput& input,
                BatchReward& reward);
  PolicyLearner(const PolicyLearner&) = delete;
  PolicyLearner& operator=(const PolicyLearner&) = delete;

  // `rows` transitions of `buffer` relabelled at share `relabel_p` (rewards from the env's
  // ComputeReward); normalised by Normalise; both by Sample.
  rl::TransitionBatch SampleTransitions(rl::ReplayBuffer& buffer, int rows, double relabel_p) const;
  Rows Normalise(const rl::TransitionBatch& batch) const;
  Rows Sample(rl::ReplayBuffer& buffer, int rows, double relabel_p) const;
  // Adds one episode to the normalisers, its goals HER-relabelled at future_p (as baselines).
  void UpdateNormalisers(const data::Episode& episode, Rng& rng);
  // The deterministic policy on one observation.
  std::vector<double> Act(const env::GoalObservation& obs);
  // The actor's input for normalised s [B, obs], g [B, goal], and its action [B, action].
  torch::Tensor ActorIn(const torch::Tensor& s, const torch::Tensor& g) {
    return input_.Batch(s, g);
  }
  torch::Tensor ActOn(const torch::Tensor& s, const torch::Tensor& g);

  // The policy update: DDPG's critic on eq. 9 and actor on eq. 10, then the target networks.
  // `expert` (may be null: her has no demos) feeds the optional expert_mix rows and
  // behaviour-cloning term.
  Metrics UpdatePolicy(rl::ReplayBuffer& policy, rl::ReplayBuffer* expert);
  // One update's transitions: batch_size of `policy`, then expert_mix of `expert` (when not
  // null), both relabelled at future_p: [batch_size (+ expert_mix)] rows, raw.
  rl::TransitionBatch SamplePolicyTransitions(rl::ReplayBuffer& policy,
                                              rl::ReplayBuffer* expert) const;
  // DDPG's batch for normalised rows: actor and critic inputs at s and s', the method's reward
  // [B, 1] and the bootstrap stop at success (stop_bootstrap_on_success); no BC rows.
  rl::DdpgBatch PolicyBatch(const Rows& rows);

  // What the deterministic policy computes with, by name: the normalisers' statistics
  // "obs_norm.mean", "obs_norm.std", "goal_norm.mean", "goal_norm.std" [dim] (float64) and the
  // actor's "actor.<Sequential name>" (float32 copies).
  NamedTensors PolicyTensors() const;
  // DDPG's networks and optimisers and the normalisers to/from `dir`.
  void Save(const std::filesystem::path& dir) const;
  void Load(const std::filesystem::path& dir);
  // DDPG's parameters and the normalisers' statistics.
  std::vector<torch::Tensor> StateTensors() const;

  const TrainConfig& Config() const { return config_; }
  AgentDims Dims() const { return dims_; }
  const rl::RewardFn& EnvReward() const { return env_reward_; }
  rl::Ddpg& Ddpg() { return ddpg_; }
  const nn::Normaliser& ObsNorm() const { return obs_norm_; }
  const nn::Normaliser& GoalNorm() const { return goal_norm_; }

 private:
  TrainConfig config_;
  AgentDims dims_;
  rl::RewardFn env_reward_;
  nn::Normaliser obs_norm_, goal_norm_;
  rl::Ddpg ddpg_;
  ActorInput& input_;
  BatchReward& reward_;
};

// The rows of `b` appended to `a` (same dims).
void AppendTransitions(rl::TransitionBatch& a, const rl::TransitionBatch& b);

}  // namespace cfgail::train
