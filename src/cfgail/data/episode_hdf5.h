// Internal to data: episodes as Minari's HDF5 groups. One group `episode_<i>` per episode with
// attributes id, total_steps and seed, the dict observation under `observations/`, the per-step
// arrays, and the optional `infos/success`.
#pragma once

#include <hdf5.h>

#include <string>
#include <vector>

#include "cfgail/data/episode.h"
#include "cfgail/data/hdf5_io.h"
#include "cfgail/data/minari_dataset.h"

namespace cfgail::data {

// The bytes of a whole main_data.hdf5 holding `episodes` (already validated) in `format`;
// `file_where` (the file's final path and ": ") prefixes errors.
std::string EncodeEpisodes(const std::vector<Episode>& episodes, Hdf5Format format,
                           const std::string& file_where);

// Reads group episode_<index> of `file`, shapes from its total_steps attribute and `info`'s
// dimensions, and validates it; `file_where` is the file's path and ": ".
Episode ReadEpisode(hid_t file, int index, const DatasetInfo& info, const std::string& file_where);

}  // namespace cfgail::data
