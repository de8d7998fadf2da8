// Agent: one run's method (methods.h: its components, the policy learner and, where the method
// has them, the reward model D and the counterfactual model) as the trainer, the evaluator, the
// benchmarks and the Python module meet it. Its job: the one LibTorch-free face of a method
// (the pimpl keeps every torch type out of this interface; config.h still brings the torch
// headers in, through the module configs it holds), the check that an imitation method has its
// demos, and the policy as an expert::Policy; Algorithm 1's steps and the probes go through it.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cfgail/core/collective.h"
#include "cfgail/core/json.h"
#include "cfgail/core/rng.h"
#include "cfgail/data/episode.h"
#include "cfgail/env/goal_env.h"
#include "cfgail/expert/policy.h"
#include "cfgail/rl/replay_buffer.h"
#include "cfgail/train/config.h"

namespace cfgail::train {

struct AgentDims {
  int obs = 0, goal = 0, action = 0;
};

// The observation, goal and action sizes of `env`.
AgentDims DimsOf(const env::GoalEnv& env);

// Named scalar metrics of one step, e.g. {"losses/critic", 0.12}.
using Metrics = std::map<std::string, double>;

// Running means of named metrics (over a cycle, an epoch).
class MetricMeans {
 public:
  void Add(const std::string& key, double value);
  void Add(const Metrics& metrics);
  Metrics Means() const;

 private:
  std::map<std::string, std::pair<double, int>> sums_;  // key -> (sum, count)
};

// D on one batch: values of D in [0, 1] per row.
struct RewardSamples {
  std::vector<float> expert, policy, counterfactual;  // [rows]
};

// Counterfactual quality (cf-goalgail): mean L2 distance to the scripted expert's action for
// (s, g') of the counterfactual action a' = pi(e_m(s, g', e_u(s, g, a))), of the plain
// pi(e_m(s, g', mu_u*)) (no abduction), and of a uniform random action.
struct CounterfactualQuality {
  double cf = 0.0, plain = 0.0, random = 0.0;
  int rows = 0;
  bool abducted = false;  // cf differs from plain (the method has an SCM)
};

// One named array of the policy's state (Agent::PolicyState): its shape and its values row-major,
// held exactly in double (float32 arrays say float64 = false).
struct NamedArray {
  std::string name;
  std::vector<int64_t> shape;
  std::vector<double> values;
  bool float64 = false;
};

class Learner;

class Agent {
 public:
  // Over the ranks of `world` (null: one process), whose learnable state it keeps the same
  // (methods.h).
  Agent(const TrainConfig& config, AgentDims dims, rl::RewardFn env_reward,
        Collective* world = nullptr);
  ~Agent();
  Agent(const Agent&) = delete;
  Agent& operator=(const Agent&) = delete;

  // Updates the normalisers from one episode with HER-relabelled goals (as baselines does).
  void UpdateNormalisers(const data::Episode& episode, Rng& rng);

  // The deterministic policy: obs -> action, pi(s, g) or pi(e_m(s, g, mu_u*)) (eq. 9-10).
  expert::Policy& Policy();

  // Algorithm 1's steps (train/algorithm.cc calls them in order). `expert` is null for her, and
  // the steps that need demonstrations then do nothing; an imitation method without them is an
  // Error.
  // SCM pretraining on the demos: n iterations of eq. 4 and eq. 5.
  Metrics PretrainScm(rl::ReplayBuffer* expert);
  // SCM finetuning on D_E u D_pi (section 4.1, eq. 4-5).
  Metrics FinetuneScm(rl::ReplayBuffer& policy, rl::ReplayBuffer* expert);
  // The reward update: D on eq. 7, or on eq. 8 with counterfactuals drawn from `rng`, at D's own
  // config (batch size, updates per cycle, relabelling share).
  Metrics UpdateDiscriminator(rl::ReplayBuffer& policy, rl::ReplayBuffer* expert, Rng& rng);
  // The policy update: DDPG on eq. 9 (critic) and eq. 10 (actor), then the targets.
  Metrics UpdatePolicy(rl::ReplayBuffer& policy, rl::ReplayBuffer* expert);
  // A freshly initialised D (torch's global RNG) with `config` in place of the current one;
  // throws Error for her.
  void ResetDiscriminator(const gail::DiscriminatorConfig& config);

  // Probes (train/probes.cc), written to progress.csv and rewards/ once per epoch.
  // D on `rows` fresh relabelled rows of each side (empty for her).
  RewardSamples SampleRewards(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert, int rows,
                              Rng& rng);
  // D along one episode with its own goal: [T] (empty for her).
  std::vector<float> EpisodeRewards(const data::Episode& episode);
  // Counterfactual quality on `rows` expert rows against the task's scripted expert, whose true
  // action for (s, g') is expert::ExpertAction; distances over expert::ComparedActionDims.
  CounterfactualQuality MeasureCounterfactuals(rl::ReplayBuffer& expert, int rows, Rng& rng);

  // What the deterministic policy computes with, by name (Learner::PolicyTensors): the
  // normalisers' statistics, the actor's parameters, and for cf-goalgail e_m's and mu_u*.
  std::vector<NamedArray> PolicyState() const;

  // Every learnable state (networks, optimisers, normalisers) to/from files in `dir`.
  void Save(const std::filesystem::path& dir) const;
  void Load(const std::filesystem::path& dir);
  // SHA-256 (hex) of every network's parameters, the normalisers' statistics and mu_u*: equal on
  // every rank of a run unless the ranks diverged.
  std::string StateDigest() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The agent of `config` for `env`: its sizes, and its reward for relabelled goals (HER's
// EnvReward; `env` outlives the agent). The one way the trainer and a saved run's loader build it.
std::unique_ptr<Agent> MakeAgent(const TrainConfig& config, const env::GoalEnv& env,
                                 Collective* world = nullptr);

}  // namespace cfgail::train
