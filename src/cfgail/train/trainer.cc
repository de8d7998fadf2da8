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
#include "cfgail/core/progress.h"
#include "cfgail/core/rng.h"
#include "cfgail/data/minari_dataset.h"
#include "cfgail/env/goal_env.h"
#include "cfgail/expert/policy.h"
#include "cfgail/nn/blas.h"
#include "cfgail/nn/mlp.h"
#include "cfgail/rl/replay_buffer.h"
#include "cfgail/train/agent.h"
#include "cfgail/train/build_commit.h"
#include "cfgail/train/rollout.h"
#include "cfgail/train/run_files.h"

#ifndef CFGAIL_GIT_COMMIT
#define CFGAIL_GIT_COMMIT "unknown"
#endif

namespace cfgail::train {
namespace fs = std::filesystem;
namespace {

// one stream of the run seed per component, so each RNG is independent and reproducible
enum SeedStream : uint64_t {
  kTorchSeed = 1,
  kTrainEpisodes,
  kExploration,
  kPolicyBuffer,
  kExpertBuffer,
  kDemoEpisodes,
  kTestEpisodes,
  kCounterfactuals,
  kNormaliser,
  kLogging,
};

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

// hex text of a tensor's bytes (the torch generator state) and back
std::string ToHex(const torch::Tensor& bytes) {
  const torch::Tensor c = bytes.contiguous();
  const auto* p = c.data_ptr<uint8_t>();
  std::string out;
  char buf[3];
  for (int64_t i = 0; i < c.numel(); ++i) std::snprintf(buf, sizeof(buf), "%02x", p[i]), out += buf;
  return out;
}

torch::Tensor FromHex(const std::string& hex) {
  torch::Tensor t = torch::empty({static_cast<int64_t>(hex.size() / 2)}, torch::kUInt8);
  auto* p = t.data_ptr<uint8_t>();
  for (size_t i = 0; i + 1 < hex.size(); i += 2) p[i / 2] = std::stoi(hex.substr(i, 2), nullptr, 16);
  return t;
}

std::string FormatRate(double rate) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%.2f", rate);
  return buf;
}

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

struct Trainer::Impl {
  TrainConfig config;
  fs::path run_dir;
  std::unique_ptr<env::GoalEnv> env;
  std::unique_ptr<expert::Policy> expert;
  std::vector<data::Episode> demos;
  std::unique_ptr<Agent> agent;
  std::unique_ptr<rl::ReplayBuffer> buffer, expert_buffer;
  Rng explore_rng, cf_rng, norm_rng, log_rng;
  int epoch = 0;
  long episodes = 0, env_steps = 0;
  double wall_s = 0.0;
  std::vector<Metrics> rows;

