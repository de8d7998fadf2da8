#include "cfgail/train/trainer.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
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
#include "cfgail/train/checkpoint.h"
#include "cfgail/train/build_commit.h"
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

// In a run directory from a start's first write until its config.json: the folder is cfgail's.
constexpr const char* kStartMarker = ".cfgail-starting";

}  // namespace

const std::vector<std::string>& ProgressColumns() {
  static const std::vector<std::string> columns = {
      "epoch", "env_steps", "episodes", "wall_s", "test/success_rate", "train/success_rate",
      "time/updates_per_s", "losses/critic", "losses/actor", "losses/q_mean", "losses/bc",
      "train/reward_mean", "gail/loss", "gail/accuracy", "gail/grad_penalty",
      "gail/d_expert_mean", "gail/d_expert_std", "gail/d_policy_mean", "gail/d_policy_std",
      "gail/d_cf_mean", "gail/d_cf_std", "scm/u_recon", "scm/u_kl", "scm/m_recon", "scm/m_kl",
      "cf/err_cf", "cf/err_plain", "cf/err_random"};
  return columns;
}

RunState::RunState(const TrainConfig& c)
    : config(c),
      explore_rng(SplitSeed(c.seed, kExploration)),
      cf_rng(SplitSeed(c.seed, kCounterfactuals)),
      norm_rng(SplitSeed(c.seed, kNormaliser)),
      log_rng(SplitSeed(c.seed, kLogging)) {
  config.Validate();
  nn::SetNumThreads(config.threads);  // LibTorch's and OpenBLAS's own pool
  torch::manual_seed(SplitSeed(config.seed, kTorchSeed));
  env = env::MakeEnv(config.env);
  const AgentDims dims{env->ObsDim(), env->GoalDim(), env->ActionDim()};
  const env::GoalEnv* env_ptr = env.get();
  // HER's reward for relabelled goals: the environment's own ComputeReward
  rl::RewardFn reward = [env_ptr](const float* achieved, const float* goal, int n, float* out) {
    const int gd = env_ptr->GoalDim();
    std::vector<double> a(achieved, achieved + n * gd), g(goal, goal + n * gd), r(n);
    env_ptr->ComputeReward(a.data(), g.data(), n, r.data());
    for (int i = 0; i < n; ++i) out[i] = static_cast<float>(r[i]);
  };
  agent = std::make_unique<Agent>(config, dims, reward);
  buffer = std::make_unique<rl::ReplayBuffer>(dims.obs, dims.goal, dims.action,
                                              env->MaxEpisodeSteps(), config.buffer_episodes,
                                              SplitSeed(config.seed, kPolicyBuffer));
}

struct Trainer::Impl : RunState {
  fs::path run_dir;
  std::unique_ptr<RunLock> lock;  // held for the trainer's life: one writer per run

  Impl(const TrainConfig& c, fs::path dir, std::unique_ptr<RunLock> held)
      : RunState(c), run_dir(std::move(dir)), lock(std::move(held)) {}

  fs::path DemosDir() const { return run_dir / "demos"; }

  // the demonstrations: recorded with the task's expert, or read from config.demos
  void PrepareDemos() {
    train::Demos recorded;
    if (config.demos.empty()) {
      recorded = RecordDemos(*env, config.num_demos, SplitSeed(config.seed, kDemoEpisodes));
    } else {
      recorded.episodes = data::ReadDataset(config.demos, config.env).episodes;
      recorded.info = DatasetInfoFor(*env, expert::MakeExpert(*env)->Name());
      config.num_demos = static_cast<int>(recorded.episodes.size());
    }
    demos = recorded.episodes;
    data::WriteDataset(DemosDir(), recorded.info, demos);
  }

