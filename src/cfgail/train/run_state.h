// train: the state of one training run that Algorithm 1 advances and a checkpoint holds: the
// resolved config, the task, the demonstrations, the agent, both replay buffers,
// the run's RNG streams and its counters. run::Trainer (run/trainer.h) owns one and keeps it in
// its run directory; Algorithm 1 (algorithm.h) advances it and run/checkpoint.h saves it.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "cfgail/core/collective.h"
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
  kRankStreams = 1 << 20,  // rank r > 0 draws from SplitSeed(seed, kRankStreams + r)
};

// The seed behind rank `rank`'s streams: the run seed itself on rank 0, so that one process
// computes what it computes without MPI. The demos and the test episodes' goals come from the run
// seed on every rank.
uint64_t RankSeed(uint64_t seed, int rank);

struct RunState {
  // Builds the env, the agent (torch seeded first) and the empty policy buffer, as rank
  // RankOf(world) of SizeOf(world) (null: one process).
  explicit RunState(const TrainConfig& config, Collective* world = nullptr);

  TrainConfig config;
  Collective* const world;
  const int rank;
  const uint64_t rank_seed;  // RankSeed(config.seed, rank)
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
  // names the run in run.json and in its checkpoint, so that no other run's checkpoint resumes
  // here (empty in runs from before run ids, and on ranks > 0)
  std::string run_id;
};

}  // namespace cfgail::train
