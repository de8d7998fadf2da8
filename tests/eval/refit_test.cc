// A refit of D on a finished run's frozen buffers: D alone is retrained with the changed config,
// the goal probe of the new D is written beside refit.json, the run itself stays as it was, and
// the same seed gives the same refit.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>

#include "cfgail/core/error.h"
#include "cfgail/core/files.h"
#include "cfgail/core/json.h"
#include "cfgail/eval/run_analysis.h"
#include "cfgail/run/trainer.h"
#include "tests/eval/goal_probe_csv.h"
#include "tests/train/tiny_run.h"

namespace cfgail::train {
namespace {
using eval::EvaluateRun;
using eval::RefitOptions;
using eval::RefitRun;
using run::Trainer;
namespace fs = std::filesystem;

// the checkpoint's files and every file at the run's top level, path -> bytes
std::map<std::string, std::string> Snapshot(const fs::path& run) {
  std::map<std::string, std::string> files;
  for (const fs::path& dir : {run, run / "checkpoint"}) {
    for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
      if (e.is_regular_file()) files[e.path().string()] = ReadFile(e.path());
    }
  }
  return files;
}

// expects an Error whose message contains `needle`
template <typename F>
void ExpectError(F call, const std::string& needle) {
  try {
    call();
    ADD_FAILURE() << "no error; expected one naming '" << needle << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

class RefitTest : public ::testing::TestWithParam<std::string> {};

TEST_P(RefitTest, RefitsDAloneAndLeavesTheRunAsItWas) {
  const std::string method = GetParam();
  const fs::path run = FreshDir("refit_test", method),
                 out = FreshDir("refit_test", method + "_out");
  Trainer::Create(TinyConfig(method), run)->Train(0, true);
  const auto before = Snapshot(run);

  RefitOptions options;
  options.cycles = 3;
  options.overrides = {"discriminator.relabel_p=0", "discriminator.updates_per_cycle=4"};
  options.episodes = 3;
  options.episode_seed = 11;
  options.seed = 5;
  const Json r = RefitRun(run, out / "a", options);
  EXPECT_EQ(Snapshot(run), before);  // nothing of the run written, eval.json included
  EXPECT_FALSE(fs::exists(run / "eval.json"));

  // refit.json: the changed D config, the rest of D's config the run's, the last cycle's metrics
  const Json saved = ReadJsonFile(out / "a" / "refit.json");
  EXPECT_EQ(saved, r);
  EXPECT_EQ(r["method"], method);
  EXPECT_EQ(r["epoch"], 3);
  EXPECT_EQ(r["cycles"], 3);
  EXPECT_EQ(r["discriminator"]["relabel_p"], 0.0);
  EXPECT_EQ(r["discriminator"]["updates_per_cycle"], 4);
  EXPECT_EQ(r["discriminator"]["batch_size"], TinyConfig(method).discriminator.batch_size);
  const double accuracy = r["last_cycle"]["gail/accuracy"].get<double>();
  EXPECT_GE(accuracy, 0.0);
  EXPECT_LE(accuracy, 1.0);
  EXPECT_GT(r["last_cycle"]["gail/loss"].get<double>(), 0.0);

  // the probe: 2 demos x (own goal + 3 episodes' goals), its means those of the file
  EXPECT_EQ(r["goal_probe"], (out / "a" / "eval_goal_probe.csv").string());
  const std::vector<eval::GoalProbeRow> rows =
      eval::ReadGoalProbeCsv(out / "a" / "eval_goal_probe.csv");
  double own = 0.0;
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].goal_episode, static_cast<int>(i) % 4 - 1);
    if (rows[i].goal_episode < 0) own += rows[i].d_mean / 2;
  }
  EXPECT_EQ(rows.size(), 2u * 4);
  EXPECT_NEAR(r["d_demo_own_goal"].get<double>(), own, 1e-5);

  // the refitted D is a new one: the run's own D scores the demos otherwise
  const Json eval = EvaluateRun(run, 3, 11, true);
  EXPECT_NE(eval["d_demo_own_goal"].get<double>(), r["d_demo_own_goal"].get<double>());

  // the same seed gives the same refit; another seed, or D's default relabelling, another one
  const Json again = RefitRun(run, out / "b", options);
  EXPECT_EQ(ReadFile(out / "a" / "eval_goal_probe.csv"),
            ReadFile(out / "b" / "eval_goal_probe.csv"));
  EXPECT_EQ(again["last_cycle"], r["last_cycle"]);
  RefitOptions other_seed = options;
  other_seed.seed = 6;
  EXPECT_NE(RefitRun(run, out / "c", other_seed)["d_demo_own_goal"], r["d_demo_own_goal"]);
  RefitOptions relabelled = options;
  relabelled.overrides = {"discriminator.updates_per_cycle=4"};
  const Json d = RefitRun(run, out / "d", relabelled);
  EXPECT_EQ(d["discriminator"]["relabel_p"], 0.8);
  EXPECT_NE(d["d_demo_own_goal"], r["d_demo_own_goal"]);
  // goal-mismatched expert negatives enter D's update
  EXPECT_EQ(r["discriminator"]["mismatch_p"], 0.0);
  RefitOptions mismatched = options;
  mismatched.overrides.push_back("discriminator.mismatch_p=0.5");
  const Json e = RefitRun(run, out / "e", mismatched);
  EXPECT_EQ(e["discriminator"]["mismatch_p"], 0.5);
  EXPECT_NE(e["last_cycle"]["gail/loss"], r["last_cycle"]["gail/loss"]);
  EXPECT_NE(e["d_demo_other_goals"], r["d_demo_other_goals"]);
}

INSTANTIATE_TEST_SUITE_P(Methods, RefitTest, ::testing::Values("goalgail", "cf-goalgail"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& ch : n) ch = ch == '-' ? '_' : ch;
                           return n;
                         });

TEST(RefitErrorsTest, BadRefitsAreClearErrors) {
  const fs::path run = FreshDir("refit_test", "errors"), her = FreshDir("refit_test", "her");
  const fs::path out = FreshDir("refit_test", "errors_out");
  Trainer::Create(TinyConfig("goalgail"), run)->Train(1, true);
  RefitOptions options;
  options.cycles = 1;
  options.episodes = 1;
  auto refit = [&](RefitOptions o, const fs::path& dir = {}) {
    return [o, dir, &run, &out] { RefitRun(dir.empty() ? run : dir, out, o); };
  };
  RefitOptions o = options;
  o.overrides = {"cf_sigma=0.1"};
  ExpectError(refit(o), "discriminator.<key> only, got 'cf_sigma=0.1'");
  o.overrides = {"discriminator.relabel_p=2"};
  ExpectError(refit(o), "relabel_p' must be in [0, 1], got 2");
  o.overrides = {"discriminator.no_such_key=1"};
  ExpectError(refit(o), "no_such_key");
  o = options;
  o.cycles = 0;
  ExpectError(refit(o), "cycles must be positive, got 0");
  o = options;
  o.episodes = 0;
  ExpectError(refit(o), "--episodes must be positive, got 0");
  ExpectError([&] { RefitRun(run, run, options); }, "must not be the run directory");
  ExpectError(refit(options, out / "none"), "not a cfgail run");
  Trainer::Create(TinyConfig("her"), her)->Train(1, true);
  ExpectError(refit(options, her), "her has no discriminator");
  EXPECT_FALSE(fs::exists(out));  // no failed refit leaves an output folder
}

}  // namespace
}  // namespace cfgail::train