  // the expert buffer, relabelled like policy data; demos also seed the normalisers
  void LoadExpertBuffer(bool update_normalisers) {
    expert_buffer = std::make_unique<rl::ReplayBuffer>(
        env->ObsDim(), env->GoalDim(), env->ActionDim(), env->MaxEpisodeSteps(),
        static_cast<int>(demos.size()), SplitSeed(config.seed, kExpertBuffer));
    for (const data::Episode& e : demos) {
      if (e.Steps() != env->MaxEpisodeSteps()) {
        throw Error(DemosDir().string() + ": demo episodes must have " +
                    std::to_string(env->MaxEpisodeSteps()) + " steps, got " +
                    std::to_string(e.Steps()));
      }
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

  // the per-epoch evaluation: test episodes, D samples, trajectories, counterfactual quality
  void EvaluateEpoch(Metrics& row) {
    std::vector<data::Episode> tests;
    {
      ScopedPhase phase("epoch/test_episodes");
      tests = RunEpisodes(*env, agent->Policy(), config.test_episodes,
                          SplitSeed(SplitSeed(config.seed, kTestEpisodes), epoch));
    }
    row["test/success_rate"] = SuccessRate(tests);
    if (!expert_buffer) return;
    ScopedPhase phase("epoch/probes");
    const RewardSamples samples =
        agent->SampleRewards(*buffer, *expert_buffer, config.reward_samples, log_rng);
    AppendRewardSamples(run_dir / "rewards" / "samples.csv.gz", epoch, samples);
    SetMeanStd(row, "gail/d_expert", samples.expert);
    SetMeanStd(row, "gail/d_policy", samples.policy);
    SetMeanStd(row, "gail/d_cf", samples.counterfactual);
    if (TrajectoryEpoch(epoch)) {
      std::map<std::string, std::vector<float>> by_kind{{"expert", agent->EpisodeRewards(demos[0])}};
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
              WriteCsv(run_dir / "progress.csv", ProgressColumns(), rows);
            }};
  }
};

Trainer::Trainer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Trainer::~Trainer() = default;

std::unique_ptr<Trainer> Trainer::Create(const TrainConfig& config, const fs::path& run_dir,
                                         const std::string& command) {
  // a run goes only into a new or empty directory (nothing a user owns is touched), or over an
  // unfinished start of cfgail's own (its marker file and no config.json: killed before its first
  // checkpoint was complete); checked again once this process holds the directory's lock
  const fs::path marker = run_dir / kStartMarker;
  auto check_empty = [&run_dir, &marker] {
    if (fs::exists(run_dir / "config.json")) {
      throw Error(run_dir.string() + ": already holds a run; continue it with --resume " +
                  run_dir.string() + " or choose another --run");
    }
    if (fs::exists(marker)) return;
    // a start killed while writing its marker leaves only the marker's staging file
    RemoveStaleStaging(marker, StagingScope::kDeadProcesses);
    for (const fs::path& p : Entries(run_dir)) {
      if (p.filename() != ".lock") {
        throw Error(run_dir.string() + ": not empty and not a cfgail run (no config.json; holds " +
                    p.filename().string() + "): choose a new or empty --run directory");
      }
    }
  };
  check_empty();
  // the outermost folder this start creates, removed again if it fails
  fs::path created = run_dir;
  while (!created.parent_path().empty() && created.parent_path() != created &&
         !fs::exists(created.parent_path())) {
    created = created.parent_path();
  }
  const bool existed = fs::exists(run_dir);
  fs::create_directories(run_dir);
  std::unique_ptr<Impl> impl;
  bool ours = false;  // this process holds the lock and has marked the folder
  try {
    auto lock = std::make_unique<RunLock>(run_dir);
    check_empty();
    // an unfinished start's files go; the marker says the folder is this start's until config.json
    for (const fs::path& p : Entries(run_dir)) {
      if (p.filename() != ".lock") fs::remove_all(p);
    }
    WriteFileAtomic(marker, "a cfgail run being started (no config.json yet)\n");
    ours = true;
    impl = std::make_unique<Impl>(config, run_dir, std::move(lock));
    fs::create_directories(run_dir / "rewards");
    if (impl->config.UsesDemos()) {
      impl->PrepareDemos();
      impl->LoadExpertBuffer(true);
    }
    // the first checkpoint before config.json: a directory with config.json is a run that
    // --resume can open
    SaveCheckpoint(*impl, run_dir);
    WriteCsv(run_dir / "progress.csv", ProgressColumns(), {});
    WriteJsonFile(run_dir / "run.json", Json{{"commit", BuildCommit()},
                                             {"command", command},
                                             {"blas_core", nn::BlasCore()}});
    WriteJsonFile(run_dir / "config.json", impl->config.ToJson());
    fs::remove(marker);
  } catch (...) {
    // a start that fails (bad demos, a full disk, another process) leaves no run behind: what it
    // wrote into the directory, which was empty, goes
    std::error_code ignored;
    if (ours) {
      for (const fs::path& p : Entries(run_dir)) fs::remove_all(p, ignored);
    }
    if (!existed && ours) fs::remove_all(created, ignored);
    throw;
  }
  return std::unique_ptr<Trainer>(new Trainer(std::move(impl)));
}

std::unique_ptr<Trainer> Trainer::Resume(const fs::path& run_dir, int epochs) {
  if (!fs::exists(run_dir / "config.json")) {
    throw Error(run_dir.string() + ": not a cfgail run (no config.json)");
  }
  auto lock = std::make_unique<RunLock>(run_dir);
  // staging left by a killed process of this run (this one holds the lock: no other writes)
  for (const char* name : {"checkpoint", "progress.csv", "config.json", "run.json"}) {
    RemoveStaleStaging(run_dir / name, StagingScope::kAll);
  }
  TrainConfig config = TrainConfig::FromJson(ReadJsonFile(run_dir / "config.json"));
  if (epochs > 0) config.epochs = std::max(config.epochs, epochs);
  auto impl = std::make_unique<Impl>(config, run_dir, std::move(lock));
  if (config.UsesDemos()) {
    impl->demos = data::ReadDataset(impl->DemosDir(), config.env).episodes;
    impl->LoadExpertBuffer(false);
  }
  LoadCheckpoint(*impl, run_dir);
  if (epochs > 0) WriteJsonFile(run_dir / "config.json", impl->config.ToJson());
  return std::unique_ptr<Trainer>(new Trainer(std::move(impl)));
}

std::string Trainer::RecordResume(const std::string& command) {
  // run.json keeps the first call's commit, command and BLAS core; each resume appends its own
  const fs::path path = impl_->run_dir / "run.json";
  Json run = fs::exists(path) ? ReadJsonFile(path) : Json::object();
  // the core the run last trained on: the last resume's, else the first call's (none in runs
  // from before run.json recorded it)
  const bool resumed = run.contains("resumes") && !run["resumes"].empty();
  const std::string before = (resumed ? run["resumes"].back() : run).value("blas_core", "");
  const std::string now = nn::BlasCore();
  run["resumes"].push_back(Json{{"commit", BuildCommit()},
                                {"command", command},
                                {"from_epoch", impl_->epoch},
                                {"blas_core", now}});
  WriteJsonFile(path, run);
  if (before.empty() || before == now) return "";
  return path.string() + ": the run trained on OpenBLAS core " + before + ", this process uses " +
         now + ", so from epoch " + std::to_string(impl_->epoch) +
         " it will not match an uninterrupted run bit for bit (OPENBLAS_CORETYPE=" + before +
         " picks that core where the CPU has its instructions)";
}

void Trainer::Train(int stop_after, bool quiet) {
  Impl& t = *impl_;
  const int last = stop_after > 0 ? std::min(t.config.epochs, t.epoch + stop_after) : t.config.epochs;
  ProgressLine progress("cycle", static_cast<long>(last - t.epoch) * t.config.cycles);
  RunAlgorithm1(t, last, t.Hooks(), quiet ? nullptr : &progress);
  if (!quiet) progress.Finish();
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
