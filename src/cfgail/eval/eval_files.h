// eval: the files an evaluation writes into a run (or a refit's) directory: D along the
// evaluation episodes and the goal-sensitivity probe of D.
#pragma once

#include <filesystem>
#include <vector>

#include "cfgail/data/episode.h"

namespace cfgail::eval {

// eval_rewards.csv: one row per step of each evaluation episode: episode, success (of the
// episode's final observation), t, d = D(s_t, g, a_t), goal_distance = |achieved_{t+1} - g| and
// the action a_t as a0, a1, ... . rewards[i] [T] is D along episodes[i].
void WriteEvalRewards(const std::filesystem::path& path, const std::vector<data::Episode>& episodes,
                      const std::vector<std::vector<float>>& rewards);

// One row of the goal-sensitivity probe of D: D along a demonstration with a goal g' in place of
// its own desired goal g.
struct GoalProbeRow {
  int demo = 0;
  int goal_episode = -1;    // the evaluation episode whose goal is g'; -1: the demo's own goal
  double goal_shift = 0.0;  // |g' - g|
  double d_mean = 0.0;      // mean over the demo's steps of D(s_t, g', a_t)
  double d_end = 0.0;       // the same over its last kProbeEndSteps steps (object at g)
};
constexpr int kProbeEndSteps = 10;

// A copy of `episode` whose desired goal is `goal` [goal_dim] at every observation.
data::Episode WithDesiredGoal(const data::Episode& episode, const double* goal);

// eval_goal_probe.csv: demo, goal_episode, goal_shift, d_mean, d_end, one row per GoalProbeRow.
void WriteGoalProbe(const std::filesystem::path& path, const std::vector<GoalProbeRow>& rows);

}  // namespace cfgail::eval
