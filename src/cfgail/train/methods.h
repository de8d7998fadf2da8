// train: the three methods as one small class hierarchy, each adding its part in one place.
// Learner is DDPG+HER itself (--method her): the normalisers, DDPG on the environment's reward,
// the actor on (s, g). GoalGail adds the discriminator D(s, g, a): its update (eq. 7) and its
// output as the reward. CfGoalGail adds the causal model: its pretraining and finetuning (eq. 4-5),
// the actor on the motivator (eq. 9-10) and the counterfactual rows on D's policy side (eq. 6,
// eq. 8). MakeLearner is the registry. Includes LibTorch (Agent hides it from its users).
#pragma once

#include <torch/torch.h>

#include <filesystem>
#include <memory>
#include <vector>

#include "cfgail/core/rng.h"
#include "cfgail/data/episode.h"
#include "cfgail/env/goal_env.h"
#include "cfgail/gail/discriminator.h"
#include "cfgail/gail/discriminator_batch.h"
#include "cfgail/nn/normaliser.h"
#include "cfgail/rl/ddpg.h"
#include "cfgail/rl/replay_buffer.h"
#include "cfgail/scm/causal_model.h"
#include "cfgail/scm/counterfactuals.h"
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

// DDPG+HER, and the base of the imitation methods.
// With a `world` of several ranks (core/collective.h) every network starts from rank 0's weights
// and averages its gradients over the ranks, and the normalisers and mu_u* count every rank's
// rows: the ranks hold the same learnable state throughout.
class Learner {
 public:
  Learner(const TrainConfig& config, AgentDims dims, rl::RewardFn env_reward,
          Collective* world = nullptr);
  virtual ~Learner() = default;
  Learner(const Learner&) = delete;
  Learner& operator=(const Learner&) = delete;

  // `rows` transitions of `buffer` relabelled at share `relabel_p` (rewards from the env's
  // ComputeReward); normalised by Normalise; both by Sample.
  rl::TransitionBatch SampleTransitions(rl::ReplayBuffer& buffer, int rows, double relabel_p) const;
  Rows Normalise(const rl::TransitionBatch& batch) const;
  Rows Sample(rl::ReplayBuffer& buffer, int rows, double relabel_p) const;
  // Adds one episode to the normalisers, its goals HER-relabelled at future_p (as baselines).
  void UpdateNormalisers(const data::Episode& episode, Rng& rng);
  // The deterministic policy on one observation.
  std::vector<double> Act(const env::GoalObservation& obs);

  // The actor's input for normalised s [B, obs], g [B, goal]: (s, g) for her and goalgail.
  virtual torch::Tensor ActorIn(const torch::Tensor& s, const torch::Tensor& g);
  // The same for one row, s [obs] ++ g [goal] normalised (the rollouts' batch-1 path).
  virtual std::vector<float> ActorInOne(const std::vector<float>& s, const std::vector<float>& g);
  // DDPG's reward of a batch [B, 1]: the environment's (sparse, HER-relabelled) for her.
  virtual torch::Tensor Reward(const Rows& rows);
  // Algorithm 1's SCM pretraining on the demos and finetuning on D_E u D_pi: none for her.
  virtual Metrics PretrainScm(rl::ReplayBuffer& expert);
  virtual Metrics FinetuneScm(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert);
  // The reward update (eq. 7 / eq. 8): none for her.
  virtual Metrics UpdateDiscriminator(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert, Rng& rng);
  // The policy update: DDPG's critic on eq. 9 and actor on eq. 10, then the target networks.
  // `expert` (may be null) feeds the optional expert_mix rows and behaviour-cloning term.
  Metrics UpdatePolicy(rl::ReplayBuffer& policy, rl::ReplayBuffer* expert);
  // One update's transitions: batch_size of `policy`, then expert_mix of `expert` (when not
  // null), both relabelled at future_p: [batch_size (+ expert_mix)] rows, raw.
  rl::TransitionBatch SamplePolicyTransitions(rl::ReplayBuffer& policy,
                                              rl::ReplayBuffer* expert) const;
  // DDPG's batch for normalised rows: actor and critic inputs at s and s', the method's reward
  // [B, 1] and the bootstrap stop at success (stop_bootstrap_on_success); no BC rows.
  rl::DdpgBatch PolicyBatch(const Rows& rows);

  // Counterfactual goals g' for the rows of `source` and the actions the method would take for
  // them: here the plain policy's pi(s, g') (no abduction; m_prime undefined).
  virtual scm::Counterfactuals Counterfactuals(const Rows& source, Rng& rng);
  // eq. 8's counterfactual rows (s, g', a') [C, obs + goal + action] for D's policy side, made
  // from the policy batch or the expert batch (scm.cf_source); undefined without an SCM.
  virtual torch::Tensor CounterfactualRows(const Rows& policy, const Rows& expert, Rng& rng);
  // D, or null for her.
  virtual gail::Discriminator* Discriminator() { return nullptr; }

