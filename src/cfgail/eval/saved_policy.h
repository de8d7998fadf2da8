// eval: a run's checkpointed policy and D on their own: config.json and the checkpoint's
// normalisers and networks (each checked against its hash), read under the run's lock; not its
// replay buffers, counters or RNG states, so that acting needs a fraction of Trainer::Open's time
// and memory. `cfgail eval`, `cfgail render` and the Python module's load_policy use one.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "cfgail/core/run_lock.h"
#include "cfgail/data/episode.h"
#include "cfgail/env/goal_env.h"
#include "cfgail/expert/policy.h"
#include "cfgail/train/agent.h"
#include "cfgail/train/config.h"

namespace cfgail::eval {

class SavedPolicy {
 public:
  // The policy of the run in `run_dir` at its last checkpoint; throws Error naming the file for
  // a folder that is not a run, a bad config.json, or a missing, damaged or foreign checkpoint.
  // Holds the run's lock in `mode` while it lives (kRead shared; kWrite for a caller that writes
  // into the run, as eval does).
  static std::unique_ptr<SavedPolicy> Load(const std::filesystem::path& run_dir,
                                           LockMode mode = LockMode::kRead);

  // obs -> action [4]: pi(s, g) or pi(e_m(s, g, mu_u*)) (eq. 9-10), no exploration.
  expert::Policy& Policy() { return agent_->Policy(); }
  const train::TrainConfig& Config() const { return config_; }
  const env::GoalEnv& Env() const { return *env_; }  // the run's task
  int Epoch() const { return epoch_; }               // the epochs the checkpoint has trained
  // What the policy computes with, by name (Agent::PolicyState).
  std::vector<train::NamedArray> State() const { return agent_->PolicyState(); }
  // `count` deterministic episodes on the run's task, seeds SplitSeed(seed, i) (as Trainer's).
  std::vector<data::Episode> TestEpisodes(int count, uint64_t seed);
  // D along `episode` with its own goal: [T] (empty for her).
  std::vector<float> EpisodeRewards(const data::Episode& episode) {
    return agent_->EpisodeRewards(episode);
  }
  // The run's demos (its demos/ folder; empty for her).
  std::vector<data::Episode> Demos() const;

 private:
  SavedPolicy() = default;

  std::filesystem::path run_dir_;
  std::unique_ptr<RunLock> lock_;
  train::TrainConfig config_;
  int epoch_ = 0;
  std::unique_ptr<env::GoalEnv> env_;  // the task, whose ComputeReward the agent holds
  std::unique_ptr<train::Agent> agent_;
};

}  // namespace cfgail::eval
