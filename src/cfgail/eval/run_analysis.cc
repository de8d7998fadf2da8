#include "cfgail/eval/run_analysis.h"

#include <algorithm>
#include <functional>

#include "cfgail/core/error.h"
#include "cfgail/core/files.h"
#include "cfgail/env/goal_env.h"
#include "cfgail/eval/eval_files.h"
#include "cfgail/eval/saved_policy.h"
#include "cfgail/run/run_files.h"
#include "cfgail/run/trainer.h"
#include "cfgail/train/rollout.h"

namespace cfgail::eval {
namespace fs = std::filesystem;
using run::MeanStd;
using run::Trainer;
using train::ApplyOverride;
using train::Metrics;
using train::SuccessRate;
using train::TrainConfig;
namespace {

// The goal-sensitivity probe: mean D along each demo (all steps, and the last kProbeEndSteps)
// with its own goal, then with the goal of each of `goal_sources` in its place. A D that rewards
// reaching the goal scores a demo lower under a goal it does not reach. `d_along` is D along an
// episode with its own goal ([T]).
using DAlong = std::function<std::vector<float>(const data::Episode&)>;
std::vector<GoalProbeRow> ProbeGoals(const std::vector<data::Episode>& demos, const DAlong& d_along,
                                     const std::vector<data::Episode>& goal_sources) {
  std::vector<GoalProbeRow> rows;
  auto probe = [&](int demo, int goal_episode, double shift, const data::Episode& e) {
    const std::vector<float> d = d_along(e);
    const std::vector<float> end(d.end() - std::min<long>(kProbeEndSteps, d.size()), d.end());
    rows.push_back({demo, goal_episode, shift, MeanStd(d).first, MeanStd(end).first});
  };
  for (size_t i = 0; i < demos.size(); ++i) {
    const data::Episode& demo = demos[i];
    const double* own = demo.desired_goals.data();
    probe(static_cast<int>(i), -1, 0.0, demo);
    for (size_t j = 0; j < goal_sources.size(); ++j) {
      const double* other = goal_sources[j].desired_goals.data();
      probe(static_cast<int>(i), static_cast<int>(j), env::GoalDistance(other, own, demo.goal_dim),
            WithDesiredGoal(demo, other));
    }
  }
  return rows;
}

// The goal probe over `goal_sources` written to `path`; its file and its two means as JSON
Json WriteProbe(const std::vector<data::Episode>& demos, const DAlong& d_along,
                const std::vector<data::Episode>& goal_sources, const fs::path& path) {
  const std::vector<GoalProbeRow> probe = ProbeGoals(demos, d_along, goal_sources);
  WriteGoalProbe(path, probe);
  std::vector<float> own, other;
  for (const GoalProbeRow& r : probe) (r.goal_episode < 0 ? own : other).push_back(r.d_mean);
  return Json{{"goal_probe", path.string()},
              {"d_demo_own_goal", MeanStd(own).first},
              {"d_demo_other_goals", MeanStd(other).first}};
}

}  // namespace

Json EvaluateRun(const fs::path& run_dir, int episodes, uint64_t seed, bool write_rewards) {
  if (episodes <= 0) throw Error("--episodes must be positive, got " + std::to_string(episodes));
  // the policy and D alone (no replay buffers), the run locked as a writer of its eval files
  std::unique_ptr<SavedPolicy> run = SavedPolicy::Load(run_dir, LockMode::kWrite);
  const std::vector<data::Episode> tests = run->TestEpisodes(episodes, seed);
  Json result = {{"run", run_dir.string()},
                 {"env", run->Config().env},
                 {"method", MethodName(run->Config().method)},
                 {"epoch", run->Epoch()},
                 {"episodes", episodes},
                 {"seed", seed},
                 {"success_rate", SuccessRate(tests)}};
  if (write_rewards && run->Config().UsesDemos()) {
    const DAlong d_along = [&](const data::Episode& e) { return run->EpisodeRewards(e); };
    std::vector<std::vector<float>> rewards;
    for (const data::Episode& e : tests) rewards.push_back(d_along(e));
    WriteEvalRewards(run_dir / "eval_rewards.csv", tests, rewards);
    result["rewards"] = (run_dir / "eval_rewards.csv").string();
    result.update(WriteProbe(run->Demos(), d_along, tests, run_dir / "eval_goal_probe.csv"));
  }
  WriteJsonFile(run_dir / "eval.json", result);
  return result;
}

Json RefitRun(const fs::path& run_dir, const fs::path& out_dir, const RefitOptions& options) {
  if (options.episodes <= 0) {
    throw Error("--episodes must be positive, got " + std::to_string(options.episodes));
  }
  for (const std::string& o : options.overrides) {
    if (o.rfind("discriminator.", 0) != 0) {
      throw Error("refit: --set changes discriminator.<key> only, got '" + o + "'");
    }
  }
  std::unique_ptr<Trainer> trainer = Trainer::Open(run_dir, LockMode::kRead);
  std::error_code unused;
  if (fs::exists(out_dir) && fs::equivalent(out_dir, run_dir, unused)) {
    throw Error("refit: --out must not be the run directory " + run_dir.string());
  }
  // the run's resolved config with D's keys changed
  Json changed = trainer->Config().ToJson();
  for (const std::string& o : options.overrides) ApplyOverride(changed, o);
  const TrainConfig config = TrainConfig::FromJson(changed);
  const Metrics last =
      trainer->RefitDiscriminator(config.discriminator, options.cycles, options.seed);
  const std::vector<data::Episode> tests =
      trainer->TestEpisodes(options.episodes, options.episode_seed);
  fs::create_directories(out_dir);
  Json result = {{"run", run_dir.string()},
                 {"env", trainer->Config().env},
                 {"method", MethodName(trainer->Config().method)},
                 {"epoch", trainer->EpochsDone()},
                 {"discriminator", config.discriminator.ToJson()},
                 {"cycles", options.cycles},
                 {"seed", options.seed},
                 {"episodes", options.episodes},
                 {"episode_seed", options.episode_seed},
                 {"last_cycle", last}};
  const DAlong d_along = [&](const data::Episode& e) { return trainer->EpisodeRewards(e); };
  result.update(WriteProbe(trainer->Demos(), d_along, tests, out_dir / "eval_goal_probe.csv"));
  WriteJsonFile(out_dir / "refit.json", result);
  return result;
}

}  // namespace cfgail::eval
