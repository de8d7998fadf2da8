#include "cfgail/train/policy_learner.h"

#include "cfgail/core/json.h"
#include "cfgail/core/phase_times.h"
#include "cfgail/nn/tensor_rows.h"

namespace cfgail::train {
namespace {

// `batch` normalised (the actions and rewards as they are)
Rows NormaliseRows(const rl::TransitionBatch& b, const nn::Normaliser& obs_norm,
                   const nn::Normaliser& goal_norm, int action_dim) {
  Rows r;
  r.n = b.size;
  r.s = nn::NormalisedRows(obs_norm, b.obs, b.size);
  r.s_next = nn::NormalisedRows(obs_norm, b.next_obs, b.size);
  r.g = nn::NormalisedRows(goal_norm, b.goals, b.size);
  r.a = nn::RowsTensor(b.actions.data(), b.size, action_dim);
  r.r_env = nn::RowsTensor(b.rewards.data(), b.size, 1);
  r.g_raw = b.goals;
  return r;
}

}  // namespace

void AppendTransitions(rl::TransitionBatch& a, const rl::TransitionBatch& b) {
  auto cat = [](auto& x, const auto& y) { x.insert(x.end(), y.begin(), y.end()); };
  cat(a.obs, b.obs);
  cat(a.next_obs, b.next_obs);
  cat(a.achieved, b.achieved);
  cat(a.next_achieved, b.next_achieved);
  cat(a.goals, b.goals);
  cat(a.actions, b.actions);
  cat(a.rewards, b.rewards);
  cat(a.episode, b.episode);
  cat(a.t, b.t);
  cat(a.goal_t, b.goal_t);
  a.size += b.size;
}

torch::Tensor StateGoalInput::Batch(const torch::Tensor& s, const torch::Tensor& g) {
  return torch::cat({s, g}, 1);
}

std::vector<float> StateGoalInput::One(const std::vector<float>& s, const std::vector<float>& g) {
  std::vector<float> in = s;
  in.insert(in.end(), g.begin(), g.end());
  return in;
}

PolicyLearner::PolicyLearner(const TrainConfig& config, AgentDims dims, rl::RewardFn env_reward,
                             int actor_in_dim, const rl::DdpgConfig& ddpg, Collective* world,
                             ActorInput& input, BatchReward& reward)
    : config_(config),
      dims_(dims),
      env_reward_(std::move(env_reward)),
      obs_norm_(dims.obs, config.normaliser, world),
      goal_norm_(dims.goal, config.normaliser, world),
      ddpg_(actor_in_dim, dims.obs + dims.goal, dims.action, ddpg, world),
      input_(input),
      reward_(reward) {}

rl::TransitionBatch PolicyLearner::SampleTransitions(rl::ReplayBuffer& buffer, int rows,
                                                     double relabel_p) const {
  return buffer.Sample(rows, relabel_p, env_reward_);
}

Rows PolicyLearner::Normalise(const rl::TransitionBatch& batch) const {
  return NormaliseRows(batch, obs_norm_, goal_norm_, dims_.action);
}

Rows PolicyLearner::Sample(rl::ReplayBuffer& buffer, int rows, double relabel_p) const {
  return Normalise(SampleTransitions(buffer, rows, relabel_p));
}

void PolicyLearner::UpdateNormalisers(const data::Episode& episode, Rng& rng) {
  // each transition's goal relabelled with a future achieved goal with probability future_p
  const int steps = episode.Steps(), gd = episode.goal_dim;
  std::vector<float> obs(episode.observations.begin(),
                         episode.observations.begin() + static_cast<long>(steps) * episode.obs_dim);
  std::vector<float> goals(static_cast<size_t>(steps) * gd);
  for (int t = 0; t < steps; ++t) {
    const bool relabel = rng.Uniform01() < config_.future_p;
    const int future = rl::FutureGoalIndex(t, steps, static_cast<int>(rng.UniformInt(steps - t)));
    const double* g =
        relabel ? &episode.achieved_goals[future * gd] : &episode.desired_goals[t * gd];
    for (int k = 0; k < gd; ++k) goals[t * gd + k] = static_cast<float>(g[k]);
  }
  obs_norm_.Update(obs.data(), steps);
  goal_norm_.Update(goals.data(), steps);
}

std::vector<double> PolicyLearner::Act(const env::GoalObservation& obs) {
  std::vector<float> s(obs.observation.begin(), obs.observation.end());
  std::vector<float> g(obs.desired_goal.begin(), obs.desired_goal.end());
  obs_norm_.Normalise(s.data(), 1, s.data());
  goal_norm_.Normalise(g.data(), 1, g.data());
  const std::vector<float> in = input_.One(s, g);
  std::vector<float> action(dims_.action);
  ddpg_.ActOne(in.data(), action.data());
  return std::vector<double>(action.begin(), action.end());
}

torch::Tensor PolicyLearner::ActOn(const torch::Tensor& s, const torch::Tensor& g) {
  return ddpg_.Act(ActorIn(s, g));
}

rl::TransitionBatch PolicyLearner::SamplePolicyTransitions(rl::ReplayBuffer& policy,
                                                           rl::ReplayBuffer* expert) const {
  // batch_size rows of R relabelled at future_p, then expert_mix rows of D_E relabelled alike
  rl::TransitionBatch b = policy.Sample(config_.batch_size, config_.future_p, env_reward_);
  if (config_.expert_mix > 0 && expert) {
    AppendTransitions(b, expert->Sample(config_.expert_mix, config_.future_p, env_reward_));
  }
  return b;
}

rl::DdpgBatch PolicyLearner::PolicyBatch(const Rows& r) {
  // eq. 9's target uses the method's reward and the actor's input at s'
  rl::DdpgBatch batch;
  {
    ScopedPhase phase("policy/actor_inputs");
    batch.actor_in = ActorIn(r.s, r.g);
    batch.next_actor_in = ActorIn(r.s_next, r.g);
    batch.critic_in = torch::cat({r.s, r.g}, 1);
    batch.next_critic_in = torch::cat({r.s_next, r.g}, 1);
    batch.actions = r.a;
    if (config_.stop_bootstrap_on_success) {
      batch.stop_bootstrap = (r.r_env == 0).to(torch::kFloat32);
    }
  }
  ScopedPhase phase("policy/reward");
  batch.rewards = reward_.Of(r);
  return batch;
}

Metrics PolicyLearner::UpdatePolicy(rl::ReplayBuffer& policy, rl::ReplayBuffer* expert) {
  const TrainConfig& c = config_;
  MetricMeans mean;
  for (int k = 0; k < c.updates_per_cycle; ++k) {
    // a batch of R with expert_mix expert rows, and the expert rows of the BC term
    Rows r, e;
    {
      ScopedPhase phase("policy/sampling");
      r = Normalise(SamplePolicyTransitions(policy, expert));
      if (c.ddpg.bc_weight > 0 && expert) e = Sample(*expert, c.batch_size, c.future_p);
    }
    rl::DdpgBatch batch = PolicyBatch(r);
    if (e.n > 0) {
      batch.bc_actor_in = ActorIn(e.s, e.g);
      batch.bc_actions = e.a;
    }
    // eq. 9 (critic) and eq. 10 (actor)
    const rl::DdpgMetrics m = ddpg_.Update(batch);
    mean.Add("losses/critic", m.critic_loss);
    mean.Add("losses/actor", m.actor_loss);
    mean.Add("losses/q_mean", m.q_mean);
    if (c.ddpg.bc_weight > 0) mean.Add("losses/bc", m.bc_loss);
    mean.Add("train/reward_mean", batch.rewards.mean().item<double>());
  }
  ddpg_.UpdateTargets();
  return mean.Means();
}

NamedTensors PolicyLearner::PolicyTensors() const {
  const auto stats = [](const std::vector<double>& v) {
    return torch::tensor(v, torch::dtype(torch::kFloat64));
  };
  NamedTensors named = {{"obs_norm.mean", stats(obs_norm_.Mean())},
                        {"obs_norm.std", stats(obs_norm_.Std())},
                        {"goal_norm.mean", stats(goal_norm_.Mean())},
                        {"goal_norm.std", stats(goal_norm_.Std())}};
  for (const auto& p : ddpg_.ActorParameters()) {
    named.emplace_back("actor." + p.key(), p.value().detach().clone());
  }
  return named;
}

void PolicyLearner::Save(const std::filesystem::path& dir) const {
  WriteJsonFile(dir / "normalisers.json",
                Json{{"obs", obs_norm_.State()}, {"goal", goal_norm_.State()}});
  ddpg_.Save((dir / "ddpg.pt").string());
}

void PolicyLearner::Load(const std::filesystem::path& dir) {
  const std::string where = (dir / "normalisers.json").string();
  const Json norms = ReadJsonFile(dir / "normalisers.json");
  obs_norm_.SetState(JsonGet<Json>(norms, "obs", where));
  goal_norm_.SetState(JsonGet<Json>(norms, "goal", where));
  ddpg_.Load((dir / "ddpg.pt").string());
}

std::vector<torch::Tensor> PolicyLearner::StateTensors() const {
  std::vector<torch::Tensor> all = ddpg_.Parameters();
  for (const nn::Normaliser* norm : {&obs_norm_, &goal_norm_}) {
    all.push_back(torch::tensor(norm->Mean(), torch::kFloat64));
    all.push_back(torch::tensor(norm->Std(), torch::kFloat64));
    all.push_back(torch::tensor({norm->Count()}, torch::kFloat64));
  }
  return all;
}

}  // namespace cfgail::train
