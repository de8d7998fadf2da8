// train: a method as the components it owns, behind the one interface that Algorithm 1, the
// probes and the checkpoint use. Every method has a PolicyLearner (DDPG + HER,
// policy_learner.h); GoalGAIL adds the reward model D (reward_model.h); the paper's method adds
// the counterfactual model (counterfactual_model.h). Each method is one class in its own file
// (her.h, goalgail.h, cf_goalgail.h) that says what it does at each step, and MakeLearner
// (methods.cc) is the registry, one line per method. Includes LibTorch (Agent hides it).
#pragma once

#include <torch/torch.h>

#include <filesystem>
#include <memory>
#include <vector>

#include "cfgail/core/collective.h"
#include "cfgail/core/rng.h"
#include "cfgail/data/episode.h"
#include "cfgail/gail/discriminator.h"
#include "cfgail/rl/replay_buffer.h"
#include "cfgail/train/agent.h"
#include "cfgail/train/config.h"
#include "cfgail/train/policy_learner.h"

namespace cfgail::train {

class Learner {
 public:
  virtual ~Learner() = default;

  // DDPG + HER: the normalisers, the policy and its update (eq. 9-10).
  virtual PolicyLearner& Policy() = 0;
  virtual const PolicyLearner& Policy() const = 0;

  // Algorithm 1's steps besides the policy update, on the demos `expert`: the SCM's pretraining
  // and finetuning (eq. 4-5) and the reward update (eq. 7 / eq. 8).
  virtual Metrics PretrainScm(rl::ReplayBuffer& expert) = 0;
  virtual Metrics FinetuneScm(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert) = 0;
  virtual Metrics UpdateReward(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert, Rng& rng) = 0;

  // The probes of probes.h: D on fresh rows of each side and on their counterfactual rows
  // (Fig. 5), D along one episode (Fig. 6), and the counterfactual actions' distance to the
  // scripted expert's.
  virtual RewardSamples ProbeRewards(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert, int rows,
                                     Rng& rng) = 0;
  virtual std::vector<float> ProbeEpisodeRewards(const data::Episode& episode) = 0;
  virtual CounterfactualQuality ProbeCounterfactuals(rl::ReplayBuffer& expert, int rows,
                                                     Rng& rng) = 0;
  // refit-d: a freshly initialised D (torch's global RNG) with `config`; Error without a D.
  virtual void ResetDiscriminator(const gail::DiscriminatorConfig& config) = 0;

  // What the deterministic policy computes with, by name (PolicyLearner::PolicyTensors, and
  // cf-goalgail's e_m and mu_u*).
  virtual NamedTensors PolicyTensors() const = 0;
  // Every component's networks, optimisers and normalisers to/from files in `dir`.
  virtual void Save(const std::filesystem::path& dir) const = 0;
  virtual void Load(const std::filesystem::path& dir) = 0;
  // Every network's parameters, the normalisers' statistics and mu_u*: what must be the same on
  // every rank.
  virtual std::vector<torch::Tensor> StateTensors() const = 0;
};

// The method of config.method over the ranks of `world` (null: one process), its networks
// initialised from torch's global RNG: DDPG's first, then D's, then the SCM's.
std::unique_ptr<Learner> MakeLearner(const TrainConfig& config, AgentDims dims,
                                     rl::RewardFn env_reward, Collective* world = nullptr);

}  // namespace cfgail::train
