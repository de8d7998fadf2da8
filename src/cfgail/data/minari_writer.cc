// WriteDataset: validate everything, refuse a target cfgail may not replace, encode the HDF5 file
// in memory, write it and metadata.json (with the file's SHA-256) into a staged folder next to
// the target, then promote the staged data/ over the target's in one atomic exchange.
#include <filesystem>
#include <system_error>

#include "cfgail/core/error.h"
#include "cfgail/core/files.h"
#include "cfgail/core/json.h"
#include "cfgail/core/sha256.h"
#include "cfgail/data/episode_check.h"
#include "cfgail/data/episode_hdf5.h"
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
  CheckTaskDimensions(info, where);
}

// whether `data` holds a metadata.json that cfgail wrote (its other keys valid or not)
bool IsCfgailDataset(const fs::path& data) {
  try {
    return WrittenByCfgail(ReadJsonFile(data / kMetadataFileName));
  } catch (const Error&) {
    return false;
  }
}

// writes the staged data/ folder and promotes it to `target`/data (over an existing one only
// where `overwrite` allows: a data/ that appeared since the check is never replaced otherwise)
void StageAndPromote(const fs::path& staged, const fs::path& target, const std::string& bytes,
                     const Metadata& metadata, Overwrite overwrite) {
  const fs::path staged_data = staged / kDataFolder;
  fs::create_directories(staged_data);
  WriteFileAtomic(staged_data / kHdf5FileName, bytes);
  WriteJsonFile(staged_data / kMetadataFileName, MetadataToJson(metadata, bytes.size() / 1e6));
  fs::create_directories(target);
  ReplaceWith(
      staged_data, target / kDataFolder,
      overwrite == Overwrite::kOwnDataset ? IfTargetExists::kReplace : IfTargetExists::kRefuse);
}

}  // namespace

void CheckDatasetTarget(const fs::path& dir, Overwrite overwrite) {
  const fs::path target = dir.has_filename() ? dir : dir.parent_path();
  std::error_code error;
  const fs::file_status status = fs::symlink_status(target, error);
  if (error && error != std::errc::no_such_file_or_directory) {
    throw Error(target.string() + ": cannot write dataset (" + error.message() + ")");
  }
  if (!fs::exists(status)) return;
  if (!fs::is_directory(status)) {
    throw Error(target.string() + ": exists and is not a folder (expected a dataset folder)");
  }
  const fs::path data = target / kDataFolder;
  if (!fs::exists(fs::symlink_status(data, error))) return;
  if (!fs::is_directory(fs::symlink_status(data, error)) || !IsCfgailDataset(data)) {
    throw Error(data.string() + ": exists and is not a dataset written by cfgail; not replaced");
  }
  if (overwrite != Overwrite::kOwnDataset) {
    throw Error(data.string() + ": a dataset exists already; not replaced (--force replaces it)");
  }
}

void WriteDataset(const fs::path& dir, const DatasetInfo& info,
                  const std::vector<Episode>& episodes, Overwrite overwrite) {
  // "x/" names the folder x
  const fs::path target = dir.has_filename() ? dir : dir.parent_path();
  const fs::path hdf5_target = target / kDataFolder / kHdf5FileName;

  // validate everything before touching the disk
  if (target.empty()) throw Error("WriteDataset: empty dataset folder name");
  ValidateInfo(info, target.string());
  if (episodes.empty()) throw Error(target.string() + ": no episodes to write");
  int64_t total_steps = 0;
  for (size_t i = 0; i < episodes.size(); ++i) {
    ValidateEpisode(episodes[i], info,
                    hdf5_target.string() + ": episode_" + std::to_string(i) + "/");
    total_steps += episodes[i].Steps();
  }
  CheckDatasetTarget(target, overwrite);
  const std::string bytes =
      EncodeEpisodes(episodes, Hdf5Format::kChecksummed, hdf5_target.string() + ": ");
  const Metadata metadata{info, static_cast<int64_t>(episodes.size()), total_steps,
                          Sha256Hex(bytes), true};

  // stage next to the target folder so the final exchange stays on one file system (a dead
  // writer's staging goes as TempSibling names ours)
  std::error_code missing;
  const bool target_existed = fs::exists(target, missing);
  const fs::path staged = TempSibling(target);
  // on failure leave nothing behind (a target folder made here only while still empty); errors
  // name the files at their final place
  const auto clean_up = [&] {
    std::error_code ignored;
    fs::remove_all(staged, ignored);
    if (!target_existed) fs::remove(target, ignored);
  };
  try {
    StageAndPromote(staged, target, bytes, metadata, overwrite);
    fs::remove_all(staged);
  } catch (const fs::filesystem_error& e) {
    clean_up();
    throw Error(target.string() + ": cannot write dataset (" + e.code().message() + ")");
  } catch (const Error&) {
    clean_up();
    RethrowAt(staged, target);
  } catch (...) {
    clean_up();
    throw;
  }
}

}  // namespace cfgail::data
