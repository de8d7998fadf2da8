// Rollouts: run a Policy in a GoalEnv and record the episode (the recorder of demos and the
// evaluator of trained policies), the exploration wrapper used while training, and the episode
// -> replay buffer conversion.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include "cfgail/core/rng.h"
#include "cfgail/data/episode.h"
#include "cfgail/data/minari_dataset.h"
#include "cfgail/env/goal_env.h"
#include "cfgail/expert/policy.h"
#include "cfgail/rl/replay_buffer.h"

namespace cfgail::train {

// Runs one full episode (env.MaxEpisodeSteps() steps) from env.Reset(seed) and records it.
data::Episode RunEpisode(env::GoalEnv& env, expert::Policy& policy, uint64_t seed);

// Runs `count` episodes with seeds SplitSeed(seed, i), i = 0..count-1.
std::vector<data::Episode> RunEpisodes(env::GoalEnv& env, expert::Policy& policy, int count,
                                       uint64_t seed);

// Demonstrations: episodes of the task's scripted expert and the metadata to store them with.
struct Demos {
  std::vector<data::Episode> episodes;
  data::DatasetInfo info;
};
// Records `count` episodes of env's scripted expert (expert::MakeExpert), episode i reset with
// SplitSeed(seed, i); `on_episode(i + 1, episode)` after each (e.g. a progress line). Used by the
// trainer (a run's own demos) and `cfgail demos`.
Demos RecordDemos(env::GoalEnv& env, int count, uint64_t seed,
                  const std::function<void(int done, const data::Episode&)>& on_episode = {});

// The episodes of the dataset at `dir` for `env`'s task, each of the task's full horizon (Error
// naming `dir` otherwise): a run's demos/, or the user's --demos.
std::vector<data::Episode> ReadDemoEpisodes(const std::filesystem::path& dir,
                                            const env::GoalEnv& env);

// HER's reward for relabelled goals: the environment's own ComputeReward (`env` outlives it).
rl::RewardFn EnvReward(const env::GoalEnv& env);

// Stores one recorded episode in a replay buffer (float32 rows).
void StoreEpisode(const data::Episode& episode, rl::ReplayBuffer& buffer);

// Dataset metadata for episodes of `env` recorded by the policy named `algorithm`.
data::DatasetInfo DatasetInfoFor(const env::GoalEnv& env, const std::string& algorithm);

// How many of `episodes` end in success.
long Successes(const std::vector<data::Episode>& episodes);
// Share of episodes whose final observation is a success.
double SuccessRate(const std::vector<data::Episode>& episodes);

// Exploration of baselines HER: with probability random_eps a uniform random action, otherwise
// the wrapped policy's action plus N(0, noise_eps^2) noise, clipped to [-1, 1].
class ExplorationPolicy : public expert::Policy {
 public:
  ExplorationPolicy(expert::Policy& base, double noise_eps, double random_eps, Rng& rng);
  void Reset() override { base_.Reset(); }
  std::vector<double> Act(const env::GoalObservation& obs) override;
  std::string Name() const override { return base_.Name() + "+exploration"; }

 private:
  expert::Policy& base_;
  double noise_eps_, random_eps_;
  Rng& rng_;
};

}  // namespace cfgail::train
