// Shared by the data tests: synthetic episodes, fresh folders, and in-place edits of a written
// main_data.hdf5 through the HDF5 C API (its checksum in metadata.json updated to match).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "cfgail/core/error.h"
#include "cfgail/core/json.h"
#include "cfgail/core/sha256.h"
#include "cfgail/data/hdf5_io.h"
#include "cfgail/data/minari_dataset.h"
#include "tests/test_fixtures.h"

namespace cfgail::data {

namespace fs = std::filesystem;

// an empty folder under the system temp folder
inline fs::path FreshDir(const std::string& name) {
  return FreshTempDir("cfgail_data_test_" + name);
}

inline DatasetInfo MakeInfo(int obs_dim, const std::string& env_name = "FetchPush") {
  DatasetInfo info;
  info.dataset_id = "fetch/push/test-v0";
  info.env_name = env_name;
  info.algorithm_name = "scripted";
  info.author = "cfgail tests";
  info.obs_dim = obs_dim;
  return info;
}

// a deterministic episode of `steps` steps whose values depend on `seed`
inline Episode MakeEpisode(int obs_dim, int steps, uint64_t seed) {
  Episode episode;
  episode.obs_dim = obs_dim;
  episode.seed = seed;
  const auto value = [seed](int i, int j) { return std::sin(0.1 * i + 0.7 * j + double(seed)); };
  for (int t = 0; t <= steps; ++t) {
    for (int j = 0; j < obs_dim; ++j) episode.observations.push_back(value(t, j));
    for (int j = 0; j < 3; ++j) episode.achieved_goals.push_back(value(t, j + 100));
    for (int j = 0; j < 3; ++j) episode.desired_goals.push_back(value(0, j + 200));
    episode.success.push_back(t > steps / 2 ? 1 : 0);
  }
  for (int t = 0; t < steps; ++t) {
    for (int j = 0; j < 4; ++j) episode.actions.push_back(value(t, j + 300));
    episode.rewards.push_back(t + 1 > steps / 2 ? 0.0 : -1.0);
    episode.terminations.push_back(0);
    episode.truncations.push_back(t == steps - 1 ? 1 : 0);
  }
  return episode;
}

// three episodes of 50, 37 and 50 steps
inline std::vector<Episode> MakeEpisodes(int obs_dim) {
  return {MakeEpisode(obs_dim, 50, 11), MakeEpisode(obs_dim, 37, 12), MakeEpisode(obs_dim, 50, 13)};
}

inline fs::path Hdf5Path(const fs::path& dir) { return dir / "data" / "main_data.hdf5"; }
inline fs::path MetadataPath(const fs::path& dir) { return dir / "data" / "metadata.json"; }

// rewrites one key of metadata.json (a null `value` removes it)
inline void EditMetadata(const fs::path& dir, const std::string& key, const Json& value) {
  Json metadata = ReadJsonFile(MetadataPath(dir));
  if (value.is_null()) {
    metadata.erase(key);
  } else {
    metadata[key] = value;
  }
  WriteJsonFile(MetadataPath(dir), metadata);
}

// records main_data.hdf5's present digest in metadata.json, so that the reader gets past the
// checksum to the content an edit made
inline void RecordChecksum(const fs::path& dir) {
  EditMetadata(dir, "main_data_sha256", Sha256HexOfFile(Hdf5Path(dir)));
}

// opens the dataset's main_data.hdf5 for writing, hands the file id to `edit`, closes the file
// and records its new checksum
inline void EditHdf5(const fs::path& dir, const std::function<void(hid_t)>& edit) {
  SilenceHdf5Errors();
  H5Id file(H5Fopen(Hdf5Path(dir).c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
  ASSERT_GE(file.get(), 0);
  edit(file.get());
  file.Close(Hdf5Path(dir).string());
  RecordChecksum(dir);
}

// replaces the float dataset at `path` (e.g. "episode_0/actions") by `values` of `shape`
inline void ReplaceDoubles(hid_t file, const std::string& path, const std::vector<double>& values,
                           const std::vector<hsize_t>& shape) {
  const fs::path link(path);
  ASSERT_GE(H5Ldelete(file, path.c_str(), H5P_DEFAULT), 0);
  const H5Id parent(H5Gopen2(file, link.parent_path().c_str(), H5P_DEFAULT), H5Gclose);
  WriteDoubles(parent.get(), link.filename().string(), values, shape, path);
}

}  // namespace cfgail::data
