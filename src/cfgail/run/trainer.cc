#include "cfgail/run/trainer.h"

#include <torch/torch.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <sstream>
#include <vector>

#include "cfgail/core/error.h"
#include "cfgail/core/files.h"
#include "cfgail/core/phase_times.h"
#include "cfgail/core/progress.h"
#include "cfgail/core/rng.h"
#include "cfgail/core/run_lock.h"
#include "cfgail/data/minari_dataset.h"
#include "cfgail/env/goal_env.h"
#include "cfgail/expert/policy.h"
#include "cfgail/nn/blas.h"
#include "cfgail/nn/mlp.h"
#include "cfgail/rl/replay_buffer.h"
#include "cfgail/run/build_commit.h"
#include "cfgail/run/checkpoint.h"
#include "cfgail/run/run_directory.h"
#include "cfgail/run/run_files.h"
#include "cfgail/train/agent.h"
#include "cfgail/train/algorithm.h"
#include "cfgail/train/data_parallel.h"
#include "cfgail/train/memory_estimate.h"
#include "cfgail/train/rollout.h"

namespace cfgail::run {
namespace fs = std::filesystem;
using train::CheckMemory;
using train::CounterfactualQuality;
using train::DatasetInfoFor;
using train::EpochEnd;
using train::kCounterfactuals;
using train::kDemoEpisodes;
using train::kExpertBuffer;
using train::kPolicyBuffer;
using train::kTestEpisodes;
using train::kTorchSeed;
using train::MethodName;
using train::Metrics;
using train::RankOwns;
using train::ReadDemoEpisodes;
using train::RecordDemos;
using train::RewardSamples;
using train::RunAlgorithm1;
using train::RunEpisode;
using train::RunEpisodes;
using train::RunState;
using train::StoreEpisode;
using train::Successes;
using train::SuccessRate;
using train::SumOverRanks;
using train::TrainConfig;
namespace {

// row[<prefix>_mean], row[<prefix>_std] of values, when there are any
void SetMeanStd(Metrics& row, const std::string& prefix, const std::vector<float>& values) {
  if (values.empty()) return;
  const auto [mean, std] = MeanStd(values);
  row[prefix + "_mean"] = mean;
  row[prefix + "_std"] = std;
}

// A run trains on the number of ranks it started on; anything else is an Error naming both.
void CheckRanks(const fs::path& run_dir, int ranks, const Collective* world) {
  if (ranks == SizeOf(world)) return;
  throw Error(run_dir.string() + ": the run trains on " + std::to_string(ranks) +
              " ranks (config.json \"ranks\"), this resume has " + std::to_string(SizeOf(world)) +
              ": continue it with " +
              (ranks == 1 ? std::string("cfgail train --resume")
                          : "mpirun -np " + std::to_string(ranks) + " cfgail train --resume") +
              " " + run_dir.string());
}

}  // namespace

const std::vector<std::string>& ProgressColumns() {
  static const std::vector<std::string> columns = {"epoch",
                                                   "env_steps",
                                                   "episodes",
                                                   "wall_s",
                                                   "test/success_rate",
                                                   "train/success_rate",
                                                   "time/updates_per_s",
                                                   "losses/critic",
                                                   "losses/actor",
                                                   "losses/q_mean",
                                                   "losses/bc",
                                                   "train/reward_mean",
                                                   "gail/loss",
                                                   "gail/accuracy",
                                                   "gail/grad_penalty",
                                                   "gail/d_expert_mean",
                                                   "gail/d_expert_std",
                                                   "gail/d_policy_mean",
                                                   "gail/d_policy_std",
                                                   "gail/d_cf_mean",
                                                   "gail/d_cf_std",
                                                   "scm/u_recon",
                                                   "scm/u_kl",
                                                   "scm/m_recon",
                                                   "scm/m_kl",
                                                   "cf/err_cf",
                                                   "cf/err_plain",
                                                   "cf/err_random"};
  return columns;
}

// The run's state, its directory and its lock: the trainer owns the RunState that Algorithm 1
// advances and the checkpoint saves.
struct Trainer::Impl {
  RunState run;
  fs::path run_dir;
  std::unique_ptr<RunLock> lock;  // held for the trainer's life: one writer per run

  // `held` is rank 0's lock (null on the other ranks)
  Impl(const TrainConfig& c, fs::path dir, std::unique_ptr<RunLock> held, Collective* world)
      : run(c, world), run_dir(std::move(dir)), lock(std::move(held)) {}

  fs::path DemosDir() const { return run_dir / "demos"; }

