// run: files of a run directory other than checkpoints: run.json, progress.csv rows and the
// reward CSVs behind the paper's Fig. 5 and Fig. 6.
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

namespace cfgail::run {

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
              const std::vector<train::Metrics>& rows);

// Checks every row of an existing samples.csv.gz (as AppendRewardSamples reads them): throws Error
// naming the file and the first bad row.
void CheckRewardSamples(const std::filesystem::path& path);

// rewards/samples.csv.gz: epoch, source (expert | policy | counterfactual), d. Adds epoch
// `epoch`'s samples after the rows of the epochs before it (rows of this or later epochs, left by
// an interrupted run, are dropped first). A run begun by an older binary has no samples.csv.gz
// but rewards/epoch_<k>.csv files: their rows come first. Atomic.
void AppendRewardSamples(const std::filesystem::path& path, int epoch,
                         const train::RewardSamples& samples);

// rewards/trajectories_epoch_<k>.csv: kind (expert | success | failure), t, d
void WriteTrajectoryRewards(const std::filesystem::path& path,
                            const std::map<std::string, std::vector<float>>& by_kind);

// mean and population std of values (NaN, NaN when empty)
std::pair<double, double> MeanStd(const std::vector<float>& values);

}  // namespace cfgail::run
