#include "cfgail/train/trainer.h"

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
#include "cfgail/train/agent.h"
#include "cfgail/train/algorithm.h"
#include "cfgail/train/build_commit.h"
#include "cfgail/train/checkpoint.h"
#include "cfgail/train/data_parallel.h"
#include "cfgail/train/memory_estimate.h"
#include "cfgail/train/rollout.h"
#include "cfgail/train/run_files.h"

namespace cfgail::train {
namespace fs = std::filesystem;
namespace {

// the entries of dir, none when it does not exist
std::vector<fs::path> Entries(const fs::path& dir) {
  std::vector<fs::path> entries;
  std::error_code missing;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, missing)) {
    entries.push_back(e.path());
  }
  return entries;
}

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

// In a run directory from a start's first write until its config.json: the folder is cfgail's.
constexpr const char* kStartMarker = ".cfgail-starting";

// What a start writes into its run directory (with their staging siblings): all that a failed or
// unfinished start removes, so that nothing else in the folder is touched.
constexpr std::array<const char*, 7> kStartEntries = {
    kStartMarker, "checkpoint", "rewards", "demos", "progress.csv", "run.json", "config.json"};

bool IsStartEntry(const fs::path& name) {
  return IsStagingSibling(name) || std::find(kStartEntries.begin(), kStartEntries.end(),
                                             name.string()) != kStartEntries.end();
}

void RemoveWhatAStartWrites(const fs::path& run_dir) {
  std::error_code ignored;
  for (const char* name : kStartEntries) fs::remove_all(run_dir / name, ignored);
  RemoveStaleStagingIn(run_dir, StagingScope::kAll);
}

