#include "cfgail/data/episode_check.h"

#include <cmath>
#include <vector>

#include "cfgail/core/error.h"

namespace cfgail::data {
namespace {

// throws unless `values` holds rows * cols entries
template <typename T>
void CheckSize(const std::vector<T>& values, size_t rows, size_t cols, const std::string& what) {
  if (values.size() != rows * cols) {
    throw Error(what + ": expected " + std::to_string(rows) + " x " + std::to_string(cols) +
                " values, got " + std::to_string(values.size()));
  }
}

// throws at the first NaN or infinity, naming its [row, col]
void CheckFinite(const std::vector<double>& values, size_t cols, const std::string& what) {
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw Error(what + ": non-finite value " + std::to_string(values[i]) + " at [" +
                  std::to_string(i / cols) + ", " + std::to_string(i % cols) + "]");
    }
  }
}

// throws unless `flags` holds `length` values, each 0 or 1
void CheckFlags(const std::vector<uint8_t>& flags, size_t length, const std::string& what) {
  CheckSize(flags, length, 1, what);
  for (size_t i = 0; i < flags.size(); ++i) {
    if (flags[i] > 1) {
      throw Error(what + ": expected bool 0 or 1, got " + std::to_string(flags[i]) + " at [" +
                  std::to_string(i) + "]");
    }
  }
}

}  // namespace

void ValidateEpisode(const Episode& episode, const DatasetInfo& info, const std::string& where) {
  const size_t steps = episode.rewards.size();
  // length and dimensions
  if (steps < 1 || steps > static_cast<size_t>(info.max_episode_steps)) {
    throw Error(where + "rewards: expected 1 to " + std::to_string(info.max_episode_steps) +
                " steps (max_episode_steps), got " + std::to_string(steps));
  }
  if (episode.obs_dim != info.obs_dim || episode.goal_dim != info.goal_dim ||
      episode.action_dim != info.action_dim) {
    throw Error(where + "(obs_dim, goal_dim, action_dim): expected (" +
                std::to_string(info.obs_dim) + ", " + std::to_string(info.goal_dim) + ", " +
                std::to_string(info.action_dim) + "), got (" + std::to_string(episode.obs_dim) +
                ", " + std::to_string(episode.goal_dim) + ", " +
                std::to_string(episode.action_dim) + ")");
  }

  // float arrays: sizes, then values
  struct Field {
    const char* name;
    const std::vector<double>& values;
    size_t rows;
    size_t cols;
  };
  const size_t goal_dim = info.goal_dim;
  const Field fields[] = {
      {"observations/observation", episode.observations, steps + 1, size_t(info.obs_dim)},
      {"observations/achieved_goal", episode.achieved_goals, steps + 1, goal_dim},
      {"observations/desired_goal", episode.desired_goals, steps + 1, goal_dim},
      {"actions", episode.actions, steps, size_t(info.action_dim)},
      {"rewards", episode.rewards, steps, 1}};
  for (const Field& field : fields) {
    CheckSize(field.values, field.rows, field.cols, where + field.name);
    CheckFinite(field.values, field.cols, where + field.name);
  }
  // actions in the Fetch action space [-1, 1]^4 (the recorder stores them clipped)
  for (size_t i = 0; i < episode.actions.size(); ++i) {
    if (std::abs(episode.actions[i]) > 1.0 + 1e-6) {
      throw Error(where + "actions: must be in [-1, 1], got " + std::to_string(episode.actions[i]) +
                  " at step " + std::to_string(i / info.action_dim));
    }
  }

  // flags
  CheckFlags(episode.terminations, steps, where + "terminations");
  CheckFlags(episode.truncations, steps, where + "truncations");
  if (!episode.success.empty()) CheckFlags(episode.success, steps + 1, where + "infos/success");
}

}  // namespace cfgail::data
