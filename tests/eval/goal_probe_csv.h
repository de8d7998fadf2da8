// The rows of an eval_goal_probe.csv (eval/eval_files.h) as the evaluation tests read them.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "cfgail/core/files.h"
#include "cfgail/eval/eval_files.h"

namespace cfgail::eval {

// Every row of the probe file at `path`; a wrong header or a row that is not five numbers is a
// test failure.
inline std::vector<GoalProbeRow> ReadGoalProbeCsv(const std::filesystem::path& path) {
  std::istringstream csv(ReadFile(path));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "demo,goal_episode,goal_shift,d_mean,d_end");
  std::vector<GoalProbeRow> rows;
  while (std::getline(csv, line)) {
    GoalProbeRow r;
    EXPECT_EQ(std::sscanf(line.c_str(), "%d,%d,%lf,%lf,%lf", &r.demo, &r.goal_episode,
                          &r.goal_shift, &r.d_mean, &r.d_end),
              5)
        << line;
    rows.push_back(r);
  }
  return rows;
}

}  // namespace cfgail::eval
