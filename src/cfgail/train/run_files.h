// Files of a run directory other than checkpoints: progress.csv rows, the reward CSVs behind
// the paper's Fig. 5 and Fig. 6, and episode <-> replay-buffer conversion.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "cfgail/data/episode.h"
#include "cfgail/rl/replay_buffer.h"
#include "cfgail/train/agent.h"

namespace cfgail::train {

// Stores one recorded episode in a replay buffer (float32 rows).
void StoreEpisode(const data::Episode& episode, rl::ReplayBuffer& buffer);

// Writes `rows` (one metrics map per epoch) as CSV with `columns` in order; a missing value is
// an empty cell. Atomic.
void WriteCsv(const std::filesystem::path& path, const std::vector<std::string>& columns,
              const std::vector<Metrics>& rows);

// rewards/epoch_<k>.csv: source (expert | policy | counterfactual), d
void WriteRewardSamples(const std::filesystem::path& path, const RewardSamples& samples);

// rewards/trajectories_epoch_<k>.csv: kind (expert | success | failure), t, d
void WriteTrajectoryRewards(const std::filesystem::path& path,
                            const std::map<std::string, std::vector<float>>& by_kind);

// eval_rewards.csv: one row per step of each evaluation episode: episode, success (of the
// episode's final observation), t, d = D(s_t, g, a_t), goal_distance = |achieved_{t+1} - g| and
// the action a_t as a0, a1, ... . rewards[i] [T] is D along episodes[i].
void WriteEvalRewards(const std::filesystem::path& path, const std::vector<data::Episode>& episodes,
                      const std::vector<std::vector<float>>& rewards);

// mean and population std of values (NaN, NaN when empty)
std::pair<double, double> MeanStd(const std::vector<float>& values);

}  // namespace cfgail::train
