// WriteDataset: validate everything, write the HDF5 file and metadata.json into a staged folder
// next to the target, then rename the staged data/ into place.
#include <filesystem>
#include <system_error>

#include "cfgail/core/error.h"
#include "cfgail/core/files.h"
#include "cfgail/data/episode_check.h"
#include "cfgail/data/hdf5_io.h"
#include "cfgail/data/minari_dataset.h"
#include "cfgail/data/minari_metadata.h"

namespace cfgail::data {
namespace fs = std::filesystem;
namespace {

void ValidateInfo(const DatasetInfo& info, const std::string& where) {
  if (info.env_name.empty()) throw Error(where + ": env_name is empty");
  if (info.obs_dim <= 0 || info.goal_dim <= 0 || info.action_dim <= 0 ||
      info.max_episode_steps <= 0) {
    throw Error(where +
                ": obs_dim, goal_dim, action_dim and max_episode_steps must be positive, got " +
                std::to_string(info.obs_dim) + ", " + std::to_string(info.goal_dim) + ", " +
                std::to_string(info.action_dim) + ", " + std::to_string(info.max_episode_steps));
  }
}

// one group episode_<index> with Minari's attributes and datasets
void WriteEpisode(hid_t file, int index, const Episode& episode, const std::string& file_where) {
  const std::string name = "episode_" + std::to_string(index);
  const std::string where = file_where + name + "/";
  H5Id group = CreateGroup(file, name, file_where);
  WriteInt64Attr(group.get(), "id", index, where);
  WriteInt64Attr(group.get(), "total_steps", episode.Steps(), where);
  WriteUint64Attr(group.get(), "seed", episode.seed, where);

  // the dict observation, one dataset per key
  const hsize_t steps = episode.Steps();
  const hsize_t goal_dim = episode.goal_dim;
  H5Id observations = CreateGroup(group.get(), "observations", where);
  const std::string obs_where = where + "observations/";
  WriteDoubles(observations.get(), "observation", episode.observations,
               {steps + 1, hsize_t(episode.obs_dim)}, obs_where);
  WriteDoubles(observations.get(), "achieved_goal", episode.achieved_goals, {steps + 1, goal_dim},
               obs_where);
  WriteDoubles(observations.get(), "desired_goal", episode.desired_goals, {steps + 1, goal_dim},
               obs_where);

  // per-step arrays
  WriteDoubles(group.get(), "actions", episode.actions, {steps, hsize_t(episode.action_dim)},
               where);
  WriteDoubles(group.get(), "rewards", episode.rewards, {steps}, where);
  WriteBools(group.get(), "terminations", episode.terminations, where);
  WriteBools(group.get(), "truncations", episode.truncations, where);
  if (!episode.success.empty()) {
    H5Id infos = CreateGroup(group.get(), "infos", where);
    WriteBools(infos.get(), "success", episode.success, where + "infos/");
  }
}

// writes main_data.hdf5 at `path`; errors name `shown_path`, the file's final place
void WriteHdf5(const fs::path& path, const std::vector<Episode>& episodes,
               const std::string& shown_path) {
  H5Id file = CreateHdf5File(path.string());
  for (size_t i = 0; i < episodes.size(); ++i) {
    WriteEpisode(file.get(), static_cast<int>(i), episodes[i], shown_path + ": ");
  }
}

}  // namespace

void WriteDataset(const fs::path& dir, const DatasetInfo& info,
                  const std::vector<Episode>& episodes) {
  // "x/" names the folder x
  const fs::path target = dir.has_filename() ? dir : dir.parent_path();
  const fs::path hdf5_target = target / kDataFolder / kHdf5FileName;

  // validate everything before touching the disk
  if (target.empty()) throw Error("WriteDataset: empty dataset folder name");
  ValidateInfo(info, target.string());
  int64_t total_steps = 0;
  for (size_t i = 0; i < episodes.size(); ++i) {
    ValidateEpisode(episodes[i], info,
                    hdf5_target.string() + ": episode_" + std::to_string(i) + "/");
    total_steps += episodes[i].Steps();
  }

  // stage next to the target folder so the final rename stays on one file system
  const fs::path staged = TempSibling(target);
  const fs::path staged_data = staged / kDataFolder;
  try {
    fs::create_directories(staged_data);
    WriteHdf5(staged_data / kHdf5FileName, episodes, hdf5_target.string());
    const Metadata metadata{info, static_cast<int64_t>(episodes.size()), total_steps};
    const double size_mb = fs::file_size(staged_data / kHdf5FileName) / 1e6;
    WriteJsonFile(staged_data / kMetadataFileName, MetadataToJson(metadata, size_mb));
    ReplaceWith(staged_data, target / kDataFolder);
    fs::remove_all(staged);
  } catch (...) {
    // leave nothing behind, and report file-system failures as Error
    std::error_code ignored;
    fs::remove_all(staged, ignored);
    try {
      throw;
    } catch (const fs::filesystem_error& e) {
      throw Error(target.string() + ": cannot write dataset (" + e.what() + ")");
    }
  }
}

}  // namespace cfgail::data
