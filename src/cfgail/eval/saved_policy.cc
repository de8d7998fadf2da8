#include "cfgail/eval/saved_policy.h"

#include "cfgail/core/error.h"
#include "cfgail/core/json.h"
#include "cfgail/nn/blas.h"
#include "cfgail/run/checkpoint.h"
#include "cfgail/run/run_directory.h"
#include "cfgail/run/run_files.h"
#include "cfgail/train/rollout.h"

namespace cfgail::eval {
using train::MakeAgent;
using train::ReadDemoEpisodes;
using train::RunEpisodes;
using train::TrainConfig;

std::unique_ptr<SavedPolicy> SavedPolicy::Load(const std::filesystem::path& run_dir,
                                               LockMode mode) {
  run::CheckIsRun(run_dir);
  std::unique_ptr<SavedPolicy> p(new SavedPolicy());
  p->run_dir_ = run_dir;
  p->lock_ = run::LockRun(run_dir, mode);
  p->config_ = TrainConfig::FromJson(ReadJsonFile(run_dir / "config.json"));
  p->config_.Validate();
  nn::SetNumThreads(p->config_.threads);  // as the run's own processes act
  p->env_ = env::MakeEnv(p->config_.env);
  p->agent_ = MakeAgent(p->config_, *p->env_);
  p->epoch_ = run::LoadAgent(*p->agent_, run_dir, run::ReadRunId(run_dir / "run.json"));
  return p;
}

std::vector<data::Episode> SavedPolicy::TestEpisodes(int count, uint64_t seed) {
  return RunEpisodes(*env_, Policy(), count, seed);
}

std::vector<data::Episode> SavedPolicy::Demos() const {
  if (!config_.UsesDemos()) return {};
  return ReadDemoEpisodes(run_dir_ / "demos", *env_);
}

}  // namespace cfgail::eval
