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
#include "cfgail/train/algorithm.h"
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

  Impl(const TrainConfig& c, fs::path dir) : RunState(c), run_dir(std::move(dir)) {}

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
        {"scm_pretrained", scm_pretrained},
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
    // checkpoints from before this key were all written after the pretraining
    scm_pretrained = state.value("scm_pretrained", true);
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
              SaveCheckpoint();
              WriteCsv(run_dir / "progress.csv", ProgressColumns(), rows);
            }};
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
    }
    // the first checkpoint before config.json: a directory with config.json is a run that
    // --resume can open
    impl->SaveCheckpoint();
    WriteCsv(run_dir / "progress.csv", ProgressColumns(), {});
    WriteJsonFile(run_dir / "run.json", Json{{"commit", BuildCommit()},
                                             {"command", command},
                                             {"blas_core", nn::BlasCore()}});
    WriteJsonFile(run_dir / "config.json", impl->config.ToJson());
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
  RunAlgorithm1(t, last, t.Hooks(), quiet ? nullptr : &progress);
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
