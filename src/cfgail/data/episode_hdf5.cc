#include "cfgail/data/episode_hdf5.h"

#include "cfgail/core/error.h"
#include "cfgail/data/episode_check.h"

namespace cfgail::data {
namespace {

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

}  // namespace

std::string EncodeEpisodes(const std::vector<Episode>& episodes, Hdf5Format format,
                           const std::string& where) {
  H5Id file = CreateHdf5Image(format);
  for (size_t i = 0; i < episodes.size(); ++i) {
    WriteEpisode(file.get(), static_cast<int>(i), episodes[i], where);
  }
  std::string bytes = Hdf5ImageBytes(file.get(), where);
  file.Close(where);
  return bytes;
}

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
  if (HasLink(group.get(), "infos", where)) {
    H5Id infos = OpenGroup(group.get(), "infos", where);
    if (HasLink(infos.get(), "success", where + "infos/")) {
      episode.success = ReadBools(infos.get(), "success", steps + 1, where + "infos/");
    }
  }
  ValidateEpisode(episode, info, where);
  return episode;
}

}  // namespace cfgail::data
