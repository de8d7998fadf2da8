// ReadDataset: metadata.json first (dimensions, env, totals, checksum), then main_data.hdf5 read
// into memory once, its checksum verified (cfgail's datasets) or a crash-contained validation
// pass run over it (third-party datasets) before libhdf5 parses it here, then every episode
// checked against the metadata, then the totals.
#include <chrono>
#include <filesystem>

#include "cfgail/core/error.h"
#include "cfgail/core/files.h"
#include "cfgail/core/json.h"
#include "cfgail/core/sha256.h"
#include "cfgail/data/episode_hdf5.h"
#include "cfgail/data/hdf5_io.h"
#include "cfgail/data/hdf5_validation.h"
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

// metadata.json, validated, on the env the caller expects
Metadata ReadMetadata(const fs::path& path, const std::string& expected_env) {
  const Metadata metadata = MetadataFromJson(ReadJsonFile(path), path.string());
  const DatasetInfo& info = metadata.info;
  if (!expected_env.empty() && EnvNameFromSpecId(expected_env) != info.env_name) {
    throw Error(path.string() + ": dataset recorded on '" + EnvSpecId(info.env_name) +
                "', expected env '" + expected_env + "'");
  }
  CheckTaskDimensions(info, path.string());
  if (metadata.total_episodes == 0) {
    throw Error(path.string() + ": the dataset has no episodes (total_episodes 0)");
  }
  return metadata;
}

// every episode of the file `bytes`, then the totals against the metadata
std::vector<Episode> ReadEpisodes(const std::string& bytes, const Metadata& metadata,
                                  const fs::path& hdf5_path, const fs::path& metadata_path) {
  const H5Id file = OpenHdf5Image(bytes, hdf5_path.string());
  const std::string file_where = hdf5_path.string() + ": ";
  std::vector<Episode> episodes;
  int64_t total_steps = 0;
  for (int64_t i = 0; i < metadata.total_episodes; ++i) {
    episodes.push_back(ReadEpisode(file.get(), static_cast<int>(i), metadata.info, file_where));
    total_steps += episodes.back().Steps();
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
  return episodes;
}

// a generous bound on reading time: 10 s, and 1 s more per 10 MB
std::chrono::milliseconds ValidationTimeout(size_t bytes) {
  return std::chrono::milliseconds(10000 + bytes / 10000);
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
  const Metadata metadata = ReadMetadata(metadata_path, expected_env);

  // the bytes, trusted by their checksum or by a contained validation pass
  const std::string bytes = ReadFile(hdf5_path);
  if (!metadata.main_data_sha256.empty()) {
    const std::string actual = Sha256Hex(bytes);
    if (actual != metadata.main_data_sha256) {
      throw Error(hdf5_path.string() + ": damaged (sha256 " + actual + ", but " +
                  metadata_path.string() + " records " + metadata.main_data_sha256 + ")");
    }
  } else {
    ValidateInChild(
        hdf5_path.string(), [&] { ReadEpisodes(bytes, metadata, hdf5_path, metadata_path); },
        ValidationTimeout(bytes.size()));
  }
  return Dataset{metadata.info, ReadEpisodes(bytes, metadata, hdf5_path, metadata_path)};
}

}  // namespace cfgail::data
