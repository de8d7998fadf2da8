// data: demonstration datasets in the Minari 0.5 layout. A dataset is a folder `<dir>/data/` with
// `main_data.hdf5` (one group `episode_<i>` per episode) and `metadata.json` (Gymnasium space and
// env-spec serialisation as JSON-encoded strings), so that Minari and h5py read our files and we
// read theirs. Writing is atomic (staged next to the target, then exchanged) and never replaces
// what cfgail did not write; reading verifies the file's checksum or contains libhdf5's crashes,
// then validates every group, shape, dtype and value and throws cfgail::Error naming the file,
// episode and field.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "cfgail/core/json.h"
#include "cfgail/data/episode.h"

namespace cfgail::data {

// What metadata.json says about a dataset. env_name is the project's task name ("FetchPush");
// metadata.json stores it as the Gymnasium env-spec id ("FetchPush-v4", see EnvSpecId).
struct DatasetInfo {
  std::string dataset_id;      // e.g. "fetch/push/expert-v0"
  std::string env_name;        // e.g. "FetchPush"
  std::string algorithm_name;  // the expert that recorded the episodes
  std::string author;
  int obs_dim = 0;
  int goal_dim = 3;
  int action_dim = 4;
  int max_episode_steps = 50;
};

struct Dataset {
  DatasetInfo info;
  std::vector<Episode> episodes;
};

// The Gymnasium env-spec id of a task name: "FetchPush" -> "FetchPush-v4".
std::string EnvSpecId(const std::string& env_name);
// The task name of an env-spec id, dropping a "-v<N>" suffix and the namespace of cfgail's own
// Gymnasium envs: "FetchPush-v4" and "cfgail/FetchPush-v0" -> "FetchPush".
// A name without a version comes back unchanged.
std::string EnvNameFromSpecId(const std::string& spec_id);

// What WriteDataset may do with an existing `<dir>/data`: nothing, or replace a dataset that
// cfgail wrote (recognised by its metadata.json). Anything else there is never replaced.
enum class Overwrite { kNever, kOwnDataset };

// Writes `<dir>/data/main_data.hdf5` (checksummed HDF5 metadata) and `<dir>/data/metadata.json`
// (recording the HDF5 file's SHA-256). Validates `info` and every episode first (at least one,
// dimensions, array sizes, T in [1, max_episode_steps], finite values) and refuses a `<dir>` that
// is not a folder and a `<dir>/data` that `overwrite` does not allow replacing; on any error
// throws Error and leaves no output, an old dataset intact. A replaced dataset is swapped out in
// one atomic step: at every instant `<dir>/data` is the old or the new dataset, complete.
void WriteDataset(const std::filesystem::path& dir, const DatasetInfo& info,
                  const std::vector<Episode>& episodes, Overwrite overwrite = Overwrite::kNever);

// The target checks of WriteDataset alone, for callers that refuse before recording anything.
void CheckDatasetTarget(const std::filesystem::path& dir, Overwrite overwrite);

// Reads and validates the dataset in `<dir>/data/`. A non-empty `expected_env` (a task name or an
// env-spec id) must match the dataset's env; the project's tasks must have their dimensions; a
// dataset without episodes is an Error. main_data.hdf5 is verified against the SHA-256 its
// metadata.json records before libhdf5 parses it; a file without one (third-party) is first read
// in a child process, so that a crash of libhdf5 on a damaged file is an Error here. Episodes
// without `infos/success` get empty `success`.
Dataset ReadDataset(const std::filesystem::path& dir, const std::string& expected_env = "");

// What `cfgail inspect` prints.
struct DatasetSummary {
  std::string env;
  int episodes = 0;
  long steps = 0;
  int obs_dim = 0;
  int goal_dim = 0;
  int action_dim = 0;
  double success_rate = 0.0;  // share of episodes successful at their final observation
  double mean_return = 0.0;   // mean over episodes of the summed rewards
};

DatasetSummary Summarise(const Dataset& dataset);
Json SummaryToJson(const DatasetSummary& summary);

}  // namespace cfgail::data
