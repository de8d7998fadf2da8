// data: demonstration datasets in the Minari 0.5 layout. A dataset is a folder `<dir>/data/` with
// `main_data.hdf5` (one group `episode_<i>` per episode) and `metadata.json` (Gymnasium space and
// env-spec serialisation as JSON-encoded strings), so that Minari and h5py read our files and we
// read theirs. Writing is atomic (staged next to the target, then renamed); reading validates
// every group, shape, dtype and value and throws cfgail::Error naming the file, episode and field.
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
// The task name of an env-spec id, dropping a "-v<N>" suffix: "FetchPush-v4" -> "FetchPush".
// A name without a version comes back unchanged.
std::string EnvNameFromSpecId(const std::string& spec_id);

// Writes `<dir>/data/main_data.hdf5` and `<dir>/data/metadata.json`, replacing an existing
// `<dir>/data`. Validates `info` and every episode first (dimensions, array sizes, T in
// [1, max_episode_steps], finite values); on any error throws Error and leaves no output.
void WriteDataset(const std::filesystem::path& dir, const DatasetInfo& info,
                  const std::vector<Episode>& episodes);

// Reads and validates the dataset in `<dir>/data/`. A non-empty `expected_env` (a task name or an
// env-spec id) must match the dataset's env. Episodes without `infos/success` get empty `success`.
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
