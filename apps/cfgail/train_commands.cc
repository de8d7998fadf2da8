// `cfgail train` starts or resumes a run of any method; `cfgail eval` scores a run's checkpoint;
// `cfgail refit-d` trains a fresh D alone on a run's frozen buffers and probes it.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cfgail/core/error.h"
#include "cfgail/core/json.h"
#include "cfgail/eval/run_analysis.h"
#include "cfgail/run/mpi_world.h"
#include "cfgail/run/trainer.h"
#include "cfgail/train/config.h"
#include "cfgail/train/presets.h"
#include "commands.h"

namespace cfgail::app {
namespace {

struct TrainArgs {
  std::string env = "FetchPush";
  std::string method = "cf-goalgail";
  int epochs = 0;
  uint64_t seed = 0;
  int threads = 1;
  std::string run, demos, config_file, resume, preset;
  int num_demos = 0;
  std::vector<std::string> overrides;
  int stop_after = 0;
  double mpi_timeout_s = 600;
  bool quiet = false;
  bool list_keys = false;
};

// the resolved config: defaults < the --config file's "preset" < the --config file < explicit
// flags < --preset < --set overrides (in order; --set preset=NAME applies a preset there)
train::TrainConfig ResolveConfig(const TrainArgs& args, const CLI::App& cmd) {
  Json j = args.config_file.empty() ? Json::object() : ReadJsonFile(args.config_file);
  if (!j.is_object()) throw Error(args.config_file + ": expected a JSON object");
  // a file that names a preset: the preset's keys, then the file's over them
  if (j.contains("preset") && j["preset"].is_string() && !j["preset"].get<std::string>().empty()) {
    Json preset = Json::object();
    train::ApplyPreset(preset, j["preset"].get<std::string>());
    preset.merge_patch(j);
    j = preset;
  }
  auto given = [&](const char* flag) { return cmd.count(flag) > 0; };
  if (given("--env") || !j.contains("env")) j["env"] = args.env;
  if (given("--method") || !j.contains("method")) j["method"] = args.method;
  if (given("--seed")) j["seed"] = args.seed;
  if (given("--threads")) j["threads"] = args.threads;
  if (given("--epochs")) j["epochs"] = args.epochs;
  if (given("--demos")) j["demos"] = args.demos;
  if (given("--num-demos")) j["num_demos"] = args.num_demos;
  if (given("--preset")) train::ApplyOverride(j, "preset=" + args.preset);
  for (const std::string& o : args.overrides) train::ApplyOverride(j, o);
  train::TrainConfig config = train::TrainConfig::FromJson(j);
  config.Validate();
  return config;
}

// every key of `config` as a --set assignment with its current value, then its help and values
void PrintKeys(const train::TrainConfig& config) {
  for (const KeyDoc& key : DescribeKeys(config)) {
    std::printf("%s=%s\n    %s; %s\n", key.key.c_str(), key.value.c_str(), key.help.c_str(),
                key.values.c_str());
  }
}

// the Trainer of `--resume`: the run as its config.json says, only its epoch budget may change
std::unique_ptr<run::Trainer> ResumeRun(const TrainArgs& args, const CLI::App& cmd,
                                        const std::string& command_line, Collective* world) {
  for (const char* flag : {"--env", "--method", "--seed", "--threads", "--run", "--demos",
                           "--num-demos", "--config", "--preset", "--set", "--list-keys"}) {
    if (cmd.count(flag) > 0) {
      throw Error(std::string("--resume continues ") + args.resume + " as its config.json says; " +
                  flag +
                  " would change the run (only --epochs, --stop-after, --quiet and "
                  "--mpi-timeout apply)");
    }
  }
  if (cmd.count("--epochs") > 0 && args.epochs <= 0) {
    throw Error("--epochs must be a positive integer, got " + std::to_string(args.epochs));
  }
  auto trainer = run::Trainer::Resume(args.resume, cmd.count("--epochs") ? args.epochs : 0, world);
  const std::string warning = trainer->RecordResume(command_line);
  if (!warning.empty()) std::fprintf(stderr, "cfgail train: warning: %s\n", warning.c_str());
  if (RankOf(world) == 0) {
    std::fprintf(stderr, "resuming %s at epoch %d of %d\n", args.resume.c_str(),
                 trainer->EpochsDone(), trainer->Config().epochs);
  }
  return trainer;
}

// `cfgail train`'s options, into `args`
CLI::App* AddTrainOptions(CLI::App& app, TrainArgs& args) {
  auto* cmd = app.add_subcommand(
      "train",
      "Train a policy (her | goalgail | cf-goalgail) into a run directory, or --resume one.\n"
      "With no arguments: cf-goalgail on FetchPush from 10 recorded expert demos, 50 epochs.\n"
      "Under `mpirun -np N` one run trains on N ranks (data parallel, as baselines HER): each\n"
      "rank rolls out its own episodes_per_cycle episodes and updates on its own batches,\n"
      "gradients and normaliser statistics averaged over the ranks; rank 0 writes the run\n"
      "directory.");
  cmd->add_option("--env", args.env, "Task: FetchReach, FetchPush, FetchPickAndPlace, FetchSlide")
      ->capture_default_str();
  cmd->add_option("--method", args.method,
                  "her (DDPG+HER, env reward), goalgail (D reward, Ding et al. 2019), "
                  "cf-goalgail (the paper: SCM counterfactuals, policy on the motivator)")
      ->capture_default_str();
  cmd->add_option("--epochs", args.epochs,
                  "Epochs of 50 cycles (default 50); with --resume, extends a run to this many");
  cmd->add_option("--seed", args.seed, "The one seed of every RNG (env, exploration, torch)")
      ->check(SeedRange());
  cmd->add_option("--threads", args.threads, "LibTorch threads (default 1)");
  cmd->add_option("--run", args.run, "Run directory (default runs/<env>-<method>-s<seed>)");
  cmd->add_option("--demos", args.demos,
                  "Minari dataset of demonstrations (default: record --num-demos with the expert)");
  cmd->add_option("--num-demos", args.num_demos, "Demonstrations to record (default 10)");
  cmd->add_option("--config", args.config_file,
                  "JSON file of config keys (see a run's config.json)");
  cmd->add_option(
      "--set", args.overrides,
      "Override a config key, repeatable: --set scm.cf_sigma=0.1 --set ddpg.gamma=0.95;\n"
      "--set bf16=true runs every network's hidden-layer products in bfloat16 (sets\n"
      "ddpg., discriminator. and scm.bf16_matmul; float32 weights, Adam, output layers)");
  cmd->add_option(
      "--preset", args.preset,
      "Apply a named set of config keys (after --config and the flags, before --set, which\n"
      "still overrides each; --set preset=NAME is the same at its place among the --set);\n"
      "config.json records the keys and the name. Presets, with the source of each value:\n" +
          train::PresetHelp());
  cmd->add_option("--resume", args.resume,
                  "Continue the run in this directory from its checkpoint");
  cmd->add_option("--stop-after", args.stop_after, "Stop after this many epochs of this call");
  cmd->add_flag("--quiet", args.quiet, "No progress line");
  cmd->add_option("--mpi-timeout", args.mpi_timeout_s,
                  "Under mpirun: seconds a rank may wait in one collective before every rank ends\n"
                  "with a message (a rank stopped, hung or died); the run then resumes from its\n"
                  "last checkpoint. 0: wait for ever")
      ->check(CLI::Range(0.0, 1e7))
      ->capture_default_str();
  cmd->add_flag(
      "--list-keys", args.list_keys,
      "Print every config key as KEY=VALUE (its value in the config the other flags give;\n"
      "each is a --set argument), with its help and the values it takes, then exit");
  return cmd;
}

// the Trainer of a new run, its directory from --run or the config
std::unique_ptr<run::Trainer> StartRun(const TrainArgs& args, const CLI::App& cmd,
                                       const std::string& command_line, Collective* world,
                                       run::MpiWorld* mpi, std::filesystem::path& run_dir) {
  const train::TrainConfig config = ResolveConfig(args, cmd);
  run_dir = args.run.empty() ? std::filesystem::path("runs") /
                                   (config.env + "-" + train::MethodName(config.method) + "-s" +
                                    std::to_string(config.seed))
                             : std::filesystem::path(args.run);
  if (mpi) mpi->SetResumeHint("cfgail train --resume " + run_dir.string());
  auto trainer = run::Trainer::Create(config, run_dir, command_line, world);
  // the hyperparameters as a table at start
  if (RankOf(world) == 0) {
    std::fprintf(stderr, "run %s\n%s\n", run_dir.c_str(),
                 trainer->Config().ToJson().dump(2).c_str());
  }
  return trainer;
}

// `cfgail train`: a new run or a resumed one, trained, then its summary on rank 0
void RunTrain(const TrainArgs& args, const CLI::App& cmd, const std::string& command_line) {
  if (args.list_keys && args.resume.empty()) return PrintKeys(ResolveConfig(args, cmd));
  // under mpirun: one run over all ranks, rank 0 writing the run directory and the output
  const std::unique_ptr<run::MpiWorld> mpi = run::MpiWorld::JoinIfLaunched(args.mpi_timeout_s);
  Collective* world = mpi ? mpi->ForTraining() : nullptr;
  std::unique_ptr<run::Trainer> trainer;
  std::filesystem::path run_dir;
  if (!args.resume.empty()) {
    run_dir = args.resume;
    if (mpi) mpi->SetResumeHint("cfgail train --resume " + run_dir.string());
    trainer = ResumeRun(args, cmd, command_line, world);
  } else {
    trainer = StartRun(args, cmd, command_line, world, mpi.get(), run_dir);
  }
  trainer->Train(args.stop_after, args.quiet);
  if (RankOf(world) != 0) return;
  // figures are drawn by experiments/ (plot_curves.py, figures.py), not by the trainer
  std::printf(
      "run directory: %s\nprogress:      %s\nepochs done:   %d/%d\n"
      "test success:  %.2f (last epoch)\n",
      run_dir.c_str(), (run_dir / "progress.csv").c_str(), trainer->EpochsDone(),
      trainer->Config().epochs, trainer->LastTestSuccess());
}

}  // namespace

void AddTrainCommand(CLI::App& app, const std::string& command_line) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* cmd = AddTrainOptions(app, *args);
  cmd->callback([args, cmd, command_line] { RunTrain(*args, *cmd, command_line); });
}

void AddEvalCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("eval", "Success rate of a run's checkpoint (writes eval.json)");
  auto dir = std::make_shared<std::string>();
  auto episodes = std::make_shared<int>(100);
  auto seed = std::make_shared<uint64_t>(1000003);
  auto json = std::make_shared<bool>(false);
  auto rewards = std::make_shared<bool>(false);
  cmd->add_option("dir", *dir, "Run directory")->required();
  cmd->add_option("--episodes", *episodes, "Test episodes (> 0)")->capture_default_str();
  cmd->add_option("--seed", *seed, "Seed of the test episodes")
      ->check(SeedRange())
      ->capture_default_str();
  cmd->add_flag("--json", *json, "Print the result as one JSON object");
  cmd->add_flag("--rewards", *rewards,
                "Also write DIR/eval_rewards.csv: D(s_t, g, a_t), the goal distance and a_t at "
                "every step of every episode, and DIR/eval_goal_probe.csv: D along each demo "
                "with its own goal and with each episode's goal instead (goalgail, cf-goalgail)");
  cmd->callback([=] {
    const Json result = eval::EvaluateRun(*dir, *episodes, *seed, *rewards);
    if (*json) {
      std::cout << result.dump() << std::endl;
    } else {
      std::printf("%s (%s on %s, epoch %d): success rate %.3f over %d episodes\n", dir->c_str(),
                  result["method"].get<std::string>().c_str(),
                  result["env"].get<std::string>().c_str(), result["epoch"].get<int>(),
                  result["success_rate"].get<double>(), *episodes);
      if (result.contains("rewards")) {
        std::printf("D along every step: %s\n", result["rewards"].get<std::string>().c_str());
        std::printf(
            "D on the demos: %.3f with their own goals, %.3f with the episodes' goals (%s)\n",
            result["d_demo_own_goal"].get<double>(), result["d_demo_other_goals"].get<double>(),
            result["goal_probe"].get<std::string>().c_str());
      } else if (*rewards) {
        std::printf("no D along the steps: %s has no discriminator\n",
                    result["method"].get<std::string>().c_str());
      }
    }
  });
}

void AddRefitCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "refit-d",
      "Train a fresh D alone on a finished run's frozen policy and expert buffers (policy, SCM\n"
      "and normalisers as trained), with D's config changed by --set, and write its goal probe");
  auto dir = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto options = std::make_shared<eval::RefitOptions>();
  cmd->add_option("dir", *dir, "Run directory (goalgail or cf-goalgail), left unchanged")
      ->required();
  cmd->add_option("--out", *out, "Folder for refit.json and eval_goal_probe.csv")->required();
  cmd->add_option("--cycles", options->cycles,
                  "Cycles of D updates (discriminator.updates_per_cycle each, > 0)")
      ->capture_default_str();
  cmd->add_option("--set", options->overrides,
                  "Change a D config key, repeatable: --set discriminator.relabel_p=0 "
                  "--set discriminator.mismatch_p=0.5");
  cmd->add_option("--episodes", options->episodes,
                  "Evaluation episodes whose goals the probe uses (> 0)")
      ->capture_default_str();
  cmd->add_option("--episode-seed", options->episode_seed,
                  "Their seed (eval's default: the same goals as eval_goal_probe.csv)")
      ->capture_default_str();
  cmd->add_option("--seed", options->seed,
                  "Seed of D's initialisation, sampling and counterfactuals")
      ->check(SeedRange())
      ->capture_default_str();
  cmd->callback([=] {
    const Json r = eval::RefitRun(*dir, *out, *options);
    std::printf(
        "%s (%s on %s, epoch %d): D refitted for %d cycles, relabel_p %g, "
        "mismatch_p %g\n"
        "D on the demos: %.3f with their own goals, %.3f with the episodes' goals (%s)\n",
        dir->c_str(), r["method"].get<std::string>().c_str(), r["env"].get<std::string>().c_str(),
        r["epoch"].get<int>(), options->cycles, r["discriminator"]["relabel_p"].get<double>(),
        r["discriminator"]["mismatch_p"].get<double>(), r["d_demo_own_goal"].get<double>(),
        r["d_demo_other_goals"].get<double>(), r["goal_probe"].get<std::string>().c_str());
  });
}

}  // namespace cfgail::app