  // a new run's files on rank 0, in order: its id, the demos, the first checkpoint, then
  // progress.csv's header, run.json and last config.json (a directory with config.json is a run
  // that --resume can open)
  void WriteFirstFiles(const std::string& command) {
    run.run_id = NewRunId();
    fs::create_directories(run_dir / "rewards");
    if (run.config.UsesDemos()) {
      PrepareDemos();
      LoadExpertBuffer(true);
    }
    SaveCheckpoint(run, run_dir);
    WriteProgress();  // the header alone: no epoch yet
    WriteJsonFile(run_dir / "run.json",
                  Versioned(Json{{"run_id", run.run_id},
                                 {"commit", BuildCommit()},
                                 {"command", command},
                                 {"blas_core", nn::BlasCore()},
                                 {"bf16_products", nn::Bf16ProductPath().text}},
                            RunFileFormat()));
    WriteJsonFile(run_dir / "config.json", run.config.ToFileJson());
  }

  // progress.csv: one row per epoch this trainer's state holds (rank 0 writes it)
  void WriteProgress() const { WriteCsv(run_dir / "progress.csv", ProgressColumns(), run.rows); }

  // the demonstrations: recorded with the task's expert, or read from config.demos (the same on
  // every rank; rank 0 writes them into the run)
  void PrepareDemos() {
    train::Demos recorded;
    if (run.config.demos.empty()) {
      recorded =
          RecordDemos(*run.env, run.config.num_demos, SplitSeed(run.config.seed, kDemoEpisodes));
    } else {
      recorded.episodes = ReadDemoEpisodes(run.config.demos, *run.env);
      recorded.info = DatasetInfoFor(*run.env, expert::MakeExpert(*run.env)->Name());
      run.config.num_demos = static_cast<int>(recorded.episodes.size());
    }
    run.demos = recorded.episodes;
    if (run.rank == 0) data::WriteDataset(DemosDir(), recorded.info, run.demos);
  }

  // the expert buffer, relabelled like policy data; demos also seed the normalisers
  void LoadExpertBuffer(bool update_normalisers) {
    run.expert_buffer = std::make_unique<rl::ReplayBuffer>(
        run.env->ObsDim(), run.env->GoalDim(), run.env->ActionDim(), run.env->MaxEpisodeSteps(),
        static_cast<int>(run.demos.size()), SplitSeed(run.rank_seed, kExpertBuffer));
    for (const data::Episode& e : run.demos) {
      StoreEpisode(e, *run.expert_buffer);
      if (update_normalisers) run.agent->UpdateNormalisers(e, run.norm_rng);
    }
  }

  bool TrajectoryEpoch(int e) const {
    if (run.config.trajectory_epochs.empty()) {
      return e == 1 || e == (run.config.epochs + 1) / 2 || e == run.config.epochs;
    }
    return std::find(run.config.trajectory_epochs.begin(), run.config.trajectory_epochs.end(), e) !=
           run.config.trajectory_epochs.end();
  }

  // the per-epoch evaluation: test episodes (split round-robin over the ranks, the same goals as
  // one process's), then on rank 0 the D samples, trajectories and counterfactual quality
  void EvaluateEpoch(Metrics& row) {
    std::vector<data::Episode> tests;
    {
      ScopedPhase phase("epoch/test_episodes");
      const uint64_t seed = SplitSeed(SplitSeed(run.config.seed, kTestEpisodes), run.epoch);
      for (int i = 0; i < run.config.test_episodes; ++i) {
        if (RankOwns(i, run.world))
          tests.push_back(RunEpisode(*run.env, run.agent->Policy(), SplitSeed(seed, i)));
      }
    }
    row["test/success_rate"] =
        SumOverRanks(static_cast<double>(Successes(tests)), run.world) / run.config.test_episodes;
    if (!run.expert_buffer || run.rank != 0) return;
    ScopedPhase phase("epoch/probes");
    const RewardSamples samples = run.agent->SampleRewards(*run.buffer, *run.expert_buffer,
                                                           run.config.reward_samples, run.log_rng);
    AppendRewardSamples(run_dir / "rewards" / "samples.csv.gz", run.epoch, samples);
    SetMeanStd(row, "gail/d_expert", samples.expert);
    SetMeanStd(row, "gail/d_policy", samples.policy);
    SetMeanStd(row, "gail/d_cf", samples.counterfactual);
    if (TrajectoryEpoch(run.epoch)) {
      std::map<std::string, std::vector<float>> by_kind{
          {"expert", run.agent->EpisodeRewards(run.demos[0])}};
      for (const data::Episode& e : tests) {
        const std::string kind = e.FinalSuccess() ? "success" : "failure";
        if (!by_kind.count(kind)) by_kind[kind] = run.agent->EpisodeRewards(e);
      }
      WriteTrajectoryRewards(
          run_dir / "rewards" / ("trajectories_epoch_" + std::to_string(run.epoch) + ".csv"),
          by_kind);
    }
    // counterfactual quality against the scripted expert (its Slide rule is the plain striker)
    const CounterfactualQuality q = run.agent->MeasureCounterfactuals(
        *run.expert_buffer, run.config.reward_samples, run.log_rng);
    if (q.abducted) row["cf/err_cf"] = q.cf;
    row["cf/err_plain"] = q.plain;
    row["cf/err_random"] = q.random;
  }

