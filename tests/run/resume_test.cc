// Training never loses a run: a stopped and resumed run continues exactly where it stopped.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "cfgail/core/error.h"
#include "cfgail/core/files.h"
#include "cfgail/core/gzip.h"
#include "cfgail/core/json.h"
#include "cfgail/env/goal_env.h"
#include "cfgail/eval/eval_files.h"
#include "cfgail/eval/run_analysis.h"
#include "cfgail/run/build_commit.h"
#include "cfgail/run/run_files.h"
#include "cfgail/run/trainer.h"
#include "tests/eval/goal_probe_csv.h"
#include "tests/train/tiny_run.h"

namespace cfgail::train {
namespace {
using eval::EvaluateRun;
using eval::kProbeEndSteps;
using run::AppendRewardSamples;
using run::BuildCommit;
using run::MeanStd;
using run::Trainer;
namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) { return train::FreshDir("resume_test", name); }

// progress.csv without the wall-clock columns (wall_s, updates/s)
std::string DeterministicProgress(const fs::path& run) {
  std::istringstream in(ReadFile(run / "progress.csv"));
  std::string line, out;
  std::getline(in, line);
  std::vector<bool> keep;
  {
    std::istringstream header(line);
    std::string col;
    while (std::getline(header, col, ','))
      keep.push_back(col != "wall_s" && col != "time/updates_per_s");
  }
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::string cell;
    for (size_t c = 0; std::getline(cells, cell, ','); ++c) {
      if (keep[c]) out += cell + ",";
    }
    out += "\n";
  }
  return out;
}

class ResumeTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ResumeTest, StopAndResumeGivesTheSameRun) {
  const std::string method = GetParam();
  const fs::path straight = FreshDir(method + "_straight"), resumed = FreshDir(method + "_resumed");
  Trainer::Create(TinyConfig(method), straight)->Train(0, true);
  Trainer::Create(TinyConfig(method), resumed)->Train(2, true);
  {
    auto trainer = Trainer::Resume(resumed);
    EXPECT_EQ(trainer->EpochsDone(), 2);
    EXPECT_EQ(trainer->RecordResume("resume call"), "");  // the same BLAS core: no warning
    trainer->Train(0, true);
    EXPECT_EQ(trainer->EpochsDone(), 3);
  }
  const std::string a = DeterministicProgress(straight), b = DeterministicProgress(resumed);
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 3);
  EXPECT_EQ(a, b);
  // the same policy: identical evaluation on identical seeds
  EXPECT_EQ(EvaluateRun(straight, 3, 11)["success_rate"],
            EvaluateRun(resumed, 3, 11)["success_rate"]);
  EXPECT_TRUE(fs::exists(straight / "eval.json"));
  // D along every evaluation step, for the imitation methods: one row per step, each episode's
  // success as the evaluation counts it, D a probability, goal distances that agree with success
  const Json eval = EvaluateRun(straight, 3, 11, true);
  EXPECT_EQ(fs::exists(straight / "eval_rewards.csv"), method != "her");
  if (method != "her") {
    EXPECT_EQ(eval["rewards"], (straight / "eval_rewards.csv").string());
    std::istringstream csv(ReadFile(straight / "eval_rewards.csv"));
    std::string line;
    std::getline(csv, line);
    EXPECT_EQ(line, "episode,success,t,d,goal_distance,a0,a1,a2,a3");
    int rows = 0, successes = 0;
    while (std::getline(csv, line)) {
      int episode = 0, success = 0, t = 0;
      double d = 0, distance = 0, a[4] = {};
      ASSERT_EQ(std::sscanf(line.c_str(), "%d,%d,%d,%lf,%lf,%lf,%lf,%lf,%lf", &episode, &success,
                            &t, &d, &distance, &a[0], &a[1], &a[2], &a[3]),
                9)
          << line;
      EXPECT_EQ(episode, rows / 50);
      EXPECT_EQ(t, rows % 50);
      EXPECT_GT(d, 0.0);
      EXPECT_LT(d, 1.0);
      for (double ak : a) EXPECT_LE(std::abs(ak), 1.0) << line;
      if (t == 49) {
        EXPECT_EQ(success, distance < 0.05 ? 1 : 0) << line;
        successes += success;
      }
      ++rows;
    }
    EXPECT_EQ(rows, 3 * 50);
    EXPECT_DOUBLE_EQ(successes / 3.0, eval["success_rate"].get<double>());
  }
  // the goal probe: each demo with its own goal, then with each evaluation episode's goal, the
  // shift being the distance between the two goals, the own-goal row D along the demo itself
  EXPECT_EQ(fs::exists(straight / "eval_goal_probe.csv"), method != "her");
  if (method != "her") {
    EXPECT_EQ(eval["goal_probe"], (straight / "eval_goal_probe.csv").string());
    auto trainer = Trainer::Resume(straight);
    const std::vector<data::Episode> tests = trainer->TestEpisodes(3, 11);
    const std::vector<data::Episode>& demos = trainer->Demos();
    ASSERT_EQ(demos.size(), 2u);
    const std::vector<eval::GoalProbeRow> rows =
        eval::ReadGoalProbeCsv(straight / "eval_goal_probe.csv");
    double own_sum = 0, other_sum = 0;
    for (size_t i = 0; i < rows.size(); ++i) {
      const eval::GoalProbeRow& r = rows[i];
      const std::string row = "row " + std::to_string(i);
      ASSERT_EQ(r.demo, static_cast<int>(i) / 4);
      ASSERT_EQ(r.goal_episode, static_cast<int>(i) % 4 - 1);
      for (double p : {r.d_mean, r.d_end}) {
        EXPECT_GT(p, 0.0);
        EXPECT_LT(p, 1.0);
      }
      if (r.goal_episode < 0) {
        EXPECT_EQ(r.goal_shift, 0.0);
        const std::vector<float> along = trainer->EpisodeRewards(demos[r.demo]);
        EXPECT_NEAR(r.d_mean, MeanStd(along).first, 1e-5) << row;
        const std::vector<float> end(along.end() - kProbeEndSteps, along.end());
        EXPECT_NEAR(r.d_end, MeanStd(end).first, 1e-5) << row;
        EXPECT_NE(r.d_end, r.d_mean) << row;
        own_sum += r.d_mean;
      } else {
        const int gd = demos[r.demo].goal_dim;
        EXPECT_NEAR(r.goal_shift,
                    env::GoalDistance(tests[r.goal_episode].desired_goals.data(),
                                      demos[r.demo].desired_goals.data(), gd),
                    1e-5)
            << row;
        other_sum += r.d_mean;
      }
    }
    EXPECT_EQ(rows.size(), 2u * 4);
    EXPECT_NEAR(eval["d_demo_own_goal"].get<double>(), own_sum / 2, 1e-5);
    EXPECT_NEAR(eval["d_demo_other_goals"].get<double>(), other_sum / 6, 1e-5);
  }
  // run.json: the build's commit, and one record of the resume with the epoch it started at
  const Json run = ReadJsonFile(resumed / "run.json");
  EXPECT_EQ(run["commit"], BuildCommit());
  ASSERT_EQ(run["resumes"].size(), 1u);
  EXPECT_EQ(run["resumes"][0]["from_epoch"], 2);
  EXPECT_EQ(run["resumes"][0]["command"], "resume call");
  EXPECT_FALSE(run["blas_core"].get<std::string>().empty());
  EXPECT_EQ(run["resumes"][0]["blas_core"], run["blas_core"]);
  EXPECT_NE(std::string(BuildCommit()), "");
  if (method != "her") {
    EXPECT_TRUE(fs::exists(straight / "demos" / "data" / "main_data.hdf5"));
    // D's samples of every epoch once, the same whether or not the run was resumed
    const auto samples = [](const fs::path& run) {
      const fs::path path = run / "rewards" / "samples.csv.gz";
      return Gunzip(ReadFile(path), path.string());
    };
    const std::string text = samples(straight);
    EXPECT_EQ(text, samples(resumed));
    std::istringstream lines(text);
    std::string line;
    std::getline(lines, line);
    EXPECT_EQ(line, "epoch,source,d");
    std::map<int, int> rows_per_epoch;
    while (std::getline(lines, line)) ++rows_per_epoch[std::stoi(line)];
    const int per_epoch = (method.rfind("cf-goalgail", 0) == 0 ? 3 : 2) * 16;  // 16 a side
    EXPECT_EQ(rows_per_epoch, (std::map<int, int>{{1, per_epoch}, {2, per_epoch}, {3, per_epoch}}));
    EXPECT_TRUE(fs::exists(straight / "rewards" / "trajectories_epoch_3.csv"));
  }
}

// A run begun by an older binary (one rewards/epoch_<k>.csv per epoch) and continued by this one
// keeps its earlier epochs' samples, packed into samples.csv.gz ahead of the new ones.
TEST(RewardSamplesTest, OlderPerEpochFilesComeFirst) {
  const fs::path rewards = FreshDir("older_samples") / "rewards";
  fs::create_directories(rewards);
  WriteFileAtomic(rewards / "epoch_1.csv", "source,d\nexpert,0.5\npolicy,0.25\n");
  WriteFileAtomic(rewards / "epoch_2.csv", "source,d\nexpert,0.75\n");
  RewardSamples third;
  third.expert = {0.125f};
  AppendRewardSamples(rewards / "samples.csv.gz", 3, third);
  const auto text = [&] { return Gunzip(ReadFile(rewards / "samples.csv.gz"), "samples.csv.gz"); };
  EXPECT_EQ(text(), "epoch,source,d\n1,expert,0.5\n1,policy,0.25\n2,expert,0.75\n3,expert,0.125\n");
  // epoch 3 again (a resume after a kill): its rows replaced, the earlier ones kept
  third.expert = {0.0625f};
  AppendRewardSamples(rewards / "samples.csv.gz", 3, third);
  EXPECT_EQ(text(),
            "epoch,source,d\n1,expert,0.5\n1,policy,0.25\n2,expert,0.75\n3,expert,0.0625\n");
}

