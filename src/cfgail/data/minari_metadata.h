// Internal to data: metadata.json as Minari 0.5.3 writes it. observation_space, action_space and
// env_spec are JSON-encoded strings made the way Python's json.dumps makes them (", " and ": "
// separators, infinite Box bounds as -Infinity/Infinity), so Minari's deserialize_space and
// Gymnasium's EnvSpec.from_json accept them.
#pragma once

#include <cstdint>
#include <string>

#include "cfgail/core/json.h"
#include "cfgail/data/minari_dataset.h"

namespace cfgail::data {

inline constexpr const char* kMinariVersion = "0.5.3";
// <dir>/data/main_data.hdf5 and <dir>/data/metadata.json
inline constexpr const char* kDataFolder = "data";
inline constexpr const char* kHdf5FileName = "main_data.hdf5";
inline constexpr const char* kMetadataFileName = "metadata.json";

// What metadata.json holds beyond DatasetInfo: the totals the HDF5 file must agree with, and
// what cfgail adds to Minari's keys: `written_by` ("cfgail", marking a dataset cfgail may replace)
// and `main_data_sha256` (the HDF5 file's digest, checked before libhdf5 parses the file).
// Third-party datasets have neither: empty sha256, written_by_cfgail false.
struct Metadata {
  DatasetInfo info;
  int64_t total_episodes = 0;
  int64_t total_steps = 0;
  std::string main_data_sha256;
  bool written_by_cfgail = false;
};

// The content of metadata.json; `dataset_size_mb` is the HDF5 file size (Minari's dataset_size).
Json MetadataToJson(const Metadata& metadata, double dataset_size_mb);

// Parses and validates metadata.json's content; `where` (the file) prefixes every error.
Metadata MetadataFromJson(const Json& json, const std::string& where);

// Whether `json` (a metadata.json's content, valid or not) marks a dataset cfgail wrote.
bool WrittenByCfgail(const Json& json);

// For the project's tasks (FetchReach, FetchPush, FetchSlide, FetchPickAndPlace): throws Error
// unless `info`'s dimensions are the task's. Other env names pass unchecked.
void CheckTaskDimensions(const DatasetInfo& info, const std::string& where);

}  // namespace cfgail::data