  explicit Impl(const TrainConfig& c, fs::path dir)
      : config(c),
        run_dir(std::move(dir)),
        explore_rng(SplitSeed(c.seed, kExploration)),
        cf_rng(SplitSeed(c.seed, kCounterfactuals)),
        norm_rng(SplitSeed(c.seed, kNormaliser)),
        log_rng(SplitSeed(c.seed, kLogging)) {
    config.Validate();
    nn::SetNumThreads(config.threads);  // LibTorch's and OpenBLAS's own pool
    torch::manual_seed(SplitSeed(config.seed, kTorchSeed));
    env = env::MakeEnv(config.env);
    expert = expert::MakeExpert(*env);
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

  fs::path DemosDir() const { return run_dir / "demos"; }

  // the demonstrations: recorded with the task's expert, or read from config.demos
  void PrepareDemos() {
    if (config.demos.empty()) {
      demos = RunEpisodes(*env, *expert, config.num_demos, SplitSeed(config.seed, kDemoEpisodes));
    } else {
      demos = data::ReadDataset(config.demos, config.env).episodes;
      config.num_demos = static_cast<int>(demos.size());
    }
    data::WriteDataset(DemosDir(), DatasetInfoFor(*env, expert->Name()), demos);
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

  // checkpoint/: agent, buffers, RNGs, counters and progress rows, staged then renamed
  void SaveCheckpoint() {
    const fs::path target = run_dir / "checkpoint";
    const fs::path stage = TempSibling(target);
    fs::create_directories(stage);
    agent->Save(stage);
    buffer->Save((stage / "buffer.bin").string());
    if (expert_buffer) expert_buffer->Save((stage / "expert_buffer.bin").string());
    Json rows_json = Json::array();
    for (const Metrics& r : rows) rows_json.push_back(r);
    const Json state = {
        {"epoch", epoch}, {"episodes", episodes}, {"env_steps", env_steps}, {"wall_s", wall_s},
        {"explore_rng", explore_rng.State()}, {"cf_rng", cf_rng.State()},
        {"norm_rng", norm_rng.State()}, {"log_rng", log_rng.State()},
        {"torch_rng", ToHex(at::detail::getDefaultCPUGenerator().get_state())},
        {"rows", rows_json}};
    WriteJsonFile(stage / "state.json", state);
    ReplaceWith(stage, target);
  }

  void LoadCheckpoint() {
    const fs::path dir = run_dir / "checkpoint";
    const std::string where = (dir / "state.json").string();
    const Json state = ReadJsonFile(dir / "state.json");
    agent->Load(dir);
    buffer->Load((dir / "buffer.bin").string());
    if (expert_buffer) expert_buffer->Load((dir / "expert_buffer.bin").string());
    epoch = JsonGet<int>(state, "epoch", where);
    episodes = JsonGet<long>(state, "episodes", where);
    env_steps = JsonGet<long>(state, "env_steps", where);
    wall_s = JsonGet<double>(state, "wall_s", where);
    explore_rng.SetState(JsonGet<std::string>(state, "explore_rng", where));
    cf_rng.SetState(JsonGet<std::string>(state, "cf_rng", where));
    norm_rng.SetState(JsonGet<std::string>(state, "norm_rng", where));
    log_rng.SetState(JsonGet<std::string>(state, "log_rng", where));
    at::Generator generator = at::detail::getDefaultCPUGenerator();  // a handle to the global one
    generator.set_state(FromHex(JsonGet<std::string>(state, "torch_rng", where)));
    rows.clear();
    for (const Json& r : JsonGet<Json>(state, "rows", where)) rows.push_back(r.get<Metrics>());
    if (epoch < 0 || epoch > config.epochs || static_cast<int>(rows.size()) != epoch) {
      throw Error(where + ": epoch " + std::to_string(epoch) + " does not match " +
                  std::to_string(rows.size()) + " progress rows and " +
                  std::to_string(config.epochs) + " configured epochs");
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
    const std::vector<data::Episode> tests =
        RunEpisodes(*env, agent->Policy(), config.test_episodes,
                    SplitSeed(SplitSeed(config.seed, kTestEpisodes), epoch));
    row["test/success_rate"] = SuccessRate(tests);
    if (!expert_buffer) return;
    const RewardSamples samples =
        agent->SampleRewards(*buffer, *expert_buffer, config.reward_samples, log_rng);
    WriteRewardSamples(run_dir / "rewards" / ("epoch_" + std::to_string(epoch) + ".csv"), samples);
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
    const int compared_dims = config.env == "FetchPickAndPlace" ? 4 : 3;
    const CounterfactualQuality q = agent->MeasureCounterfactuals(
        *expert_buffer, config.reward_samples, log_rng, compared_dims,
        [this](const env::GoalObservation& obs) { return expert::ExpertAction(config.env, obs); });
    if (config.GetMethod() == Method::kCfGoalGail) row["cf/err_cf"] = q.cf;
    row["cf/err_plain"] = q.plain;
    row["cf/err_random"] = q.random;
  }

  void RunEpoch(ProgressLine* progress, long cycles_before) {
    ExplorationPolicy explorer(agent->Policy(), config.noise_eps, config.random_eps, explore_rng);
    const auto start = std::chrono::steady_clock::now();
    double update_s = 0.0;
    int train_successes = 0;
    MetricMeans means;
    ++epoch;
    for (int cycle = 0; cycle < config.cycles; ++cycle) {
      // interaction with the environment (Algorithm 1), then the cycle's updates
      for (int k = 0; k < config.episodes_per_cycle; ++k) {
        const data::Episode e = RunEpisode(
            *env, explorer, SplitSeed(SplitSeed(config.seed, kTrainEpisodes), episodes++));
        StoreEpisode(e, *buffer);
        agent->UpdateNormalisers(e, norm_rng);
        env_steps += e.Steps();
        train_successes += e.FinalSuccess();
      }
      const auto update_start = std::chrono::steady_clock::now();
      means.Add(agent->TrainCycle(*buffer, expert_buffer.get(), cf_rng));
      update_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - update_start)
                      .count();
      const double ups = (cycle + 1) * config.updates_per_cycle / std::max(update_s, 1e-9);
      char extra[160];
      std::snprintf(extra, sizeof(extra), "epoch %d/%d  env steps %ld  %.0f updates/s  success %s",
                    epoch, config.epochs, env_steps, ups,
                    rows.empty() ? "-" : FormatRate(rows.back().at("test/success_rate")).c_str());
      if (progress) progress->Update(cycles_before + cycle + 1, extra);
    }
    Metrics row = means.Means();
    row["epoch"] = epoch;
    row["episodes"] = static_cast<double>(episodes);
    row["env_steps"] = static_cast<double>(env_steps);
    row["train/success_rate"] =
        static_cast<double>(train_successes) / (config.cycles * config.episodes_per_cycle);
    row["time/updates_per_s"] = config.cycles * config.updates_per_cycle / std::max(update_s, 1e-9);
    EvaluateEpoch(row);
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    row["wall_s"] = wall_s;
    rows.push_back(row);
    // checkpoint first: progress.csv never shows an epoch a resume would not have
    SaveCheckpoint();
    WriteCsv(run_dir / "progress.csv", ProgressColumns(), rows);
  }
};

Trainer::Trainer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Trainer::~Trainer() = default;

std::unique_ptr<Trainer> Trainer::Create(const TrainConfig& config, const fs::path& run_dir,
                                         const std::string& command) {
  if (fs::exists(run_dir / "config.json")) {
    throw Error(run_dir.string() + ": already holds a run; continue it with --resume " +
                run_dir.string() + " or choose another --run");
  }
  auto impl = std::make_unique<Impl>(config, run_dir);
  // a start that fails (missing or bad demos, NaN in them) leaves run_dir as it found it
  const bool existed = fs::exists(run_dir);
  const std::vector<fs::path> before = Entries(run_dir);
  try {
    fs::create_directories(run_dir / "rewards");
    if (impl->config.UsesDemos()) {
      impl->PrepareDemos();
      impl->LoadExpertBuffer(true);
      // Algorithm 1: SCM pretraining on D_E
      impl->agent->PretrainScm(*impl->expert_buffer);
    }
    WriteJsonFile(run_dir / "config.json", impl->config.ToJson());
    WriteJsonFile(run_dir / "run.json", Json{{"commit", BuildCommit()},
                                             {"command", command},
                                             {"blas_core", nn::BlasCore()}});
    impl->SaveCheckpoint();
    WriteCsv(run_dir / "progress.csv", ProgressColumns(), {});
  } catch (...) {
    std::error_code ignored;
    for (const fs::path& p : Entries(run_dir)) {
      if (std::find(before.begin(), before.end(), p) == before.end()) fs::remove_all(p, ignored);
    }
    if (!existed) fs::remove(run_dir, ignored);
    throw;
  }
  return std::unique_ptr<Trainer>(new Trainer(std::move(impl)));
}

std::unique_ptr<Trainer> Trainer::Resume(const fs::path& run_dir, int epochs) {
  if (!fs::exists(run_dir / "config.json")) {
    throw Error(run_dir.string() + ": not a cfgail run (no config.json)");
  }
  TrainConfig config = TrainConfig::FromJson(ReadJsonFile(run_dir / "config.json"));
  if (epochs > 0) config.epochs = std::max(config.epochs, epochs);
  auto impl = std::make_unique<Impl>(config, run_dir);
  if (config.UsesDemos()) {
    impl->demos = data::ReadDataset(impl->DemosDir(), config.env).episodes;
    impl->LoadExpertBuffer(false);
  }
  impl->LoadCheckpoint();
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
  const int first = t.epoch;
  while (t.epoch < last) {
    t.RunEpoch(quiet ? nullptr : &progress, static_cast<long>(t.epoch - first) * t.config.cycles);
  }
  if (!quiet) progress.Finish();
}

int Trainer::EpochsDone() const { return impl_->epoch; }
const TrainConfig& Trainer::Config() const { return impl_->config; }
double Trainer::LastTestSuccess() const {
  return impl_->rows.empty() ? 0.0 : impl_->rows.back().at("test/success_rate");
}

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
    throw Error(t.run_dir.string() + ": method " + t.config.method + " has no discriminator to refit");
  }
  if (cycles <= 0) throw Error("refit cycles must be positive, got " + std::to_string(cycles));
  torch::manual_seed(SplitSeed(seed, kTorchSeed));
  t.buffer->Reseed(SplitSeed(seed, kPolicyBuffer));
  t.expert_buffer->Reseed(SplitSeed(seed, kExpertBuffer));
  Rng cf_rng(SplitSeed(seed, kCounterfactuals));
  t.agent->ResetDiscriminator(config);
  Metrics last;
  for (int k = 0; k < cycles; ++k) {
    last = t.agent->UpdateDiscriminator(*t.buffer, *t.expert_buffer, cf_rng);
  }
  return last;
}

}  // namespace cfgail::train