  // What the deterministic policy computes with, by name: the normalisers' statistics
  // "obs_norm.mean", "obs_norm.std", "goal_norm.mean", "goal_norm.std" [dim] (float64) and the
  // actor's "actor.<Sequential name>" (float32 copies).
  virtual std::vector<std::pair<std::string, torch::Tensor>> PolicyTensors() const;

  // Networks, optimisers and normalisers to/from files in `dir`.
  virtual void Save(const std::filesystem::path& dir) const;
  virtual void Load(const std::filesystem::path& dir);
  // Every network's parameters, the normalisers' statistics and mu_u*: what must be the same on
  // every rank.
  virtual std::vector<torch::Tensor> StateTensors() const;

  const TrainConfig& Config() const { return config_; }
  AgentDims Dims() const { return dims_; }
  rl::Ddpg& Ddpg() { return ddpg_; }
  const nn::Normaliser& ObsNorm() const { return obs_norm_; }
  const nn::Normaliser& GoalNorm() const { return goal_norm_; }

 protected:
  // for subclasses whose actor input is wider than (s, g)
  Learner(const TrainConfig& config, AgentDims dims, rl::RewardFn env_reward, int actor_in_dim,
          const rl::DdpgConfig& ddpg, Collective* world);

  TrainConfig config_;
  AgentDims dims_;
  rl::RewardFn env_reward_;
  nn::Normaliser obs_norm_, goal_norm_;
  rl::Ddpg ddpg_;
};

// GoalGAIL (Ding et al. 2019): Learner with the reward r = D(s, g, a) learned on eq. 7 against
// expert tuples relabelled like the policy's (optionally with the env's success term: Reward).
class GoalGail : public Learner {
 public:
  GoalGail(const TrainConfig& config, AgentDims dims, rl::RewardFn env_reward,
           Collective* world = nullptr);

  torch::Tensor Reward(const Rows& rows) override;
  Metrics UpdateDiscriminator(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert,
                              Rng& rng) override;
  gail::Discriminator* Discriminator() override { return disc_.get(); }
  // One update's two sides (eq. 7, eq. 8 with counterfactual rows): expert and policy tuples
  // sampled as the discriminator config says, counterfactuals and mismatched rows added, and
  // both sides' actions noised (discriminator.action_noise).
  gail::DiscriminatorBatch DiscriminatorBatchFor(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert,
                                                 Rng& rng);
  // A freshly initialised D (torch's global RNG) with `config` in place of the current one, over
  // the same ranks (rank 0's initial weights, gradients averaged).
  void ResetDiscriminator(const gail::DiscriminatorConfig& config);

  void Save(const std::filesystem::path& dir) const override;
  void Load(const std::filesystem::path& dir) override;
  std::vector<torch::Tensor> StateTensors() const override;

 protected:
  GoalGail(const TrainConfig& config, AgentDims dims, rl::RewardFn env_reward, int actor_in_dim,
           Collective* world);

 private:
  gail::RewardTransform transform_;
  Collective* world_;  // D's ranks, a reset D's too
  std::unique_ptr<gail::Discriminator> disc_;
};

// The paper's method: GoalGail with the causal model, the actor on the motivator
// m = e_m(s, g, mu_u*) (eq. 9-10) and eq. 8's counterfactual rows on D's policy side.
class CfGoalGail : public GoalGail {
 public:
  CfGoalGail(const TrainConfig& config, AgentDims dims, rl::RewardFn env_reward,
             Collective* world = nullptr);

  torch::Tensor ActorIn(const torch::Tensor& s, const torch::Tensor& g) override;
  std::vector<float> ActorInOne(const std::vector<float>& s, const std::vector<float>& g) override;
  Metrics PretrainScm(rl::ReplayBuffer& expert) override;
  Metrics FinetuneScm(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert) override;
  scm::Counterfactuals Counterfactuals(const Rows& source, Rng& rng) override;
  torch::Tensor CounterfactualRows(const Rows& policy, const Rows& expert, Rng& rng) override;

  // and e_m's "scm.m_encoder.<Sequential name>" and mu_u* "scm.mu_u_star" [u_dim] (float32)
  std::vector<std::pair<std::string, torch::Tensor>> PolicyTensors() const override;
  void Save(const std::filesystem::path& dir) const override;
  void Load(const std::filesystem::path& dir) override;
  std::vector<torch::Tensor> StateTensors() const override;

 private:
  // (s, g, m) or m alone (policy_input), for a given motivator m [B, m_dim]
  torch::Tensor WithMotivator(const torch::Tensor& s, const torch::Tensor& g,
                              const torch::Tensor& m) const;

  scm::CausalModel scm_;
};

// The method of config.method, over the ranks of `world` (null: one process).
std::unique_ptr<Learner> MakeLearner(const TrainConfig& config, AgentDims dims,
                                     rl::RewardFn env_reward, Collective* world = nullptr);

}  // namespace cfgail::train
