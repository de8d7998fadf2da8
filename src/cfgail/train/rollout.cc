#include "cfgail/train/rollout.h"

#include <algorithm>
#include <string>

#include "cfgail/core/error.h"
#include "cfgail/data/minari_dataset.h"

namespace cfgail::train {
namespace {

// appends one goal observation to the episode's (T+1)-row arrays
void AppendObservation(const env::GoalObservation& obs, bool success, data::Episode& episode) {
  episode.observations.insert(episode.observations.end(), obs.observation.begin(),
                              obs.observation.end());
  episode.achieved_goals.insert(episode.achieved_goals.end(), obs.achieved_goal.begin(),
                                obs.achieved_goal.end());
  episode.desired_goals.insert(episode.desired_goals.end(), obs.desired_goal.begin(),
                               obs.desired_goal.end());
  episode.success.push_back(success ? 1 : 0);
}

}  // namespace

data::Episode RunEpisode(env::GoalEnv& env, expert::Policy& policy, uint64_t seed) {
  data::Episode episode;
  episode.obs_dim = env.ObsDim();
  episode.goal_dim = env.GoalDim();
  episode.action_dim = env.ActionDim();
  episode.seed = seed;
  env::GoalObservation obs = env.Reset(seed);
  policy.Reset();
  AppendObservation(obs,
                    env::GoalReached(obs.achieved_goal.data(), obs.desired_goal.data(),
                                     env.GoalDim(), env.DistanceThreshold()),
                    episode);
  // step until the time limit truncates the episode (Fetch tasks never terminate)
  for (int t = 0; t < env.MaxEpisodeSteps(); ++t) {
    const std::vector<double> action = policy.Act(obs);
    env::StepResult step = env.Step(action);
    episode.actions.insert(episode.actions.end(), action.begin(), action.end());
    episode.rewards.push_back(step.reward);
    episode.terminations.push_back(step.terminated ? 1 : 0);
    episode.truncations.push_back(step.truncated || t + 1 == env.MaxEpisodeSteps() ? 1 : 0);
    AppendObservation(step.obs, step.is_success, episode);
    obs = std::move(step.obs);
    if (step.terminated) break;
  }
  // clip recorded actions to the range the env applied
  for (double& a : episode.actions) a = std::clamp(a, -1.0, 1.0);
  return episode;
}

std::vector<data::Episode> RunEpisodes(env::GoalEnv& env, expert::Policy& policy, int count,
                                       uint64_t seed) {
  std::vector<data::Episode> episodes;
  episodes.reserve(count);
  for (int i = 0; i < count; ++i) episodes.push_back(RunEpisode(env, policy, SplitSeed(seed, i)));
  return episodes;
}

Demos RecordDemos(env::GoalEnv& env, int count, uint64_t seed,
                  const std::function<void(int done, const data::Episode&)>& on_episode) {
  const std::unique_ptr<expert::Policy> expert = expert::MakeExpert(env);
  Demos demos;
  demos.info = DatasetInfoFor(env, expert->Name());
  demos.episodes.reserve(count);
  for (int i = 0; i < count; ++i) {
    demos.episodes.push_back(RunEpisode(env, *expert, SplitSeed(seed, i)));
    if (on_episode) on_episode(i + 1, demos.episodes.back());
  }
  return demos;
}

std::vector<data::Episode> ReadDemoEpisodes(const std::filesystem::path& dir,
                                            const env::GoalEnv& env) {
  std::vector<data::Episode> episodes = data::ReadDataset(dir, env.Name()).episodes;
  for (size_t i = 0; i < episodes.size(); ++i) {
    if (episodes[i].Steps() != env.MaxEpisodeSteps()) {
      throw Error(dir.string() + ": demo episodes must have " +
                  std::to_string(env.MaxEpisodeSteps()) + " steps, episode_" + std::to_string(i) +
                  " has " + std::to_string(episodes[i].Steps()));
    }
  }
  return episodes;
}

rl::RewardFn EnvReward(const env::GoalEnv& env) {
  const env::GoalEnv* e = &env;
  return [e](const float* achieved, const float* goal, int n, float* out) {
    const int gd = e->GoalDim();
    std::vector<double> a(achieved, achieved + n * gd), g(goal, goal + n * gd), r(n);
    e->ComputeReward(a.data(), g.data(), n, r.data());
    for (int i = 0; i < n; ++i) out[i] = static_cast<float>(r[i]);
  };
}

void StoreEpisode(const data::Episode& episode, rl::ReplayBuffer& buffer) {
  const int steps = episode.Steps();
  auto to_float = [](const std::vector<double>& v, size_t count) {
    return std::vector<float>(v.begin(), v.begin() + static_cast<long>(count));
  };
  const std::vector<float> obs = to_float(episode.observations, episode.observations.size());
  const std::vector<float> achieved =
      to_float(episode.achieved_goals, episode.achieved_goals.size());
  // the goal of step t is the desired goal observed before it, rows 0..T-1
  const std::vector<float> goals =
      to_float(episode.desired_goals, static_cast<size_t>(steps) * episode.goal_dim);
  const std::vector<float> actions = to_float(episode.actions, episode.actions.size());
  buffer.StoreEpisode(obs.data(), achieved.data(), goals.data(), actions.data());
}

data::DatasetInfo DatasetInfoFor(const env::GoalEnv& env, const std::string& algorithm) {
  data::DatasetInfo info;
  info.dataset_id = "cfgail/" + env.Name() + "/" + algorithm + "-v0";
  info.env_name = env.Name();
  info.algorithm_name = algorithm;
  info.author = "cfgail";
  info.obs_dim = env.ObsDim();
  info.goal_dim = env.GoalDim();
  info.action_dim = env.ActionDim();
  info.max_episode_steps = env.MaxEpisodeSteps();
  return info;
}

long Successes(const std::vector<data::Episode>& episodes) {
  return std::count_if(episodes.begin(), episodes.end(),
                       [](const data::Episode& e) { return e.FinalSuccess(); });
}

double SuccessRate(const std::vector<data::Episode>& episodes) {
  if (episodes.empty()) return 0.0;
  return static_cast<double>(Successes(episodes)) / static_cast<double>(episodes.size());
}

ExplorationPolicy::ExplorationPolicy(expert::Policy& base, double noise_eps, double random_eps,
                                     Rng& rng)
    : base_(base), noise_eps_(noise_eps), random_eps_(random_eps), rng_(rng) {}

std::vector<double> ExplorationPolicy::Act(const env::GoalObservation& obs) {
  std::vector<double> action = base_.Act(obs);
  // a uniformly random action with probability random_eps, else Gaussian noise on the policy's
  const bool random = rng_.Uniform01() < random_eps_;
  for (double& a : action) {
    a = random ? rng_.Uniform(-1.0, 1.0) : std::clamp(a + noise_eps_ * rng_.Normal(), -1.0, 1.0);
  }
  return action;
}

}  // namespace cfgail::train