// 16 hex digits from the OS's entropy (never from the run's seeded RNGs)
std::string NewRunId() {
  std::random_device entropy;
  char text[17];
  std::snprintf(text, sizeof(text), "%08x%08x", entropy(), entropy());
  return text;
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

uint64_t RankSeed(uint64_t seed, int rank) {
  return rank == 0 ? seed : SplitSeed(seed, kRankStreams + static_cast<uint64_t>(rank));
}

RunState::RunState(const TrainConfig& c, Collective* world_in)
    : config(c),
      world(world_in),
      rank(RankOf(world_in)),
      rank_seed(RankSeed(c.seed, rank)),
      explore_rng(SplitSeed(rank_seed, kExploration)),
      cf_rng(SplitSeed(rank_seed, kCounterfactuals)),
      norm_rng(SplitSeed(rank_seed, kNormaliser)),
      log_rng(SplitSeed(rank_seed, kLogging)) {
  config.Validate();
  nn::SetNumThreads(config.threads);  // LibTorch's and OpenBLAS's own pool
  torch::manual_seed(SplitSeed(rank_seed, kTorchSeed));
  env = env::MakeEnv(config.env);
  const AgentDims dims{env->ObsDim(), env->GoalDim(), env->ActionDim()};
  agent = std::make_unique<Agent>(config, dims, EnvReward(*env), world);
  buffer = std::make_unique<rl::ReplayBuffer>(dims.obs, dims.goal, dims.action,
                                              env->MaxEpisodeSteps(), config.buffer_episodes,
                                              SplitSeed(rank_seed, kPolicyBuffer));
}

struct Trainer::Impl : RunState {
  fs::path run_dir;
  std::unique_ptr<RunLock> lock;  // held for the trainer's life: one writer per run

  // `held` is rank 0's lock (null on the other ranks)
  Impl(const TrainConfig& c, fs::path dir, std::unique_ptr<RunLock> held, Collective* world)
      : RunState(c, world), run_dir(std::move(dir)), lock(std::move(held)) {}

  fs::path DemosDir() const { return run_dir / "demos"; }

  // a new run's files on rank 0, in order: its id, the demos, the first checkpoint, then
  // progress.csv's header, run.json and last config.json (a directory with config.json is a run
  // that --resume can open)
  void WriteFirstFiles(const std::string& command) {
    run_id = NewRunId();
    fs::create_directories(run_dir / "rewards");
    if (config.UsesDemos()) {
      PrepareDemos();
      LoadExpertBuffer(true);
    }
    SaveCheckpoint(*this, run_dir);
    WriteProgress();  // the header alone: no epoch yet
    WriteJsonFile(run_dir / "run.json",
                  Versioned(Json{{"run_id", run_id},
                                 {"commit", BuildCommit()},
                                 {"command", command},
                                 {"blas_core", nn::BlasCore()},
                                 {"bf16_products", nn::Bf16ProductPath().text}},
                            RunFileFormat()));
    WriteJsonFile(run_dir / "config.json", config.ToFileJson());
  }

  // progress.csv: one row per epoch this trainer's state holds (rank 0 writes it)
  void WriteProgress() const { WriteCsv(run_dir / "progress.csv", ProgressColumns(), rows); }

  // the demonstrations: recorded with the task's expert, or read from config.demos (the same on
  // every rank; rank 0 writes them into the run)
  void PrepareDemos() {
    train::Demos recorded;
    if (config.demos.empty()) {
      recorded = RecordDemos(*env, config.num_demos, SplitSeed(config.seed, kDemoEpisodes));
    } else {
      recorded.episodes = ReadDemoEpisodes(config.demos, *env);
      recorded.info = DatasetInfoFor(*env, expert::MakeExpert(*env)->Name());
      config.num_demos = static_cast<int>(recorded.episodes.size());
    }
    demos = recorded.episodes;
    if (rank == 0) data::WriteDataset(DemosDir(), recorded.info, demos);
  }

  // the expert buffer, relabelled like policy data; demos also seed the normalisers
  void LoadExpertBuffer(bool update_normalisers) {
    expert_buffer = std::make_unique<rl::ReplayBuffer>(
        env->ObsDim(), env->GoalDim(), env->ActionDim(), env->MaxEpisodeSteps(),
        static_cast<int>(demos.size()), SplitSeed(rank_seed, kExpertBuffer));
    for (const data::Episode& e : demos) {
      StoreEpisode(e, *expert_buffer);
      if (update_normalisers) agent->UpdateNormalisers(e, norm_rng);
    }
  }

  bool TrajectoryEpoch(int e) const {
    if (config.trajectory_epochs.empty()) {
      return e == 1 || e == (config.epochs + 1) / 2 || e == config.epochs;
    }
    return std::find(config.trajectory_epochs.begin(), config.trajectory_epochs.end(), e) !=
           config.trajectory_epochs.end();
  }

  // the per-epoch evaluation: test episodes (split round-robin over the ranks, the same goals as
  // one process's), then on rank 0 the D samples, trajectories and counterfactual quality
  void EvaluateEpoch(Metrics& row) {
    std::vector<data::Episode> tests;
    {
      ScopedPhase phase("epoch/test_episodes");
      const uint64_t seed = SplitSeed(SplitSeed(config.seed, kTestEpisodes), epoch);
      for (int i = 0; i < config.test_episodes; ++i) {
        if (RankOwns(i, world))
          tests.push_back(RunEpisode(*env, agent->Policy(), SplitSeed(seed, i)));
      }
    }
    row["test/success_rate"] =
        SumOverRanks(static_cast<double>(Successes(tests)), world) / config.test_episodes;
    if (!expert_buffer || rank != 0) return;
    ScopedPhase phase("epoch/probes");
    const RewardSamples samples =
        agent->SampleRewards(*buffer, *expert_buffer, config.reward_samples, log_rng);
    AppendRewardSamples(run_dir / "rewards" / "samples.csv.gz", epoch, samples);
    SetMeanStd(row, "gail/d_expert", samples.expert);
    SetMeanStd(row, "gail/d_policy", samples.policy);
    SetMeanStd(row, "gail/d_cf", samples.counterfactual);
    if (TrajectoryEpoch(epoch)) {
      std::map<std::string, std::vector<float>> by_kind{
          {"expert", agent->EpisodeRewards(demos[0])}};
      for (const data::Episode& e : tests) {
        const std::string kind = e.FinalSuccess() ? "success" : "failure";
        if (!by_kind.count(kind)) by_kind[kind] = agent->EpisodeRewards(e);
      }
      WriteTrajectoryRewards(
          run_dir / "rewards" / ("trajectories_epoch_" + std::to_string(epoch) + ".csv"), by_kind);
    }
    // counterfactual quality against the scripted expert (its Slide rule is the plain striker)
    const CounterfactualQuality q =
        agent->MeasureCounterfactuals(*expert_buffer, config.reward_samples, log_rng);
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
              SaveCheckpoint(*this, run_dir);
              if (rank == 0) WriteProgress();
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
// A run goes only into a new or empty directory (nothing a user owns is touched), or over an
// unfinished start of cfgail's own (its marker file and no config.json: killed before its first
// checkpoint was complete); checked again once this process holds the directory's lock.
void CheckStartable(const fs::path& run_dir) {
  const fs::path marker = run_dir / kStartMarker;
  if (fs::exists(run_dir / "config.json")) {
    throw Error(run_dir.string() + ": already holds a run; continue it with --resume " +
                run_dir.string() + " or choose another --run");
  }
  // a start killed while writing its marker leaves only the marker's staging file
  RemoveStaleStaging(marker, StagingScope::kDeadProcesses);
  for (const fs::path& p : Entries(run_dir)) {
    if (p.filename() == ".lock" && !IsRunLockFile(p)) {
      throw Error(run_dir.string() +
                  ": holds a .lock that is not a cfgail run lock: choose a "
                  "new or empty --run directory");
    }
    // an unfinished start's own entries are its to remove, any other is the user's
    if (p.filename() != ".lock" && !(fs::exists(marker) && IsStartEntry(p.filename()))) {
      throw Error(run_dir.string() + ": not empty and not a cfgail run (no config.json; holds " +
                  p.filename().string() + "): choose a new or empty --run directory");
    }
  }
}

// the outermost folder that creating `run_dir` creates (run_dir itself if its parent exists)
fs::path OutermostNewFolder(const fs::path& run_dir) {
  fs::path created = run_dir;
  while (!created.parent_path().empty() && created.parent_path() != created &&
         !fs::exists(created.parent_path())) {
    created = created.parent_path();
  }
  return created;
}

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
  if (RankOf(world) > 0) {
    // another rank: its own state and its part of the first checkpoint; rank 0 does the rest
    auto impl = std::make_unique<Impl>(config, run_dir, nullptr, world);
    if (impl->config.UsesDemos()) {
      impl->PrepareDemos();
      impl->LoadExpertBuffer(true);
    }
    SaveCheckpoint(*impl, run_dir);
    return std::unique_ptr<Trainer>(new Trainer(std::move(impl)));
  }
  const fs::path marker = run_dir / kStartMarker;
  CheckStartable(run_dir);
  const fs::path created = OutermostNewFolder(run_dir);  // removed again if the start fails
  const bool existed = fs::exists(run_dir);
  const bool lock_existed = fs::exists(run_dir / ".lock");
  fs::create_directories(run_dir);
  std::unique_ptr<Impl> impl;
  bool ours = false;  // this process holds the lock and has marked the folder
  try {
    auto lock = std::make_unique<RunLock>(run_dir);
    CheckStartable(run_dir);
    // an unfinished start's files go; the marker says the folder is this start's until config.json
    RemoveWhatAStartWrites(run_dir);
    WriteFileAtomic(marker, "a cfgail run being started (no config.json yet)\n");
    ours = true;
    impl = std::make_unique<Impl>(config, run_dir, std::move(lock), world);
    impl->WriteFirstFiles(command);
    fs::remove(marker);
  } catch (...) {
    // a start that fails (bad demos, a full disk, another process) leaves no run behind: what it
    // wrote goes, then the folders it created while they are empty (another's files stay)
    std::error_code ignored;
    if (ours) {
      RemoveWhatAStartWrites(run_dir);
      if (!lock_existed) fs::remove(run_dir / ".lock", ignored);
    }
    if (!existed && ours) {
      for (fs::path p = run_dir; fs::remove(p, ignored) && p != created; p = p.parent_path()) {
      }
    }
    throw;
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
  if (!fs::exists(run_dir / "config.json")) {
    throw Error(run_dir.string() + ": not a cfgail run (no config.json)");
  }
  TrainConfig config = TrainConfig::FromJson(ReadJsonFile(run_dir / "config.json"));
  if (to_train) CheckRanks(run_dir, config.ranks, world);
  CheckFitsMemory(config);
  std::unique_ptr<RunLock> lock;
  if (RankOf(world) == 0) {
    lock = std::make_unique<RunLock>(run_dir, mode);
    // staging left by a killed process of this run (a writer holds the lock alone: no other
    // writes; a reader leaves the run as it is)
    if (mode == LockMode::kWrite) {
      RemoveStaleStagingIn(run_dir, StagingScope::kAll);
      RemoveStaleStagingIn(run_dir / "rewards", StagingScope::kAll);
    }
  }
  if (epochs > 0) config.epochs = std::max(config.epochs, epochs);
  auto impl = std::make_unique<Impl>(config, run_dir, std::move(lock), world);
  // everything read and checked before anything is written
  if (impl->rank == 0) {
    impl->run_id = ReadRunId(run_dir / "run.json");
    if (to_train) CheckRewardSamples(run_dir / "rewards" / "samples.csv.gz");
  }
  if (config.UsesDemos()) {
    impl->demos = ReadDemoEpisodes(impl->DemosDir(), *impl->env);
    impl->LoadExpertBuffer(false);
  }
  LoadCheckpoint(*impl, run_dir, config.ranks);
  if (to_train && impl->rank == 0) {
    // progress.csv from the checkpoint's rows: a process killed after promoting its checkpoint
    // but before writing progress.csv left the file one epoch short
    impl->WriteProgress();
    if (epochs > 0) WriteJsonFile(run_dir / "config.json", impl->config.ToFileJson());
  }
  return std::unique_ptr<Trainer>(new Trainer(std::move(impl)));
}

std::string Trainer::RecordResume(const std::string& command) {
  // run.json keeps the first call's commit, command and BLAS core; each resume appends its own
  if (impl_->rank != 0) return "";
  const fs::path path = impl_->run_dir / "run.json";
  Json run = ReadRunFile(path);  // as Load read it
  // the core the run last trained on: the last resume's, else the first call's ("" in runs
  // from before run.json recorded it)
  const bool resumed = run.contains("resumes") && !run["resumes"].empty();
  const std::string before =
      JsonGet<std::string>(resumed ? run["resumes"].back() : run, "blas_core", path.string());
  const std::string now = nn::BlasCore();
  run["resumes"].push_back(Json{{"commit", BuildCommit()},
                                {"command", command},
                                {"from_epoch", impl_->epoch},
                                {"blas_core", now},
                                {"bf16_products", nn::Bf16ProductPath().text}});
  WriteJsonFile(path, Versioned(run, RunFileFormat()));
  if (before.empty() || before == now) return "";
  return path.string() + ": the run trained on OpenBLAS core " + before + ", this process uses " +
         now + ", so from epoch " + std::to_string(impl_->epoch) +
         " it will not match an uninterrupted run bit for bit (OPENBLAS_CORETYPE=" + before +
         " picks that core where the CPU has its instructions)";
}

void Trainer::Train(int stop_after, bool quiet) {
  Impl& t = *impl_;
  CheckRanks(t.run_dir, t.config.ranks, t.world);
  const int last =
      stop_after > 0 ? std::min(t.config.epochs, t.epoch + stop_after) : t.config.epochs;
  ProgressLine progress("cycle", static_cast<long>(last - t.epoch) * t.config.cycles);
  const bool show = !quiet && t.rank == 0;
  RunAlgorithm1(t, last, t.Hooks(), show ? &progress : nullptr);
  if (show) progress.Finish();
}

int Trainer::EpochsDone() const { return impl_->epoch; }
const TrainConfig& Trainer::Config() const { return impl_->config; }
double Trainer::LastTestSuccess() const {
  return impl_->rows.empty() ? 0.0 : impl_->rows.back().at("test/success_rate");
}

expert::Policy& Trainer::Policy() { return impl_->agent->Policy(); }

std::vector<data::Episode> Trainer::TestEpisodes(int episodes, uint64_t seed) {
  return RunEpisodes(*impl_->env, impl_->agent->Policy(), episodes, seed);
}

double Trainer::Evaluate(int episodes, uint64_t seed) {
  return SuccessRate(TestEpisodes(episodes, seed));
}

std::vector<float> Trainer::EpisodeRewards(const data::Episode& episode) {
  return impl_->agent->EpisodeRewards(episode);
}

const std::vector<data::Episode>& Trainer::Demos() const { return impl_->demos; }

Metrics Trainer::RefitDiscriminator(const gail::DiscriminatorConfig& config, int cycles,
                                    uint64_t seed) {
  Impl& t = *impl_;
  if (!t.expert_buffer) {
    throw Error(t.run_dir.string() + ": method " + MethodName(t.config.method) +
                " has no discriminator to refit");
  }
  if (cycles <= 0) throw Error("refit cycles must be positive, got " + std::to_string(cycles));
  torch::manual_seed(SplitSeed(seed, kTorchSeed));
  t.buffer->Reseed(SplitSeed(seed, kPolicyBuffer));
  t.expert_buffer->Reseed(SplitSeed(seed, kExpertBuffer));
  Rng cf_rng(SplitSeed(seed, kCounterfactuals));
  t.agent->ResetDiscriminator(config);
  Metrics last;
  for (int k = 0; k < cycles; ++k) {
    last = t.agent->UpdateDiscriminator(*t.buffer, t.expert_buffer.get(), cf_rng);
  }
  return last;
}

}  // namespace cfgail::train