// A resume on another OpenBLAS core than the run last trained on says so (its floats differ), once:
// the resume records the new core; runs from before run.json named a core resume silently.
TEST(ResumeBlasCoreTest, AnotherCoreIsWarnedOfOnce) {
  const fs::path dir = FreshDir("blas_core");
  Trainer::Create(TinyConfig("her"), dir)->Train(1, true);
  Json run = ReadJsonFile(dir / "run.json");
  const std::string core = run["blas_core"];
  run["blas_core"] = "OtherCore";
  WriteJsonFile(dir / "run.json", run);
  const std::string warning = Trainer::Resume(dir)->RecordResume("on another core");
  EXPECT_NE(warning.find("trained on OpenBLAS core OtherCore, this process uses " + core),
            std::string::npos)
      << warning;
  EXPECT_NE(warning.find("OPENBLAS_CORETYPE=OtherCore"), std::string::npos) << warning;
  EXPECT_EQ(ReadJsonFile(dir / "run.json")["resumes"][0]["blas_core"], core);
  EXPECT_EQ(Trainer::Resume(dir)->RecordResume("on this core again"), "");
  // a run.json without cores (an older run; its run id kept, as the checkpoint names it)
  WriteJsonFile(dir / "run.json",
                Json{{"run_id", run["run_id"]}, {"commit", "old"}, {"command", "old"}});
  EXPECT_EQ(Trainer::Resume(dir)->RecordResume("old run"), "");
}

// A run written before file formats had versions (config.json with top-level cf_sigma, run.json
// without run id and core, state.json without scm_pretrained and run id) resumes and is then
// written at the current formats.
TEST(ResumeFormatTest, ARunOfFormatZeroResumes) {
  const fs::path dir = FreshDir("format_zero");
  Trainer::Create(TinyConfig("cf-goalgail"), dir)->Train(1, true);
  Json config = ReadJsonFile(dir / "config.json");
  EXPECT_EQ(config["format_version"], 1);
  config.erase("format_version");
  config["cf_sigma"] = config["scm"]["cf_sigma"];
  config["scm"].erase("cf_sigma");
  WriteJsonFile(dir / "config.json", config);
  Json run = ReadJsonFile(dir / "run.json");
  for (const char* key : {"format_version", "run_id", "blas_core"}) run.erase(key);
  WriteJsonFile(dir / "run.json", run);
  Json state = ReadJsonFile(dir / "checkpoint" / "state.json");
  EXPECT_EQ(state["format_version"], 1);
  for (const char* key : {"format_version", "run_id", "scm_pretrained"}) state.erase(key);
  WriteJsonFile(dir / "checkpoint" / "state.json", state);
  auto resumed = Trainer::Resume(dir, 3);  // an epoch budget: config.json written again
  EXPECT_EQ(resumed->RecordResume("format zero"), "");
  resumed->Train(1, true);
  EXPECT_EQ(resumed->EpochsDone(), 2);
  resumed.reset();
  EXPECT_EQ(ReadJsonFile(dir / "config.json")["format_version"], 1);
  EXPECT_FALSE(ReadJsonFile(dir / "config.json").contains("cf_sigma"));
  const Json run_now = ReadJsonFile(dir / "run.json");
  EXPECT_EQ(run_now["format_version"], 1);
  EXPECT_EQ(run_now["run_id"], "");
  EXPECT_EQ(ReadJsonFile(dir / "checkpoint" / "state.json")["format_version"], 1);
  // a format newer than this build's is refused before anything is read
  state = ReadJsonFile(dir / "checkpoint" / "state.json");
  state["format_version"] = 7;
  WriteJsonFile(dir / "checkpoint" / "state.json", state);
  try {
    Trainer::Resume(dir);
    FAIL() << "a state.json of format 7 resumed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("state.json format 7 is newer than this cfgail reads (1)"),
              std::string::npos)
        << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, ResumeTest,
                         ::testing::Values("her", "goalgail", "cf-goalgail",
                                           "cf-goalgail+motivator"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& ch : n) {
                             if (ch == '-' || ch == '+') ch = '_';
                           }
                           return n;
                         });

TEST(RunDirTest, BadRunDirsAreClearErrors) {
  const fs::path dir = FreshDir("bad");
  fs::create_directories(dir);
  EXPECT_THROW(Trainer::Resume(dir), Error);  // not a run
  Trainer::Create(TinyConfig("her"), dir / "run");
  EXPECT_THROW(Trainer::Create(TinyConfig("her"), dir / "run"), Error);  // already a run
  // a corrupt checkpoint is an error, not a crash
  WriteFileAtomic(dir / "run" / "checkpoint" / "buffer.bin", "garbage");
  EXPECT_THROW(Trainer::Resume(dir / "run"), Error);
}

}  // namespace
}  // namespace cfgail::train
