#include "cfgail/train/run_state.h"

#include <torch/torch.h>

#include "cfgail/nn/blas.h"
#include "cfgail/train/rollout.h"

namespace cfgail::train {

uint64_t RankSeed(uint64_t seed, int rank) {
  return rank == 0 ? seed : SplitSeed(seed, kRankStreams + static_cast<uint64_t>(rank));
}

RunState::RunState(const TrainConfig& c, Collective* world_in)
    : config(c),
      world(world_in),
      rank(RankOf(world_in)),
      rank_seed(RankSeed(c.seed, rank)),
      explore_rng(SplitSeed(rank_seed, kExploration)),
      cf_rng(SplitSeed(rank_seed, kCounterfactuals)),
      norm_rng(SplitSeed(rank_seed, kNormaliser)),
      log_rng(SplitSeed(rank_seed, kLogging)) {
  config.Validate();
  nn::SetNumThreads(config.threads);  // LibTorch's and OpenBLAS's own pool
  torch::manual_seed(SplitSeed(rank_seed, kTorchSeed));
  env = env::MakeEnv(config.env);
  agent = MakeAgent(config, *env, world);
  const AgentDims dims = DimsOf(*env);
  buffer = std::make_unique<rl::ReplayBuffer>(dims.obs, dims.goal, dims.action,
                                              env->MaxEpisodeSteps(), config.buffer_episodes,
                                              SplitSeed(rank_seed, kPolicyBuffer));
}

}  // namespace cfgail::train
