// Internal to data: the checks an episode passes before it is written and after it is read.
#pragma once

#include <string>

#include "cfgail/data/episode.h"
#include "cfgail/data/minari_dataset.h"

namespace cfgail::data {

// Checks `episode` against the dataset's dimensions: T = Steps() in [1, max_episode_steps], every
// array of the size its T and dimensions give (success empty or [T+1]), all values finite.
// `where` prefixes errors, e.g. "d/data/main_data.hdf5: episode_3/"; fields carry their HDF5 names.
void ValidateEpisode(const Episode& episode, const DatasetInfo& info, const std::string& where);

}  // namespace cfgail::data
