// Files of a run directory other than checkpoints: progress.csv rows and the reward CSVs behind
// the paper's Fig. 5 and Fig. 6.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "cfgail/core/file_format.h"
#include "cfgail/core/json.h"
#include "cfgail/data/episode.h"
#include "cfgail/rl/replay_buffer.h"
#include "cfgail/train/agent.h"

namespace cfgail::train {

// run.json's format: version 1 always names "run_id" and "blas_core" ("" for runs from before
// ids and cores), at the top and in each of "resumes"; version 0, before versions, might not.
const FileFormat& RunFileFormat();

// run.json at `path` at the current format (a run from before run.json: that of an empty one);
// Error for a file that is not a JSON object or of a newer format.
Json ReadRunFile(const std::filesystem::path& path);

// The run id of run.json ("" for runs from before ids, or without run.json); Error as
// ReadRunFile, and for a run_id that is not a string.
std::string ReadRunId(const std::filesystem::path& path);

// Writes `rows` (one metrics map per epoch) as CSV with `columns` in order; a missing value is
// an empty cell. Atomic.
void WriteCsv(const std::filesystem::path& path, const std::vector<std::string>& columns,
              const std::vector<Metrics>& rows);

// Checks every row of an existing samples.csv.gz (as AppendRewardSamples reads them): throws Error
// naming the file and the first bad row.
void CheckRewardSamples(const std::filesystem::path& path);

// rewards/samples.csv.gz: epoch, source (expert | policy | counterfactual), d. Adds epoch
// `epoch`'s samples after the rows of the epochs before it (rows of this or later epochs, left by
// an interrupted run, are dropped first). A run begun by an older binary has no samples.csv.gz
// but rewards/epoch_<k>.csv files: their rows come first. Atomic.
void AppendRewardSamples(const std::filesystem::path& path, int epoch,
                         const RewardSamples& samples);

// rewards/trajectories_epoch_<k>.csv: kind (expert | success | failure), t, d
void WriteTrajectoryRewards(const std::filesystem::path& path,
                            const std::map<std::string, std::vector<float>>& by_kind);

// eval_rewards.csv: one row per step of each evaluation episode: episode, success (of the
// episode's final observation), t, d = D(s_t, g, a_t), goal_distance = |achieved_{t+1} - g| and
// the action a_t as a0, a1, ... . rewards[i] [T] is D along episodes[i].
void WriteEvalRewards(const std::filesystem::path& path, const std::vector<data::Episode>& episodes,
                      const std::vector<std::vector<float>>& rewards);

// One row of the goal-sensitivity probe of D: D along a demonstration with a goal g' in place of
// its own desired goal g.
struct GoalProbeRow {
  int demo = 0;
  int goal_episode = -1;    // the evaluation episode whose goal is g'; -1: the demo's own goal
  double goal_shift = 0.0;  // |g' - g|
  double d_mean = 0.0;      // mean over the demo's steps of D(s_t, g', a_t)
  double d_end = 0.0;       // the same over its last kProbeEndSteps steps (object at g)
};
constexpr int kProbeEndSteps = 10;

// A copy of `episode` whose desired goal is `goal` [goal_dim] at every observation.
data::Episode WithDesiredGoal(const data::Episode& episode, const double* goal);

// eval_goal_probe.csv: demo, goal_episode, goal_shift, d_mean, d_end, one row per GoalProbeRow.
void WriteGoalProbe(const std::filesystem::path& path, const std::vector<GoalProbeRow>& rows);

// mean and population std of values (NaN, NaN when empty)
std::pair<double, double> MeanStd(const std::vector<float>& values);

}  // namespace cfgail::train
