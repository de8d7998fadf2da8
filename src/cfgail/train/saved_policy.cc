#include "cfgail/train/saved_policy.h"

#include "cfgail/core/error.h"
#include "cfgail/core/json.h"
#include "cfgail/nn/blas.h"
#include "cfgail/train/checkpoint.h"
#include "cfgail/train/rollout.h"
#include "cfgail/train/run_files.h"

namespace cfgail::train {

std::unique_ptr<SavedPolicy> SavedPolicy::Load(const std::filesystem::path& run_dir,
                                               LockMode mode) {
  if (!std::filesystem::exists(run_dir / "config.json")) {
    throw Error(run_dir.string() + ": not a cfgail run (no config.json)");
  }
  std::unique_ptr<SavedPolicy> p(new SavedPolicy());
  p->run_dir_ = run_dir;
  p->lock_ = std::make_unique<RunLock>(run_dir, mode);
  p->config_ = TrainConfig::FromJson(ReadJsonFile(run_dir / "config.json"));
  p->config_.Validate();
  nn::SetNumThreads(p->config_.threads);  // as the run's own processes act
  p->env_ = env::MakeEnv(p->config_.env);
  const AgentDims dims{p->env_->ObsDim(), p->env_->GoalDim(), p->env_->ActionDim()};
  p->agent_ = std::make_unique<Agent>(p->config_, dims, EnvReward(*p->env_));
  p->epoch_ = LoadAgent(*p->agent_, run_dir, ReadRunId(run_dir / "run.json"));
  return p;
}

std::vector<data::Episode> SavedPolicy::TestEpisodes(int count, uint64_t seed) {
  return RunEpisodes(*env_, Policy(), count, seed);
}

std::vector<data::Episode> SavedPolicy::Demos() const {
  if (!config_.UsesDemos()) return {};
  return ReadDemoEpisodes(run_dir_ / "demos", *env_);
}

}  // namespace cfgail::train
