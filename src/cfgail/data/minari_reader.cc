// ReadDataset: metadata.json first (dimensions, env, totals), then every episode of
// main_data.hdf5 checked against it, then the totals against the file.
#include <filesystem>

#include "cfgail/core/error.h"
#include "cfgail/core/json.h"
#include "cfgail/data/episode_check.h"
#include "cfgail/data/hdf5_io.h"
#include "cfgail/data/minari_dataset.h"
#include "cfgail/data/minari_metadata.h"

namespace cfgail::data {
namespace fs = std::filesystem;
namespace {

// throws "<path>: missing (<expected>)" unless `path` exists as a folder or a file
void RequirePath(const fs::path& path, bool folder, const std::string& expected) {
  const bool present = folder ? fs::is_directory(path) : fs::is_regular_file(path);
  if (!present) throw Error(path.string() + ": missing (" + expected + ")");
}

// episode_<index>, shapes from its total_steps attribute and the metadata's dimensions
Episode ReadEpisode(hid_t file, int index, const DatasetInfo& info, const std::string& file_where) {
  const std::string name = "episode_" + std::to_string(index);
  const std::string where = file_where + name + "/";
  H5Id group = OpenGroup(file, name, file_where);

  // attributes
  const int64_t id = ReadInt64Attr(group.get(), "id", where);
  if (id != index) {
    throw Error(where + "attribute 'id': expected " + std::to_string(index) + ", got " +
                std::to_string(id));
  }
  const int64_t total_steps = ReadInt64Attr(group.get(), "total_steps", where);
  if (total_steps < 0 || total_steps > info.max_episode_steps) {
    throw Error(where + "attribute 'total_steps': expected 1 to " +
                std::to_string(info.max_episode_steps) + " (max_episode_steps), got " +
                std::to_string(total_steps));
  }
  Episode episode;
  episode.obs_dim = info.obs_dim;
  episode.goal_dim = info.goal_dim;
  episode.action_dim = info.action_dim;
  episode.seed = ReadUint64Attr(group.get(), "seed", 0, where);

  // the dict observation
  const hsize_t steps = total_steps;
  const hsize_t goal_dim = info.goal_dim;
  H5Id observations = OpenGroup(group.get(), "observations", where);
  const std::string obs_where = where + "observations/";
  episode.observations =
      ReadDoubles(observations.get(), "observation", {steps + 1, hsize_t(info.obs_dim)}, obs_where);
  episode.achieved_goals =
      ReadDoubles(observations.get(), "achieved_goal", {steps + 1, goal_dim}, obs_where);
  episode.desired_goals =
      ReadDoubles(observations.get(), "desired_goal", {steps + 1, goal_dim}, obs_where);

  // per-step arrays, then the optional success flags
  episode.actions = ReadDoubles(group.get(), "actions", {steps, hsize_t(info.action_dim)}, where);
  episode.rewards = ReadDoubles(group.get(), "rewards", {steps}, where);
  episode.terminations = ReadBools(group.get(), "terminations", steps, where);
  episode.truncations = ReadBools(group.get(), "truncations", steps, where);
  if (HasLink(group.get(), "infos")) {
    H5Id infos = OpenGroup(group.get(), "infos", where);
    if (HasLink(infos.get(), "success")) {
      episode.success = ReadBools(infos.get(), "success", steps + 1, where + "infos/");
    }
  }
  ValidateEpisode(episode, info, where);
  return episode;
}

}  // namespace

Dataset ReadDataset(const fs::path& dir, const std::string& expected_env) {
  // the folder and its two files
  const fs::path data = dir / kDataFolder;
  const fs::path metadata_path = data / kMetadataFileName;
  const fs::path hdf5_path = data / kHdf5FileName;
  RequirePath(dir, true, "expected a dataset folder");
  RequirePath(data, true, "expected a Minari dataset folder holding data/");
  RequirePath(metadata_path, false, "expected Minari's metadata.json");
  RequirePath(hdf5_path, false, "expected Minari's main_data.hdf5");

  // metadata and the env it was recorded on
  const Metadata metadata = MetadataFromJson(ReadJsonFile(metadata_path), metadata_path.string());
  const DatasetInfo& info = metadata.info;
  if (!expected_env.empty() && EnvNameFromSpecId(expected_env) != info.env_name) {
    throw Error(metadata_path.string() + ": dataset recorded on '" + EnvSpecId(info.env_name) +
                "', expected env '" + expected_env + "'");
  }

  // every episode, then the totals
  Dataset dataset{info, {}};
  const H5Id file = OpenHdf5File(hdf5_path.string());
  const std::string file_where = hdf5_path.string() + ": ";
  int64_t total_steps = 0;
  for (int64_t i = 0; i < metadata.total_episodes; ++i) {
    dataset.episodes.push_back(ReadEpisode(file.get(), static_cast<int>(i), info, file_where));
    total_steps += dataset.episodes.back().Steps();
  }
  const hsize_t groups = CountLinks(file.get(), hdf5_path.string());
  if (groups != static_cast<hsize_t>(metadata.total_episodes)) {
    throw Error(hdf5_path.string() + ": holds " + std::to_string(groups) + " episode groups, but " +
                metadata_path.string() + " says total_episodes " +
                std::to_string(metadata.total_episodes));
  }
  if (total_steps != metadata.total_steps) {
    throw Error(hdf5_path.string() + ": holds " + std::to_string(total_steps) + " steps, but " +
                metadata_path.string() + " says total_steps " +
                std::to_string(metadata.total_steps));
  }
  return dataset;
}

}  // namespace cfgail::data
