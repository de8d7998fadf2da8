// env: goal-conditioned environments with the Gymnasium-Robotics GoalEnv contract. GoalEnv is the
// interface every consumer uses; FetchEnv (fetch_env.h) implements the four Fetch tasks as presets
// of one MuJoCo model family. This module never includes LibTorch.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace cfgail::env {

// The dict observation of a GoalEnv, float64 like the reference.
struct GoalObservation {
  std::vector<double> observation;    // [obs_dim], layout documented by the task (fetch_env.h)
  std::vector<double> achieved_goal;  // [goal_dim]
  std::vector<double> desired_goal;   // [goal_dim]
};

struct StepResult {
  GoalObservation obs;
  double reward = 0.0;      // ComputeReward(obs.achieved_goal, obs.desired_goal)
  bool terminated = false;  // always false for the Fetch tasks
  bool truncated = false;   // true at the last step of an episode (max_episode_steps)
  bool is_success = false;  // ||achieved - desired|| < distance_threshold
};

class GoalEnv {
 public:
  virtual ~GoalEnv() = default;

  virtual const std::string& Name() const = 0;
  virtual int ObsDim() const = 0;
  virtual int GoalDim() const = 0;
  virtual int ActionDim() const = 0;
  virtual int MaxEpisodeSteps() const = 0;
  virtual double DistanceThreshold() const = 0;

  // Starts an episode; the same seed gives the same episode bit for bit.
  virtual GoalObservation Reset(uint64_t seed) = 0;
  // Clips `action` ([action_dim]) to [-1, 1], applies it and advances one env step.
  // Throws Error on a wrong dimension or a non-finite action.
  virtual StepResult Step(const std::vector<double>& action) = 0;
  // Pure and batched: achieved, desired [n, goal_dim] row-major -> reward [n], each -1 or 0.
  virtual void ComputeReward(const double* achieved, const double* desired, int n,
                             double* reward) const = 0;
};

// Sparse goal reward shared by every task: 0 when ||achieved - desired|| < threshold, else -1.
// achieved, desired [n, goal_dim]; reward [n].
void SparseGoalReward(const double* achieved, const double* desired, int n, int goal_dim,
                      double threshold, double* reward);
// ||achieved - desired|| for one goal pair of `goal_dim` values.
double GoalDistance(const double* achieved, const double* desired, int goal_dim);
// ||achieved - desired|| < threshold for one goal pair of `goal_dim` values.
bool GoalReached(const double* achieved, const double* desired, int goal_dim, double threshold);

// The task names MakeEnv accepts: FetchReach, FetchPush, FetchPickAndPlace, FetchSlide.
const std::vector<std::string>& EnvNames();
// The index of name in EnvNames(); throws Error listing them for an unknown name.
size_t EnvIndex(const std::string& name);
// Builds the named task; throws Error listing EnvNames() for an unknown name.
std::unique_ptr<GoalEnv> MakeEnv(const std::string& name);

}  // namespace cfgail::env
