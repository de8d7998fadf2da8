// train: a run's checkpointed deterministic policy on its own: config.json and the checkpoint's
// normalisers and networks (each checked against its hash), read under the run's shared lock;
// not its replay buffers, demos, counters or RNG states, so that acting needs a fraction of
// Trainer::Open's time and memory. The Python module's load_policy is one.
#pragma once

#include <filesystem>
#include <memory>
#include <vector>

#include "cfgail/core/run_lock.h"
#include "cfgail/env/goal_env.h"
#include "cfgail/expert/policy.h"
#include "cfgail/train/agent.h"
#include "cfgail/train/config.h"

namespace cfgail::train {

class SavedPolicy {
 public:
  // The policy of the run in `run_dir` at its last checkpoint; throws Error naming the file for
  // a folder that is not a run, a bad config.json, or a missing, damaged or foreign checkpoint.
  // Holds the run's lock shared (LockMode::kRead) while it lives.
  static std::unique_ptr<SavedPolicy> Load(const std::filesystem::path& run_dir);

  // obs -> action [4]: pi(s, g) or pi(e_m(s, g, mu_u*)) (eq. 9-10), no exploration.
  expert::Policy& Policy() { return agent_->Policy(); }
  const TrainConfig& Config() const { return config_; }
  const env::GoalEnv& Env() const { return *env_; }  // the run's task
  int Epoch() const { return epoch_; }               // the epochs the checkpoint has trained
  // What the policy computes with, by name (Agent::PolicyState).
  std::vector<NamedArray> State() const { return agent_->PolicyState(); }

 private:
  SavedPolicy() = default;

  std::unique_ptr<RunLock> lock_;
  TrainConfig config_;
  int epoch_ = 0;
  std::unique_ptr<env::GoalEnv> env_;  // the task, whose ComputeReward the agent holds
  std::unique_ptr<Agent> agent_;
};

}  // namespace cfgail::train
