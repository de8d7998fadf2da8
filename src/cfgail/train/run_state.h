// train: the state of one training run that Algorithm 1 advances and a checkpoint holds: the
// resolved config, the task, the demonstrations, the agent, both replay buffers,
// the run's RNG streams and its counters. Trainer (trainer.h) owns one and keeps it in its run
// directory.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "cfgail/core/rng.h"
#include "cfgail/data/episode.h"
#include "cfgail/env/goal_env.h"
#include "cfgail/rl/replay_buffer.h"
#include "cfgail/train/agent.h"
#include "cfgail/train/config.h"

namespace cfgail::train {

// One stream of the run seed per component (SplitSeed(seed, stream)), so each RNG is independent
// and reproducible.
enum SeedStream : uint64_t {
  kTorchSeed = 1,
  kTrainEpisodes,
  kExploration,
  kPolicyBuffer,
  kExpertBuffer,
  kDemoEpisodes,
  kTestEpisodes,
  kCounterfactuals,
  kNormaliser,
  kLogging,
};

struct RunState {
  // Builds the env, the agent (torch seeded first) and the empty policy buffer.
  explicit RunState(const TrainConfig& config);

  TrainConfig config;
  std::unique_ptr<env::GoalEnv> env;
  std::vector<data::Episode> demos;
  std::unique_ptr<Agent> agent;
  std::unique_ptr<rl::ReplayBuffer> buffer;         // R
  std::unique_ptr<rl::ReplayBuffer> expert_buffer;  // D_E (null for her)
  Rng explore_rng, cf_rng, norm_rng, log_rng;
  bool scm_pretrained = false;  // Algorithm 1's pretraining done
  int epoch = 0;
  long episodes = 0, env_steps = 0;
  double wall_s = 0.0;
  std::vector<Metrics> rows;  // progress.csv, one per epoch
};

}  // namespace cfgail::train
