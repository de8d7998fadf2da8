// data: episodes and demonstration datasets in the Minari HDF5 layout (minari_dataset.h).
// Includes neither MuJoCo nor LibTorch.
#pragma once

#include <cstdint>
#include <vector>

namespace cfgail::data {

// One recorded episode of T steps, arrays row-major, float64 as in the environment.
struct Episode {
  int obs_dim = 0;
  int goal_dim = 3;
  int action_dim = 4;
  uint64_t seed = 0;                   // the env.Reset seed that started it
  std::vector<double> observations;    // [(T+1) * obs_dim]
  std::vector<double> achieved_goals;  // [(T+1) * goal_dim]
  std::vector<double> desired_goals;   // [(T+1) * goal_dim]
  std::vector<double> actions;         // [T * action_dim]
  std::vector<double> rewards;         // [T]
  std::vector<uint8_t> terminations;   // [T]
  std::vector<uint8_t> truncations;    // [T]
  std::vector<uint8_t> success;        // [T+1], is_success of each observation

  int Steps() const { return static_cast<int>(rewards.size()); }
  // is_success at the final observation; without success flags (a dataset recorded without its
  // infos, e.g. by Minari's DataCollector) the last step's sparse Fetch reward, 0 at the goal
  bool FinalSuccess() const {
    return success.empty() ? !rewards.empty() && rewards.back() == 0.0 : success.back() != 0;
  }
};

}  // namespace cfgail::data
