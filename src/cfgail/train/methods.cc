#include "cfgail/train/methods.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>

#include "cfgail/core/error.h"
#include "cfgail/core/json.h"
#include "cfgail/core/phase_times.h"
#include "cfgail/nn/tensor_rows.h"

namespace cfgail::train {
namespace {

// rows of b appended to a (same dims)
void Append(rl::TransitionBatch& a, const rl::TransitionBatch& b) {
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

// DDPG's target bounds for the D-rewarded methods, in units of the horizon 1/(1-gamma): the range
// of success_reward * success + d_reward_weight * T(D), with T(D) in [0, 1] for D, [-c, 0] for
// log D and [0, c] for -log(1 - D), c the reward clip (or -ln eps when smaller); or (-inf, 0]
// (target_clip "nonpositive")
rl::DdpgConfig DdpgConfigForReward(const TrainConfig& c) {
  rl::DdpgConfig d = c.ddpg;
  if (c.target_clip == TargetClip::kNonPositive) {
    d.clip_target_low = -std::numeric_limits<double>::infinity(), d.clip_target_high = 0.0;
    return d;
  }
  const gail::DiscriminatorConfig& disc = c.discriminator;
  const double clip = disc.reward_eps > 0 ? std::min(disc.reward_clip, -std::log(disc.reward_eps))
                                          : disc.reward_clip;
  double low = 0.0, high = 0.0;  // of T(D)
  switch (c.reward) {
    case gail::RewardTransform::kProb:
      low = 0.0, high = 1.0;
      break;
    case gail::RewardTransform::kLogProb:
      low = -clip, high = 0.0;
      break;
    case gail::RewardTransform::kNegLog1m:
      low = 0.0, high = clip;
      break;
  }
  d.clip_target_low = c.d_reward_weight * low;
  d.clip_target_high = c.d_reward_weight * high + c.success_reward;
  return d;
}

// the actor's input width of cf-goalgail: (s, g, m) or m alone
int MotivatorActorInDim(const TrainConfig& c, AgentDims d) {
  return c.PolicyOnMotivatorOnly() ? c.scm.m_dim : d.obs + d.goal + c.scm.m_dim;
}

}  // namespace

// ---- Learner: DDPG+HER ----

Learner::Learner(const TrainConfig& config, AgentDims dims, rl::RewardFn env_reward,
                 Collective* world)
    : Learner(config, dims, std::move(env_reward), dims.obs + dims.goal, config.ddpg, world) {}

Learner::Learner(const TrainConfig& config, AgentDims dims, rl::RewardFn env_reward,
                 int actor_in_dim, const rl::DdpgConfig& ddpg, Collective* world)
    : config_(config),
      dims_(dims),
      env_reward_(std::move(env_reward)),
      obs_norm_(dims.obs, config.normaliser, world),
      goal_norm_(dims.goal, config.normaliser, world),
      ddpg_(actor_in_dim, dims.obs + dims.goal, dims.action, ddpg, world) {}

rl::TransitionBatch Learner::SampleTransitions(rl::ReplayBuffer& buffer, int rows,
                                               double relabel_p) const {
  return buffer.Sample(rows, relabel_p, env_reward_);
}

Rows Learner::Normalise(const rl::TransitionBatch& batch) const {
  return NormaliseRows(batch, obs_norm_, goal_norm_, dims_.action);
}

Rows Learner::Sample(rl::ReplayBuffer& buffer, int rows, double relabel_p) const {
  return Normalise(SampleTransitions(buffer, rows, relabel_p));
}

void Learner::UpdateNormalisers(const data::Episode& episode, Rng& rng) {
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

std::vector<double> Learner::Act(const env::GoalObservation& obs) {
  std::vector<float> s(obs.observation.begin(), obs.observation.end());
  std::vector<float> g(obs.desired_goal.begin(), obs.desired_goal.end());
  obs_norm_.Normalise(s.data(), 1, s.data());
  goal_norm_.Normalise(g.data(), 1, g.data());
  const std::vector<float> in = ActorInOne(s, g);
  std::vector<float> action(dims_.action);
  ddpg_.ActOne(in.data(), action.data());
  return std::vector<double>(action.begin(), action.end());
}

torch::Tensor Learner::ActorIn(const torch::Tensor& s, const torch::Tensor& g) {
  return torch::cat({s, g}, 1);
}

std::vector<float> Learner::ActorInOne(const std::vector<float>& s, const std::vector<float>& g) {
  std::vector<float> in = s;
  in.insert(in.end(), g.begin(), g.end());
  return in;
}

torch::Tensor Learner::Reward(const Rows& rows) { return rows.r_env; }

Metrics Learner::PretrainScm(rl::ReplayBuffer&) { return {}; }

Metrics Learner::FinetuneScm(rl::ReplayBuffer&, rl::ReplayBuffer&) { return {}; }

Metrics Learner::UpdateDiscriminator(rl::ReplayBuffer&, rl::ReplayBuffer&, Rng&) { return {}; }

rl::TransitionBatch Learner::SamplePolicyTransitions(rl::ReplayBuffer& policy,
                                                     rl::ReplayBuffer* expert) const {
  // batch_size rows of R relabelled at future_p, then expert_mix rows of D_E relabelled alike
  rl::TransitionBatch b = policy.Sample(config_.batch_size, config_.future_p, env_reward_);
  if (config_.expert_mix > 0 && expert) {
    Append(b, expert->Sample(config_.expert_mix, config_.future_p, env_reward_));
  }
  return b;
}

rl::DdpgBatch Learner::PolicyBatch(const Rows& r) {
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
  batch.rewards = Reward(r);
  return batch;
}

Metrics Learner::UpdatePolicy(rl::ReplayBuffer& policy, rl::ReplayBuffer* expert) {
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

scm::Counterfactuals Learner::Counterfactuals(const Rows& source, Rng& rng) {
  scm::Counterfactuals cf;
  cf.goals = scm::SampleCounterfactualGoals(source.g_raw, dims_.goal, config_.scm, goal_norm_, rng);
  cf.s = source.s.index_select(0, cf.goals.index);
  cf.a_prime = ddpg_.Act(ActorIn(cf.s, cf.goals.normalised));
  return cf;
}

torch::Tensor Learner::CounterfactualRows(const Rows&, const Rows&, Rng&) { return {}; }

std::vector<std::pair<std::string, torch::Tensor>> Learner::PolicyTensors() const {
  const auto stats = [](const std::vector<double>& v) {
    return torch::tensor(v, torch::dtype(torch::kFloat64));
  };
  std::vector<std::pair<std::string, torch::Tensor>> named = {
      {"obs_norm.mean", stats(obs_norm_.Mean())},
      {"obs_norm.std", stats(obs_norm_.Std())},
      {"goal_norm.mean", stats(goal_norm_.Mean())},
      {"goal_norm.std", stats(goal_norm_.Std())}};
  for (const auto& p : ddpg_.ActorParameters()) {
    named.emplace_back("actor." + p.key(), p.value().detach().clone());
  }
  return named;
}

void Learner::Save(const std::filesystem::path& dir) const {
  WriteJsonFile(dir / "normalisers.json",
                Json{{"obs", obs_norm_.State()}, {"goal", goal_norm_.State()}});
  ddpg_.Save((dir / "ddpg.pt").string());
}

void Learner::Load(const std::filesystem::path& dir) {
  const std::string where = (dir / "normalisers.json").string();
  const Json norms = ReadJsonFile(dir / "normalisers.json");
  obs_norm_.SetState(JsonGet<Json>(norms, "obs", where));
  goal_norm_.SetState(JsonGet<Json>(norms, "goal", where));
  ddpg_.Load((dir / "ddpg.pt").string());
}

std::vector<torch::Tensor> Learner::StateTensors() const {
  std::vector<torch::Tensor> all = ddpg_.Parameters();
  for (const nn::Normaliser* norm : {&obs_norm_, &goal_norm_}) {
    all.push_back(torch::tensor(norm->Mean(), torch::kFloat64));
    all.push_back(torch::tensor(norm->Std(), torch::kFloat64));
    all.push_back(torch::tensor({norm->Count()}, torch::kFloat64));
  }
  return all;
}

// ---- GoalGail: what D adds ----

GoalGail::GoalGail(const TrainConfig& config, AgentDims dims, rl::RewardFn env_reward,
                   Collective* world)
    : GoalGail(config, dims, std::move(env_reward), dims.obs + dims.goal, world) {}

GoalGail::GoalGail(const TrainConfig& config, AgentDims dims, rl::RewardFn env_reward,
                   int actor_in_dim, Collective* world)
    : Learner(config, dims, std::move(env_reward), actor_in_dim, DdpgConfigForReward(config),
              world),
      transform_(config.reward),
      world_(world),
      disc_(std::make_unique<gail::Discriminator>(dims.obs + dims.goal + dims.action,
                                                  config.discriminator, world)) {}

// the reward of eq. 9 (the paper: r = D; GoalGAIL: a transform T of D):
// r = success_reward * success + d_reward_weight * T(D(s, g, a)), success where the relabelled
// goal is reached (r_env = 0): [B, 1]
torch::Tensor GoalGail::Reward(const Rows& rows) {
  torch::Tensor r = disc_->Reward(gail::JoinTuples(rows.Tuples()), transform_);
  if (config_.d_reward_weight != 1.0) r = config_.d_reward_weight * r;
  if (config_.success_reward != 0.0) {
    r = r + config_.success_reward * (rows.r_env == 0).to(torch::kFloat32);
  }
  return r;
}

gail::DiscriminatorBatch GoalGail::DiscriminatorBatchFor(rl::ReplayBuffer& policy,
                                                         rl::ReplayBuffer& expert, Rng& rng) {
  // the expert side relabelled at D's share, the policy side alike or with its own goals
  const gail::DiscriminatorConfig& c = disc_->Config();
  Rows p, e;
  {
    ScopedPhase phase("d/sampling");
    p = Sample(policy, c.batch_size, c.policy_goals == gail::PolicyGoals::kOwn ? 0.0 : c.relabel_p);
    e = Sample(expert, c.batch_size, c.relabel_p);
  }
  // eq. 8's batch (eq. 7 without counterfactual rows)
  const torch::Tensor counterfactuals = CounterfactualRows(p, e, rng);
  ScopedPhase phase("d/batch");
  gail::DiscriminatorBatch batch =
      gail::AssembleBatch(e.Tuples(), p.Tuples(), counterfactuals, c.mismatch_p);
  // both sides' actions blurred alike, so that D cannot tell them by their noise
  if (c.action_noise > 0) {
    batch.expert_in = gail::WithActionNoise(batch.expert_in, dims_.action, c.action_noise, rng);
    batch.policy_in = gail::WithActionNoise(batch.policy_in, dims_.action, c.action_noise, rng);
  }
  return batch;
}

Metrics GoalGail::UpdateDiscriminator(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert,
                                      Rng& rng) {
  MetricMeans mean;
  for (int k = 0; k < disc_->Config().updates_per_cycle; ++k) {
    // one step of D on eq. 8's batch
    const gail::DiscriminatorBatch batch = DiscriminatorBatchFor(policy, expert, rng);
    const gail::DiscriminatorMetrics m = disc_->Update(batch.expert_in, batch.policy_in);
    mean.Add("gail/loss", m.loss);
    mean.Add("gail/accuracy", m.accuracy);
    mean.Add("gail/grad_penalty", m.grad_penalty);
  }
  return mean.Means();
}

void GoalGail::ResetDiscriminator(const gail::DiscriminatorConfig& config) {
  disc_ =
      std::make_unique<gail::Discriminator>(dims_.obs + dims_.goal + dims_.action, config, world_);
}

void GoalGail::Save(const std::filesystem::path& dir) const {
  Learner::Save(dir);
  disc_->Save((dir / "discriminator.pt").string());
}

void GoalGail::Load(const std::filesystem::path& dir) {
  Learner::Load(dir);
  disc_->Load((dir / "discriminator.pt").string());
}

std::vector<torch::Tensor> GoalGail::StateTensors() const {
  std::vector<torch::Tensor> all = Learner::StateTensors();
  for (const torch::Tensor& p : disc_->Parameters()) all.push_back(p);
  return all;
}

// ---- CfGoalGail: what the causal model adds ----

CfGoalGail::CfGoalGail(const TrainConfig& config, AgentDims dims, rl::RewardFn env_reward,
                       Collective* world)
    : GoalGail(config, dims, std::move(env_reward), MotivatorActorInDim(config, dims), world),
      scm_(dims.obs, dims.goal, dims.action, config.scm, world) {}

std::vector<std::pair<std::string, torch::Tensor>> CfGoalGail::PolicyTensors() const {
  std::vector<std::pair<std::string, torch::Tensor>> named = Learner::PolicyTensors();
  for (const auto& p : scm_.MotivatorEncoderParameters()) {
    named.emplace_back("scm.m_encoder." + p.key(), p.value().detach().clone());
  }
  named.emplace_back("scm.mu_u_star", scm_.InferenceNoise());
  return named;
}

torch::Tensor CfGoalGail::WithMotivator(const torch::Tensor& s, const torch::Tensor& g,
                                        const torch::Tensor& m) const {
  return config_.PolicyOnMotivatorOnly() ? m : torch::cat({s, g, m}, 1);
}

// the actor's input with the motivator m = e_m(s, g, mu_u*) (eq. 9-10)
torch::Tensor CfGoalGail::ActorIn(const torch::Tensor& s, const torch::Tensor& g) {
  return WithMotivator(s, g, scm_.Motivator(s, g));
}

std::vector<float> CfGoalGail::ActorInOne(const std::vector<float>& s,
                                          const std::vector<float>& g) {
  return nn::TensorValues(
      ActorIn(nn::RowsTensor(s.data(), 1, dims_.obs), nn::RowsTensor(g.data(), 1, dims_.goal)));
}

Metrics CfGoalGail::PretrainScm(rl::ReplayBuffer& expert) {
  // Algorithm 1: D_SCM <- D_E, n updates of eq. 4 and eq. 5
  MetricMeans mean;
  for (int k = 0; k < config_.scm.pretrain_iterations; ++k) {
    Rows e;
    {
      ScopedPhase phase("scm/sampling");
      e = Sample(expert, config_.scm.batch_size, config_.future_p);
    }
    ScopedPhase phase("scm/update");
    const scm::ScmMetrics m = scm_.UpdateAndTrackNoise(e.s, e.g, e.a);
    mean.Add("scm/pretrain_u_recon", m.u_recon);
    mean.Add("scm/pretrain_m_recon", m.m_recon);
  }
  return mean.Means();
}

Metrics CfGoalGail::FinetuneScm(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert) {
  // section 4.1: D_SCM <- D_E u D_pi, half of each batch from either, eq. 4 and eq. 5
  const scm::ScmConfig& c = config_.scm;
  MetricMeans mean;
  for (int k = 0; k < c.updates_per_cycle; ++k) {
    Rows r;
    {
      ScopedPhase phase("scm/sampling");
      rl::TransitionBatch b = expert.Sample(c.batch_size / 2, config_.future_p, env_reward_);
      Append(b, policy.Sample(c.batch_size - c.batch_size / 2, config_.future_p, env_reward_));
      r = Normalise(b);
    }
    ScopedPhase phase("scm/update");
    const scm::ScmMetrics m = scm_.UpdateAndTrackNoise(r.s, r.g, r.a);
    mean.Add("scm/u_recon", m.u_recon);
    mean.Add("scm/u_kl", m.u_kl);
    mean.Add("scm/m_recon", m.m_recon);
    mean.Add("scm/m_kl", m.m_kl);
  }
  return mean.Means();
}

// eq. 6 and eq. 8: a' = pi(s, g', e_m(s, g', e_u(s, g, a)))
scm::Counterfactuals CfGoalGail::Counterfactuals(const Rows& source, Rng& rng) {
  const scm::Actor actor = [this](const torch::Tensor& s, const torch::Tensor& g,
                                  const torch::Tensor& m) {
    ScopedPhase phase("cf/actions");
    return ddpg_.Act(WithMotivator(s, g, m));
  };
  return scm::MakeCounterfactuals(scm_, source.s, source.g, source.a, source.g_raw, goal_norm_, rng,
                                  actor);
}

torch::Tensor CfGoalGail::CounterfactualRows(const Rows& policy, const Rows& expert, Rng& rng) {
  ScopedPhase phase("cf/rows");
  const bool from_expert = config_.scm.cf_source == scm::CounterfactualSource::kExpert;
  const scm::Counterfactuals cf = Counterfactuals(from_expert ? expert : policy, rng);
  return gail::JoinTuples({cf.s, cf.goals.normalised, cf.a_prime});
}

void CfGoalGail::Save(const std::filesystem::path& dir) const {
  GoalGail::Save(dir);
  scm_.Save((dir / "scm.pt").string());
}

void CfGoalGail::Load(const std::filesystem::path& dir) {
  GoalGail::Load(dir);
  scm_.Load((dir / "scm.pt").string());
}

std::vector<torch::Tensor> CfGoalGail::StateTensors() const {
  std::vector<torch::Tensor> all = GoalGail::StateTensors();
  for (const torch::Tensor& t : scm_.State()) all.push_back(t);
  return all;
}

// ---- the registry ----

std::unique_ptr<Learner> MakeLearner(const TrainConfig& config, AgentDims dims,
                                     rl::RewardFn env_reward, Collective* world) {
  using Factory = std::function<std::unique_ptr<Learner>(const TrainConfig&, AgentDims,
                                                         rl::RewardFn, Collective*)>;
  static const std::map<Method, Factory> methods = {
      {Method::kHer, [](auto... a) { return std::make_unique<Learner>(a...); }},
      {Method::kGoalGail, [](auto... a) { return std::make_unique<GoalGail>(a...); }},
      {Method::kCfGoalGail, [](auto... a) { return std::make_unique<CfGoalGail>(a...); }},
  };
  return methods.at(config.method)(config, dims, std::move(env_reward), world);
}

}  // namespace cfgail::train
