// Agent: the learnable parts of one run and Algorithm 1's update step. It owns the observation
// and goal normalisers, DDPG (actor and critic), and for the imitation methods the discriminator
// D(s, g, a) and for cf-goalgail the causal model (two VAEs). Acting and learning both go
// through here, so the trainer, the evaluator and the benchmarks share one code path.
// LibTorch types stay behind the pimpl: none appears in this interface (config.h still brings
// the torch headers in, through the module configs it holds).
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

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
};

class Agent {
 public:
  Agent(const TrainConfig& config, AgentDims dims, rl::RewardFn env_reward);
  ~Agent();
  Agent(const Agent&) = delete;
  Agent& operator=(const Agent&) = delete;

  // Updates the normalisers from one episode with HER-relabelled goals (as baselines does).
  void UpdateNormalisers(const data::Episode& episode, Rng& rng);

  // The deterministic policy: obs -> action, pi(s, g) or pi(e_m(s, g, mu_u*)) (eq. 9-10).
  expert::Policy& Policy();

  // Algorithm 1, SCM pretraining on the demos: n iterations of eq. 4 and eq. 5.
  Metrics PretrainScm(rl::ReplayBuffer& expert);
  // One cycle of Algorithm 1 after the rollouts: SCM finetuning on D_E u D_pi, D updates on
  // eq. 7 / eq. 8, DDPG updates on eq. 9-10, target update. `expert` is null for her.
  Metrics TrainCycle(rl::ReplayBuffer& policy, rl::ReplayBuffer* expert, Rng& rng);
  // The cycle's D updates alone (eq. 7, or eq. 8 with counterfactuals from `rng`), at D's own
  // config: batch size, updates per cycle, relabelling share. Empty metrics for her.
  Metrics UpdateDiscriminator(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert, Rng& rng);
  // A freshly initialised D (torch's global RNG) with `config` in place of the current one;
  // throws Error for her.
  void ResetDiscriminator(const gail::DiscriminatorConfig& config);

  // D on `rows` fresh relabelled rows of each side (empty for her).
  RewardSamples SampleRewards(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert, int rows,
                              Rng& rng);
  // D along one episode with its own goal: [T].
  std::vector<float> EpisodeRewards(const data::Episode& episode);
  // Counterfactual quality on `rows` expert rows; expert_action(obs with goal g') gives the
  // truth. Distances use the first `compared_dims` action dims (3 where the gripper is blocked).
  CounterfactualQuality MeasureCounterfactuals(
      rl::ReplayBuffer& expert, int rows, Rng& rng, int compared_dims,
      const std::function<std::vector<double>(const env::GoalObservation&)>& expert_action);

  // Every learnable state (networks, optimisers, normalisers) to/from files in `dir`.
  void Save(const std::filesystem::path& dir) const;
  void Load(const std::filesystem::path& dir);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cfgail::train