  // after each epoch of Algorithm 1: checkpoint first, so progress.csv never shows an epoch a
  // resume would not have
  EpochEnd Hooks() {
    return {[this](Metrics& row) { EvaluateEpoch(row); },
            [this] {
              ScopedPhase phase("epoch/checkpoint");
              SaveCheckpoint(run, run_dir);
              if (run.rank == 0) WriteProgress();
            }};
  }
};

namespace {

// A run with bfloat16 products (bf16=true) starts only where they are native, or with
// allow_emulated_bf16: emulated they make a run slower than float32, not faster.
void CheckBf16Products(const TrainConfig& c) {
  const bool bf16 = c.ddpg.bf16_matmul || c.discriminator.bf16_matmul || c.scm.bf16_matmul;
  const nn::Bf16Products& path = nn::Bf16ProductPath();
  if (!bf16 || path.native || c.allow_emulated_bf16) return;
  throw Error("bf16=true: bfloat16 products here are " + path.text +
              ", and emulated they make a training cycle about 22x slower than float32 "
              "(cfgail bench update --bf16 on measures it); train in float32, or set "
              "allow_emulated_bf16=true to run emulated anyway");
}

// Refuses a config whose networks and buffers cannot fit the memory this process may take.
void CheckFitsMemory(const TrainConfig& c) {
  const std::unique_ptr<env::GoalEnv> env = env::MakeEnv(c.env);
  CheckMemory(c, {env->ObsDim(), env->GoalDim(), env->ActionDim()}, env->MaxEpisodeSteps());
}

}  // namespace

Trainer::Trainer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Trainer::~Trainer() = default;

std::unique_ptr<Trainer> Trainer::Create(const TrainConfig& config_in, const fs::path& run_dir,
                                         const std::string& command, Collective* world) {
  TrainConfig config = config_in;
  config.ranks = SizeOf(world);
  CheckBf16Products(config);
  CheckFitsMemory(config);
  std::unique_ptr<Impl> impl;
  if (RankOf(world) > 0) {
    // another rank: its own state and its part of the first checkpoint; rank 0 does the rest
    impl = std::make_unique<Impl>(config, run_dir, nullptr, world);
    if (impl->run.config.UsesDemos()) {
      impl->PrepareDemos();
      impl->LoadExpertBuffer(true);
    }
    SaveCheckpoint(impl->run, run_dir);
  } else {
    // a start that fails (bad demos, a full disk, another process) leaves no run behind
    StartRunDirectory(run_dir, [&](std::unique_ptr<RunLock> lock) {
      impl = std::make_unique<Impl>(config, run_dir, std::move(lock), world);
      impl->WriteFirstFiles(command);
    });
  }
  return std::unique_ptr<Trainer>(new Trainer(std::move(impl)));
}

std::unique_ptr<Trainer> Trainer::Resume(const fs::path& run_dir, int epochs, Collective* world) {
  return Load(run_dir, epochs, world, true, LockMode::kWrite);
}

std::unique_ptr<Trainer> Trainer::Open(const fs::path& run_dir, LockMode mode) {
  return Load(run_dir, 0, nullptr, false, mode);
}

std::unique_ptr<Trainer> Trainer::Load(const fs::path& run_dir, int epochs, Collective* world,
                                       bool to_train, LockMode mode) {
  CheckIsRun(run_dir);
  TrainConfig config = TrainConfig::FromJson(ReadJsonFile(run_dir / "config.json"));
  if (to_train) CheckRanks(run_dir, config.ranks, world);
  CheckFitsMemory(config);
  std::unique_ptr<RunLock> lock = RankOf(world) == 0 ? LockRun(run_dir, mode) : nullptr;
  if (epochs > 0) config.epochs = std::max(config.epochs, epochs);
  auto impl = std::make_unique<Impl>(config, run_dir, std::move(lock), world);
  RunState& run = impl->run;
  // everything read and checked before anything is written
  if (run.rank == 0) {
    run.run_id = ReadRunId(run_dir / "run.json");
    if (to_train) CheckRewardSamples(run_dir / "rewards" / "samples.csv.gz");
  }
  if (config.UsesDemos()) {
    run.demos = ReadDemoEpisodes(impl->DemosDir(), *run.env);
    impl->LoadExpertBuffer(false);
  }
  LoadCheckpoint(run, run_dir, config.ranks);
  if (to_train && run.rank == 0) {
    // progress.csv from the checkpoint's rows: a process killed after promoting its checkpoint
    // but before writing progress.csv left the file one epoch short
    impl->WriteProgress();
    if (epochs > 0) WriteJsonFile(run_dir / "config.json", run.config.ToFileJson());
  }
  return std::unique_ptr<Trainer>(new Trainer(std::move(impl)));
}

std::string Trainer::RecordResume(const std::string& command) {
  // run.json keeps the first call's commit, command and BLAS core; each resume appends its own
  const int epoch = impl_->run.epoch;
  if (impl_->run.rank != 0) return "";
  const fs::path path = impl_->run_dir / "run.json";
  Json file = ReadRunFile(path);  // as Load read it
  // the core the run last trained on: the last resume's, else the first call's ("" in runs
  // from before run.json recorded it)
  const bool resumed = file.contains("resumes") && !file["resumes"].empty();
  const std::string before =
      JsonGet<std::string>(resumed ? file["resumes"].back() : file, "blas_core", path.string());
  const std::string now = nn::BlasCore();
  file["resumes"].push_back(Json{{"commit", BuildCommit()},
                                 {"command", command},
                                 {"from_epoch", epoch},
                                 {"blas_core", now},
                                 {"bf16_products", nn::Bf16ProductPath().text}});
  WriteJsonFile(path, Versioned(file, RunFileFormat()));
  if (before.empty() || before == now) return "";
  return path.string() + ": the run trained on OpenBLAS core " + before + ", this process uses " +
         now + ", so from epoch " + std::to_string(epoch) +
         " it will not match an uninterrupted run bit for bit (OPENBLAS_CORETYPE=" + before +
         " picks that core where the CPU has its instructions)";
}

void Trainer::Train(int stop_after, bool quiet) {
  RunState& run = impl_->run;
  CheckRanks(impl_->run_dir, run.config.ranks, run.world);
  const int last =
      stop_after > 0 ? std::min(run.config.epochs, run.epoch + stop_after) : run.config.epochs;
  ProgressLine progress("cycle", static_cast<long>(last - run.epoch) * run.config.cycles);
  const bool show = !quiet && run.rank == 0;
  RunAlgorithm1(run, last, impl_->Hooks(), show ? &progress : nullptr);
  if (show) progress.Finish();
}

int Trainer::EpochsDone() const { return impl_->run.epoch; }
const TrainConfig& Trainer::Config() const { return impl_->run.config; }
double Trainer::LastTestSuccess() const {
  const std::vector<Metrics>& rows = impl_->run.rows;
  return rows.empty() ? 0.0 : rows.back().at("test/success_rate");
}

expert::Policy& Trainer::Policy() { return impl_->run.agent->Policy(); }

std::vector<data::Episode> Trainer::TestEpisodes(int episodes, uint64_t seed) {
  return RunEpisodes(*impl_->run.env, Policy(), episodes, seed);
}

double Trainer::Evaluate(int episodes, uint64_t seed) {
  return SuccessRate(TestEpisodes(episodes, seed));
}

std::vector<float> Trainer::EpisodeRewards(const data::Episode& episode) {
  return impl_->run.agent->EpisodeRewards(episode);
}

const std::vector<data::Episode>& Trainer::Demos() const { return impl_->run.demos; }

Metrics Trainer::RefitDiscriminator(const gail::DiscriminatorConfig& config, int cycles,
                                    uint64_t seed) {
  RunState& run = impl_->run;
  if (!run.expert_buffer) {
    throw Error(impl_->run_dir.string() + ": method " + MethodName(run.config.method) +
                " has no discriminator to refit");
  }
  if (cycles <= 0) throw Error("refit cycles must be positive, got " + std::to_string(cycles));
  torch::manual_seed(SplitSeed(seed, kTorchSeed));
  run.buffer->Reseed(SplitSeed(seed, kPolicyBuffer));
  run.expert_buffer->Reseed(SplitSeed(seed, kExpertBuffer));
  Rng cf_rng(SplitSeed(seed, kCounterfactuals));
  run.agent->ResetDiscriminator(config);
  Metrics last;
  for (int k = 0; k < cycles; ++k) {
    last = run.agent->UpdateDiscriminator(*run.buffer, run.expert_buffer.get(), cf_rng);
  }
  return last;
}

}  // namespace cfgail::run
