#include "cfgail/env/goal_env.h"

#include <algorithm>
#include <cmath>

#include "cfgail/core/error.h"
#include "cfgail/env/fetch_env.h"

namespace cfgail::env {

double GoalDistance(const double* achieved, const double* desired, int goal_dim) {
  double sum = 0.0;
  for (int k = 0; k < goal_dim; ++k) {
    const double diff = achieved[k] - desired[k];
    sum += diff * diff;
  }
  return std::sqrt(sum);
}

void SparseGoalReward(const double* achieved, const double* desired, int n, int goal_dim,
                      double threshold, double* reward) {
  // -(d > threshold), as the reference's float32 sparse reward; a nan distance is a failure, as
  // GoalReached says
  for (int i = 0; i < n; ++i) {
    const double d = GoalDistance(achieved + i * goal_dim, desired + i * goal_dim, goal_dim);
    reward[i] = d <= threshold ? 0.0 : -1.0;
  }
}

bool GoalReached(const double* achieved, const double* desired, int goal_dim, double threshold) {
  return GoalDistance(achieved, desired, goal_dim) < threshold;
}

const std::vector<std::string>& EnvNames() {
  static const std::vector<std::string> kNames = {"FetchReach", "FetchPush", "FetchPickAndPlace",
                                                  "FetchSlide"};
  return kNames;
}

size_t EnvIndex(const std::string& name) {
  const std::vector<std::string>& names = EnvNames();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it != names.end()) return static_cast<size_t>(it - names.begin());
  std::string valid;
  for (const std::string& n : names) valid += (valid.empty() ? "" : ", ") + n;
  throw Error("unknown env name '" + name + "'; valid names: " + valid);
}

std::unique_ptr<GoalEnv> MakeEnv(const std::string& name) {
  return std::make_unique<FetchEnv>(FetchTaskByName(name));
}

}  // namespace cfgail::env
