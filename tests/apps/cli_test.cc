// Smoke runs of every subcommand, and bad input: a clear message naming the input, a non-zero
// exit, and no partial output.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cfgail/core/json.h"
#include "cfgail/env/goal_env.h"
#include "cfgail/train/config.h"
#include "cfgail/train/memory_estimate.h"
#include "tests/apps/run_cli.h"

namespace cfgail {
namespace {
namespace fs = std::filesystem;

fs::path Fresh(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cfgail_cli_test_" + name);
  fs::remove_all(dir);
  return dir;
}

void ExpectFailure(const std::string& args, const std::string& mention) {
  const Result r = RunCli(args);
  EXPECT_NE(r.exit_code, 0) << args;
  EXPECT_NE(r.output.find(mention), std::string::npos) << args << "\n" << r.output;
}

TEST(CliTest, HelpListsEverySubcommand) {
  const Result r = RunCli("--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* sub : {"demos", "inspect", "train", "eval", "refit-d", "bench", "render"}) {
    EXPECT_NE(r.output.find(sub), std::string::npos) << sub;
    EXPECT_EQ(RunCli(std::string(sub) + " --help").exit_code, 0) << sub;
  }
}

TEST(CliTest, DemosThenInspect) {
  const fs::path out = Fresh("demos");
  const Result r =
      RunCli("demos --env FetchReach --episodes 3 --seed 4 --out " + out.string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string json_line = r.output.substr(r.output.rfind('{'));
  const Json summary = Json::parse(json_line);
  EXPECT_EQ(summary["episodes"], 3);
  EXPECT_EQ(summary["steps"], 150);
  EXPECT_DOUBLE_EQ(summary["success_rate"].get<double>(), 1.0);
  const Result inspect = RunCli("inspect " + out.string() + " --json");
  ASSERT_EQ(inspect.exit_code, 0) << inspect.output;
  EXPECT_EQ(Json::parse(inspect.output)["env"], "FetchReach");
  ExpectFailure("inspect " + out.string() + " --env FetchPush", "FetchPush");
}

TEST(CliTest, BadInputIsAClearError) {
  // each failing call leaves no output behind (paths made once: Fresh() empties them)
  const fs::path jump = Fresh("jump"), neg = Fresh("neg"), ppo = Fresh("ppo");
  ExpectFailure("demos --env FetchJump --episodes 2 --out " + jump.string(), "FetchJump");
  EXPECT_FALSE(fs::exists(jump));
  ExpectFailure("demos --env FetchReach --episodes -2 --out " + neg.string(), "episodes");
  EXPECT_FALSE(fs::exists(neg));
  ExpectFailure("inspect /nonexistent/cfgail_dataset", "/nonexistent/cfgail_dataset");
  ExpectFailure("train --method ppo --run " + ppo.string(), "ppo");
  EXPECT_FALSE(fs::exists(ppo));
  ExpectFailure("train --env FetchJump --run " + jump.string(), "FetchJump");
  EXPECT_FALSE(fs::exists(jump));
  // a start that fails after making the run directory removes what it made
  const fs::path no_demos = Fresh("no_demos");
  ExpectFailure(
      "train --env FetchReach --demos /nonexistent/cfgail_demos --run " + no_demos.string(),
      "/nonexistent/cfgail_demos");
  EXPECT_FALSE(fs::exists(no_demos));
  // a folder of the user's is never trained into, so never cleaned up
  fs::create_directories(no_demos);
  std::ofstream(no_demos / "notes.txt") << "kept\n";
  ExpectFailure("train --env FetchReach --run " + no_demos.string(),
                "not empty and not a cfgail run (no config.json; holds notes.txt)");
  std::vector<fs::path> left;
  for (const fs::directory_entry& e : fs::directory_iterator(no_demos)) left.push_back(e.path());
  EXPECT_EQ(left, std::vector<fs::path>{no_demos / "notes.txt"});
  ExpectFailure("train --env FetchReach --epochs 0 --run " + Fresh("zero").string(), "epochs");
  ExpectFailure("train --set ddpg.gama=0.9 --run " + Fresh("typo").string(), "gama");
  ExpectFailure("train --resume /nonexistent/cfgail_run", "not a cfgail run");
  ExpectFailure("eval /nonexistent/cfgail_run", "not a cfgail run");
  ExpectFailure("eval /tmp --episodes 0", "episodes");
  ExpectFailure("bench nothing", "nothing");
}

// "a.b": leaf of `j` for every nested key, as --list-keys names them
void LeafKeys(const Json& j, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& [key, value] : j.items()) {
    if (value.is_object()) {
      LeafKeys(value, prefix + key + ".", out);
    } else {
      out.push_back(prefix + key);
    }
  }
}

// --list-keys names every key of a run's config.json, as a --set assignment with the value the
// other flags give, starts nothing and refuses --resume
TEST(CliTest, ListKeysNamesEveryConfigKeyWithItsValue) {
  const Result r = RunCli("train --list-keys --preset goalgail-authors --set ddpg.gamma=0.9");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string output = "\n" + r.output;
  std::vector<std::string> keys;
  LeafKeys(train::TrainConfig().ToJson(), "", keys);
  EXPECT_GE(keys.size(), 60u);
  for (const std::string& key : keys) {
    EXPECT_NE(output.find("\n" + key + "="), std::string::npos) << key;
  }
  EXPECT_NE(output.find("\nddpg.gamma=0.9\n    discount factor; a number in (0, 1)\n"),
            std::string::npos)
      << r.output;
  EXPECT_NE(output.find("\nsuccess_reward=1.0\n"), std::string::npos);  // the preset's
  EXPECT_NE(output.find("\ncycle_order=\"policy-then-d\"\n"), std::string::npos);
  EXPECT_EQ(output.find("\nrun "), std::string::npos);  // nothing started
  ExpectFailure("train --list-keys --resume nowhere", "--list-keys would change the run");
}

TEST(CliTest, TrainWithAPreset) {
  // --preset writes its keys and name into config.json, --set overrides one of them; a --config
  // file that names the preset applies it under the file's own keys
  const std::string small =
      " --env FetchReach --method goalgail --epochs 1 --set cycles=1 --set updates_per_cycle=2"
      " --set batch_size=16 --set test_episodes=1 --set num_demos=2 --set reward_samples=8 --quiet";
  const fs::path run = Fresh("preset"), again = Fresh("preset_file");
  Result r = RunCli("train --run " + run.string() + " --preset goalgail-authors" + small +
                    " --set discriminator.action_noise=0.05");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Json config = ReadJsonFile(run / "config.json");
  EXPECT_EQ(config["preset"], "goalgail-authors");
  EXPECT_EQ(config["success_reward"], 1.0);
  EXPECT_EQ(config["cycle_order"], "policy-then-d");
  EXPECT_EQ(config["discriminator"]["action_noise"], 0.05);
  const fs::path file = Fresh("preset_config.json");
  std::ofstream(file) << R"({"preset": "goalgail-authors", "ddpg": {"gamma": 0.95}})";
  r = RunCli("train --run " + again.string() + " --config " + file.string() + small);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Json from_file = ReadJsonFile(again / "config.json");
  EXPECT_EQ(from_file["preset"], "goalgail-authors");
  EXPECT_EQ(from_file["expert_mix"], 96);
  EXPECT_EQ(from_file["ddpg"]["gamma"], 0.95);
  EXPECT_EQ(from_file["ddpg"]["actor_lr"], 1e-4);
}

TEST(CliTest, Bf16WhereItIsEmulatedIsRefusedUnlessAllowed) {
  // CFGAIL_NO_NATIVE_BF16=1: cfgail as on a CPU without native bfloat16 products
  const fs::path refused = Fresh("bf16_refused"), allowed = Fresh("bf16_allowed");
  const std::string small =
      " --env FetchReach --method her --epochs 1 --set cycles=1 --set updates_per_cycle=1"
      " --set batch_size=8 --set test_episodes=1 --set bf16=true --quiet";
  setenv("CFGAIL_NO_NATIVE_BF16", "1", 1);
  ExpectFailure("train --run " + refused.string() + small,
                "bf16=true: bfloat16 products here are emulated (CFGAIL_NO_NATIVE_BF16=1");
  EXPECT_FALSE(fs::exists(refused));
  const Result r =
      RunCli("train --run " + allowed.string() + small + " --set allow_emulated_bf16=true");
  unsetenv("CFGAIL_NO_NATIVE_BF16");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // run.json says how its bfloat16 products ran
  EXPECT_EQ(
      ReadJsonFile(allowed / "run.json")["bf16_products"].get<std::string>().rfind("emulated", 0),
      0u);
}

// `cfgail <args>` in a child process (no shell); its exit code and its peak RSS in bytes
std::pair<int, double> RunMeasured(const std::vector<std::string>& args) {
  std::vector<char*> argv = {const_cast<char*>(CFGAIL_BINARY)};
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t child = fork();
  if (child == 0) {
    // the run's own output is not the test's
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, STDOUT_FILENO);
    dup2(null, STDERR_FILENO);
    execv(CFGAIL_BINARY, argv.data());
    _exit(127);
  }
  int status = 0;
  struct rusage usage {};
  wait4(child, &status, 0, &usage);
  return {WEXITSTATUS(status), usage.ru_maxrss * 1024.0};
}

// the memory estimate against the peak RSS of short FetchReach runs, each with one size raised
// far above its default: within a factor of 2 either way
TEST(CliTest, TheMemoryEstimateIsWithinTwiceARunsPeak) {
  const auto env = env::MakeEnv("FetchReach");
  const train::AgentDims dims{env->ObsDim(), env->GoalDim(), env->ActionDim()};
  for (const std::vector<std::string> raised :
       {std::vector<std::string>{"batch_size=65536"},
        {"discriminator.batch_size=32768", "ddpg.hidden=[1024,1024,1024]"}}) {
    std::vector<std::string> args = {
        "train",    "--env", "FetchReach", "--method", "cf-goalgail",
        "--epochs", "1",     "--quiet",    "--run",    Fresh("memory").string()};
    for (const std::string& key : std::vector<std::string>{
             "cycles=1", "updates_per_cycle=2", "test_episodes=1", "num_demos=2",
             "discriminator.updates_per_cycle=2", "scm.pretrain_iterations=2"}) {
      args.insert(args.end(), {"--set", key});
    }
    Json config = train::TrainConfig{}.ToJson();
    config["env"] = "FetchReach";
    for (const std::string& key : raised) {
      args.insert(args.end(), {"--set", key});
      train::ApplyOverride(config, key);
    }
    const auto [exit_code, peak] = RunMeasured(args);
    ASSERT_EQ(exit_code, 0) << raised[0];
    const double estimate =
        train::PeakBytes(train::EstimateMemory(train::TrainConfig::FromJson(config), dims, 50));
    std::printf("%s: estimate %.3g bytes, peak RSS %.3g bytes (ratio %.2f)\n", raised[0].c_str(),
                estimate, peak, estimate / peak);
    EXPECT_GT(estimate, peak / 2) << raised[0] << ": peak " << peak;
    EXPECT_LT(estimate, peak * 2) << raised[0] << ": peak " << peak;
  }
}

TEST(CliTest, TrainResumeEval) {
  const fs::path run = Fresh("run");
  const std::string small =
      "--set cycles=2 --set updates_per_cycle=2 --set batch_size=16 --set test_episodes=2 "
      "--set num_demos=2 --set scm.pretrain_iterations=2 --set reward_samples=8 --quiet";
  Result r = RunCli("train --env FetchReach --method cf-goalgail --epochs 2 --stop-after 1 --run " +
                    run.string() + " " + small);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("epochs done:   1/2"), std::string::npos) << r.output;
  ExpectFailure("train --env FetchReach --run " + run.string(), "already holds a run");
  r = RunCli("train --resume " + run.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("epochs done:   2/2"), std::string::npos) << r.output;
  // a kill after the last checkpoint's promotion and before progress.csv's write leaves the file
  // an epoch short; a resume writes it again from the checkpoint
  const auto lines = [&run] {
    std::ifstream in(run / "progress.csv");
    std::vector<std::string> all;
    for (std::string line; std::getline(in, line);) all.push_back(line);
    return all;
  };
  const std::vector<std::string> whole = lines();
  ASSERT_EQ(whole.size(), 3u);  // header and 2 epochs
  std::ofstream(run / "progress.csv") << whole[0] << "\n" << whole[1] << "\n";
  r = RunCli("train --resume " + run.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(lines(), whole);
  // a finished run can be extended
  r = RunCli("train --resume " + run.string() + " --epochs 3 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("epochs done:   3/3"), std::string::npos) << r.output;
  r = RunCli("eval " + run.string() + " --episodes 2 --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(Json::parse(r.output.substr(r.output.rfind('{')))["epoch"], 3);
  // --rewards: D along every step and the goal probe, named in the output
  r = RunCli("eval " + run.string() + " --episodes 2 --rewards");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("D along every step: " + (run / "eval_rewards.csv").string()),
            std::string::npos)
      << r.output;
  EXPECT_TRUE(fs::exists(run / "eval_rewards.csv"));
  EXPECT_NE(r.output.find("with the episodes' goals (" + (run / "eval_goal_probe.csv").string()),
            std::string::npos)
      << r.output;
  EXPECT_TRUE(fs::exists(run / "eval_goal_probe.csv"));
  // refit-d: a fresh D on the run's buffers, its probe in --out; bad keys and no --out are errors
  const fs::path refit = Fresh("refit");
  r = RunCli("refit-d " + run.string() + " --out " + refit.string() +
             " --cycles 2 --episodes 2 --set discriminator.relabel_p=0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("D refitted for 2 cycles, relabel_p 0"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(refit / "refit.json"));
  EXPECT_TRUE(fs::exists(refit / "eval_goal_probe.csv"));
  ExpectFailure("refit-d " + run.string() + " --out " + refit.string() + " --set cf_sigma=1",
                "discriminator.<key> only");
  ExpectFailure("refit-d " + run.string(), "--out");
  // run.json holds each call's whole command line
  std::ifstream run_json(run / "run.json");
  const Json calls = Json::parse(run_json);
  EXPECT_EQ(calls["command"],
            "cfgail train --env FetchReach --method cf-goalgail --epochs 2 "
            "--stop-after 1 --run " +
                run.string() + " " + small);
  ASSERT_EQ(calls["resumes"].size(), 3u);
  EXPECT_EQ(calls["resumes"][2]["command"],
            "cfgail train --resume " + run.string() + " --epochs 3 --quiet");
}

}  // namespace
}  // namespace cfgail
