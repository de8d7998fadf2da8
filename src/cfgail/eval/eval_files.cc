#include "cfgail/eval/eval_files.h"

#include <iomanip>
#include <sstream>

#include "cfgail/core/files.h"
#include "cfgail/env/goal_env.h"

namespace cfgail::eval {

void WriteEvalRewards(const std::filesystem::path& path, const std::vector<data::Episode>& episodes,
                      const std::vector<std::vector<float>>& rewards) {
  std::ostringstream out;
  out << std::setprecision(6) << "episode,success,t,d,goal_distance";
  const int ad = episodes.empty() ? 0 : episodes[0].action_dim;
  for (int k = 0; k < ad; ++k) out << ",a" << k;
  out << "\n";
  for (size_t i = 0; i < episodes.size(); ++i) {
    const data::Episode& e = episodes[i];
    const int gd = e.goal_dim;
    for (int t = 0; t < e.Steps(); ++t) {
      out << i << "," << (e.FinalSuccess() ? 1 : 0) << "," << t << "," << rewards[i].at(t) << ","
          << env::GoalDistance(&e.achieved_goals[(t + 1) * gd], &e.desired_goals[t * gd], gd);
      for (int k = 0; k < ad; ++k) out << "," << e.actions[t * ad + k];
      out << "\n";
    }
  }
  WriteFileAtomic(path, out.str());
}

data::Episode WithDesiredGoal(const data::Episode& episode, const double* goal) {
  data::Episode moved = episode;
  const int gd = episode.goal_dim;
  for (size_t i = 0; i < moved.desired_goals.size(); ++i) moved.desired_goals[i] = goal[i % gd];
  return moved;
}

void WriteGoalProbe(const std::filesystem::path& path, const std::vector<GoalProbeRow>& rows) {
  std::ostringstream out;
  out << std::setprecision(6) << "demo,goal_episode,goal_shift,d_mean,d_end\n";
  for (const GoalProbeRow& r : rows) {
    out << r.demo << "," << r.goal_episode << "," << r.goal_shift << "," << r.d_mean << ","
        << r.d_end << "\n";
  }
  WriteFileAtomic(path, out.str());
}

}  // namespace cfgail::eval
