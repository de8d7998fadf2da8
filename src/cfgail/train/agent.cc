#include "cfgail/train/agent.h"

#include <torch/torch.h>

#include <cmath>
#include <vector>

#include "cfgail/core/error.h"
#include "cfgail/gail/discriminator.h"
#include "cfgail/nn/normaliser.h"
#include "cfgail/rl/ddpg.h"
#include "cfgail/scm/causal_model.h"

namespace cfgail::train {
namespace {

// [n, d] float tensor copied from a row-major array
torch::Tensor ToTensor(const float* data, int n, int d) {
  return torch::from_blob(const_cast<float*>(data), {n, d}, torch::kFloat32).clone();
}

// normalised copy of n rows of a row-major array
torch::Tensor Normalised(const nn::Normaliser& norm, const std::vector<float>& raw, int n) {
  std::vector<float> out(raw.size());
  norm.Normalise(raw.data(), n, out.data());
  return ToTensor(out.data(), n, norm.Dim());
}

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

std::vector<float> ToVector(const torch::Tensor& t) {
  const torch::Tensor c = t.contiguous().to(torch::kFloat32);
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

}  // namespace

// A transition batch, normalised: s, s' [B, obs], g [B, goal], a [B, action], r_env [B, 1].
struct Rows {
  int n = 0;
  torch::Tensor s, s_next, g, a, r_env;
  std::vector<float> g_raw;  // [B * goal]
};

struct Agent::Impl : expert::Policy {
  TrainConfig config;
  AgentDims dims;
  Method method;
  rl::RewardFn env_reward;
  gail::RewardTransform transform;
  nn::Normaliser obs_norm, goal_norm;
  rl::Ddpg ddpg;
  std::unique_ptr<gail::Discriminator> disc;
  std::unique_ptr<scm::CausalModel> scm;

  Impl(const TrainConfig& c, AgentDims d, rl::RewardFn reward)
      : config(c),
        dims(d),
        method(c.GetMethod()),
        env_reward(std::move(reward)),
        transform(gail::ParseRewardTransform(c.reward)),
        obs_norm(d.obs, c.normaliser),
        goal_norm(d.goal, c.normaliser),
        ddpg(ActorInDim(c, d), d.obs + d.goal, d.action, DdpgConfigFor(c)) {
    if (method != Method::kHer) {
      disc = std::make_unique<gail::Discriminator>(d.obs + d.goal + d.action, c.discriminator);
    }
    if (method == Method::kCfGoalGail) {
      scm = std::make_unique<scm::CausalModel>(d.obs, d.goal, d.action, c.scm);
    }
  }

  // pi(s, g), pi(s, g, m) or pi(m)
  static int ActorInDim(const TrainConfig& c, AgentDims d) {
    if (c.GetMethod() != Method::kCfGoalGail) return d.obs + d.goal;
    return c.PolicyOnMotivatorOnly() ? c.scm.m_dim : d.obs + d.goal + c.scm.m_dim;
  }

  // DDPG's target bounds follow the reward's range, in units of 1/(1-gamma): [-1, 0] for the
  // sparse env reward and log D, [0, 1] for D, [0, clip] for -log(1 - D)
  static rl::DdpgConfig DdpgConfigFor(const TrainConfig& c) {
    rl::DdpgConfig d = c.ddpg;
    if (c.GetMethod() == Method::kHer) return d;
    switch (gail::ParseRewardTransform(c.reward)) {
      case gail::RewardTransform::kProb:
        d.clip_target_low = 0.0, d.clip_target_high = 1.0;
        break;
      case gail::RewardTransform::kLogProb:
        d.clip_target_low = -c.discriminator.reward_clip, d.clip_target_high = 0.0;
        break;
      case gail::RewardTransform::kNegLog1m:
        d.clip_target_low = 0.0, d.clip_target_high = c.discriminator.reward_clip;
        break;
    }
    return d;
  }

  Rows Normalise(const rl::TransitionBatch& b) const {
    Rows r;
    r.n = b.size;
    r.s = Normalised(obs_norm, b.obs, b.size);
    r.s_next = Normalised(obs_norm, b.next_obs, b.size);
    r.g = Normalised(goal_norm, b.goals, b.size);
    r.a = ToTensor(b.actions.data(), b.size, dims.action);
    r.r_env = ToTensor(b.rewards.data(), b.size, 1);
    r.g_raw = b.goals;
    return r;
  }

  // the actor's input: (s, g) normalised, or with the motivator m = e_m(s, g, mu_u*) (eq. 9-10)
  torch::Tensor ActorIn(const torch::Tensor& s, const torch::Tensor& g) {
    if (!scm) return torch::cat({s, g}, 1);
    return WithMotivator(s, g, scm->Motivator(s, g));
  }
  // (s, g, m) or m alone, for a given (possibly counterfactual) motivator m [B, m_dim]
  torch::Tensor WithMotivator(const torch::Tensor& s, const torch::Tensor& g, const torch::Tensor& m) {
    return config.PolicyOnMotivatorOnly() ? m : torch::cat({s, g, m}, 1);
  }

  // D's input (s, g, a) [B, obs + goal + action]
  static torch::Tensor DIn(const torch::Tensor& s, const torch::Tensor& g, const torch::Tensor& a) {
    return torch::cat({s, g, a}, 1);
  }

  // counterfactual goals g' ~ N(g, diag(sigma^2)) for cf_per_sample x rows of `src`
  struct CfGoals {
    torch::Tensor normalised;  // [N, goal]
    torch::Tensor index;       // [N] row of src each g' belongs to
    std::vector<int64_t> rows; // the same rows as plain ints
    std::vector<float> raw;    // [N * goal]
  };
  CfGoals CounterfactualGoals(const Rows& src, Rng& rng) {
    const int count = std::max(1, static_cast<int>(std::lround(config.cf_per_sample * src.n)));
    CfGoals out;
    out.raw.resize(static_cast<size_t>(count) * dims.goal);
    std::vector<int64_t>& index = out.rows;
    index.resize(count);
    for (int i = 0; i < count; ++i) {
      index[i] = i % src.n;
      for (int k = 0; k < dims.goal; ++k) {
        out.raw[i * dims.goal + k] =
            src.g_raw[index[i] * dims.goal + k] + static_cast<float>(config.cf_sigma * rng.Normal());
      }
    }
    out.normalised = Normalised(goal_norm, out.raw, count);
    out.index = torch::tensor(index, torch::kInt64);
    return out;
  }

  // eq. 8's counterfactual policy data: (s, g', a' = pi(e_m(s, g', e_u(s, g, a)))) (eq. 6)
  torch::Tensor Counterfactuals(const Rows& src, Rng& rng) {
    const CfGoals goals = CounterfactualGoals(src, rng);
    const torch::Tensor s = src.s.index_select(0, goals.index);
    const torch::Tensor m_prime = scm->CounterfactualMotivator(
        s, src.g.index_select(0, goals.index), src.a.index_select(0, goals.index), goals.normalised);
    return DIn(s, goals.normalised, ddpg.Act(WithMotivator(s, goals.normalised, m_prime)));
  }

  // expert::Policy: the deterministic trained policy on one observation
  std::vector<double> Act(const env::GoalObservation& obs) override {
    std::vector<float> s(obs.observation.begin(), obs.observation.end());
    std::vector<float> g(obs.desired_goal.begin(), obs.desired_goal.end());
    obs_norm.Normalise(s.data(), 1, s.data());
    goal_norm.Normalise(g.data(), 1, g.data());
    std::vector<float> in = s;
    in.insert(in.end(), g.begin(), g.end());
    if (scm) in = ToVector(ActorIn(ToTensor(s.data(), 1, dims.obs), ToTensor(g.data(), 1, dims.goal)));
    std::vector<float> action(dims.action);
    ddpg.ActOne(in.data(), action.data());
    return std::vector<double>(action.begin(), action.end());
  }
  std::string Name() const override { return "cfgail-" + config.method; }
};

void MetricMeans::Add(const std::string& key, double value) {
  sums_[key].first += value;
  sums_[key].second += 1;
}

void MetricMeans::Add(const Metrics& metrics) {
  for (const auto& [key, value] : metrics) Add(key, value);
}

Metrics MetricMeans::Means() const {
  Metrics out;
  for (const auto& [key, sum] : sums_) out[key] = sum.first / sum.second;
  return out;
}

Agent::Agent(const TrainConfig& config, AgentDims dims, rl::RewardFn env_reward)
    : impl_(std::make_unique<Impl>(config, dims, std::move(env_reward))) {}

Agent::~Agent() = default;

expert::Policy& Agent::Policy() { return *impl_; }

void Agent::UpdateNormalisers(const data::Episode& episode, Rng& rng) {
  // each transition's goal relabelled with a future achieved goal with probability future_p
  const int steps = episode.Steps(), gd = episode.goal_dim;
  std::vector<float> obs(episode.observations.begin(),
                         episode.observations.begin() + static_cast<long>(steps) * episode.obs_dim);
  std::vector<float> goals(static_cast<size_t>(steps) * gd);
  for (int t = 0; t < steps; ++t) {
    const bool relabel = rng.Uniform01() < impl_->config.future_p;
    const int future = t + 1 + static_cast<int>(rng.UniformInt(steps - t));
    const double* g = relabel ? &episode.achieved_goals[future * gd] : &episode.desired_goals[t * gd];
    for (int k = 0; k < gd; ++k) goals[t * gd + k] = static_cast<float>(g[k]);
  }
  impl_->obs_norm.Update(obs.data(), steps);
  impl_->goal_norm.Update(goals.data(), steps);
}

Metrics Agent::PretrainScm(rl::ReplayBuffer& expert) {
  MetricMeans mean;
  if (!impl_->scm) return {};
  for (int k = 0; k < impl_->config.scm.pretrain_iterations; ++k) {
    const Rows e = impl_->Normalise(
        expert.Sample(impl_->config.scm.batch_size, impl_->config.future_p, impl_->env_reward));
    const scm::ScmMetrics m = impl_->scm->Update(e.s, e.g, e.a);
    impl_->scm->UpdateInferenceNoise(e.s, e.g, e.a);
    mean.Add("scm/pretrain_u_recon", m.u_recon);
    mean.Add("scm/pretrain_m_recon", m.m_recon);
  }
  return mean.Means();
}

Metrics Agent::TrainCycle(rl::ReplayBuffer& policy, rl::ReplayBuffer* expert, Rng& rng) {
  Impl& a = *impl_;
  const TrainConfig& c = a.config;
  MetricMeans mean;
  if (a.method != Method::kHer && expert == nullptr) {
    throw Error("method " + c.method + " needs expert demonstrations");
  }
  // SCM finetuning on D_E u D_pi (section 4.1, eqs. 4-5)
  if (a.scm) {
    for (int k = 0; k < c.scm.updates_per_cycle; ++k) {
      rl::TransitionBatch b = expert->Sample(c.scm.batch_size / 2, c.future_p, a.env_reward);
      Append(b, policy.Sample(c.scm.batch_size - c.scm.batch_size / 2, c.future_p, a.env_reward));
      const Rows r = a.Normalise(b);
      const scm::ScmMetrics m = a.scm->Update(r.s, r.g, r.a);
      a.scm->UpdateInferenceNoise(r.s, r.g, r.a);
      mean.Add("scm/u_recon", m.u_recon);
      mean.Add("scm/u_kl", m.u_kl);
      mean.Add("scm/m_recon", m.m_recon);
      mean.Add("scm/m_kl", m.m_kl);
    }
  }
  // reward update: eq. 7, or eq. 8 with counterfactuals on the policy side
  if (a.disc) mean.Add(UpdateDiscriminator(policy, *expert, rng));
  // policy update: eq. 9 (critic) and eq. 10 (actor)
  for (int k = 0; k < c.updates_per_cycle; ++k) {
    rl::TransitionBatch b = policy.Sample(c.batch_size, c.future_p, a.env_reward);
    if (c.expert_mix > 0 && expert) Append(b, expert->Sample(c.expert_mix, c.future_p, a.env_reward));
    const Rows r = a.Normalise(b);
    rl::DdpgBatch batch;
    batch.actor_in = a.ActorIn(r.s, r.g);
    batch.next_actor_in = a.ActorIn(r.s_next, r.g);
    batch.critic_in = torch::cat({r.s, r.g}, 1);
    batch.next_critic_in = torch::cat({r.s_next, r.g}, 1);
    batch.actions = r.a;
    batch.rewards = a.disc ? a.disc->Reward(Impl::DIn(r.s, r.g, r.a), a.transform) : r.r_env;
    if (c.stop_bootstrap_on_success) batch.stop_bootstrap = (r.r_env == 0).to(torch::kFloat32);
    if (c.ddpg.bc_weight > 0 && expert) {
      const Rows e = a.Normalise(expert->Sample(c.batch_size, c.future_p, a.env_reward));
      batch.bc_actor_in = a.ActorIn(e.s, e.g);
      batch.bc_actions = e.a;
    }
    const rl::DdpgMetrics m = a.ddpg.Update(batch);
    mean.Add("losses/critic", m.critic_loss);
    mean.Add("losses/actor", m.actor_loss);
    mean.Add("losses/q_mean", m.q_mean);
    if (c.ddpg.bc_weight > 0) mean.Add("losses/bc", m.bc_loss);
    mean.Add("train/reward_mean", batch.rewards.mean().item<double>());
  }
  a.ddpg.UpdateTargets();
  return mean.Means();
}

Metrics Agent::UpdateDiscriminator(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert, Rng& rng) {
  Impl& a = *impl_;
  if (!a.disc) return {};
  // both sides' goals relabelled with future achieved goals at D's own share
  const gail::DiscriminatorConfig& c = a.disc->Config();
  MetricMeans mean;
  for (int k = 0; k < c.updates_per_cycle; ++k) {
    const Rows p = a.Normalise(policy.Sample(c.batch_size, c.relabel_p, a.env_reward));
    const Rows e = a.Normalise(expert.Sample(c.batch_size, c.relabel_p, a.env_reward));
    // D's policy side: the policy's tuples, eq. 8's counterfactuals, and expert rows under
    // another row's goal (discriminator.mismatch_p), joined once
    std::vector<torch::Tensor> policy_side = {Impl::DIn(p.s, p.g, p.a)};
    if (a.scm) {
      policy_side.push_back(a.Counterfactuals(a.config.cf_source == "expert" ? e : p, rng));
    }
    if (c.mismatch_p > 0) {
      policy_side.push_back(gail::MismatchedGoalRows(e.s, e.g, e.a, c.mismatch_p));
    }
    const gail::DiscriminatorMetrics m =
        a.disc->Update(Impl::DIn(e.s, e.g, e.a), torch::cat(policy_side, 0));
    mean.Add("gail/loss", m.loss);
    mean.Add("gail/accuracy", m.accuracy);
    mean.Add("gail/grad_penalty", m.grad_penalty);
  }
  return mean.Means();
}

void Agent::ResetDiscriminator(const gail::DiscriminatorConfig& config) {
  Impl& a = *impl_;
  if (!a.disc) throw Error("method " + a.config.method + " has no discriminator");
  a.disc = std::make_unique<gail::Discriminator>(a.dims.obs + a.dims.goal + a.dims.action, config);
}

RewardSamples Agent::SampleRewards(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert, int rows,
                                   Rng& rng) {
  Impl& a = *impl_;
  RewardSamples out;
  if (!a.disc) return out;
  // relabelled at DDPG's share (future_p), not D's own: D as the reward the policy is trained on
  const Rows p = a.Normalise(policy.Sample(rows, a.config.future_p, a.env_reward));
  const Rows e = a.Normalise(expert.Sample(rows, a.config.future_p, a.env_reward));
  out.policy = ToVector(a.disc->Prob(Impl::DIn(p.s, p.g, p.a)));
  out.expert = ToVector(a.disc->Prob(Impl::DIn(e.s, e.g, e.a)));
  if (a.scm) {
    out.counterfactual =
        ToVector(a.disc->Prob(a.Counterfactuals(a.config.cf_source == "expert" ? e : p, rng)));
  }
  return out;
}

std::vector<float> Agent::EpisodeRewards(const data::Episode& episode) {
  Impl& a = *impl_;
  if (!a.disc) return {};
  const int steps = episode.Steps();
  // (s_t, g, a_t) of the episode with its own desired goal
  std::vector<float> s(episode.observations.begin(),
                       episode.observations.begin() + static_cast<long>(steps) * episode.obs_dim);
  std::vector<float> g(episode.desired_goals.begin(),
                       episode.desired_goals.begin() + static_cast<long>(steps) * episode.goal_dim);
  std::vector<float> act(episode.actions.begin(), episode.actions.end());
  return ToVector(a.disc->Prob(Impl::DIn(Normalised(a.obs_norm, s, steps),
                                         Normalised(a.goal_norm, g, steps),
                                         ToTensor(act.data(), steps, a.dims.action))));
}

CounterfactualQuality Agent::MeasureCounterfactuals(
    rl::ReplayBuffer& expert, int rows, Rng& rng, int compared_dims,
    const std::function<std::vector<double>(const env::GoalObservation&)>& expert_action) {
  Impl& a = *impl_;
  const rl::TransitionBatch b = expert.Sample(rows, a.config.future_p, a.env_reward);
  const Rows e = a.Normalise(b);
  const Impl::CfGoals goals = a.CounterfactualGoals(e, rng);
  const int n = static_cast<int>(goals.index.size(0));
  const torch::Tensor s = e.s.index_select(0, goals.index);
  // the policy's action for g' without abduction, and with it (eq. 6) for cf-goalgail
  const torch::Tensor plain = a.ddpg.Act(a.ActorIn(s, goals.normalised));
  const torch::Tensor cf =
      a.scm ? a.ddpg.Act(a.WithMotivator(
                  s, goals.normalised,
                  a.scm->CounterfactualMotivator(s, e.g.index_select(0, goals.index),
                                                 e.a.index_select(0, goals.index), goals.normalised)))
            : plain;
  const std::vector<float> cf_v = ToVector(cf), plain_v = ToVector(plain);
  // L2 distances to the expert's own action for (s, g') over the compared dims
  auto distance = [&](const std::vector<double>& truth, auto action_at) {
    double d2 = 0.0;
    for (int k = 0; k < compared_dims; ++k) d2 += std::pow(truth[k] - action_at(k), 2);
    return std::sqrt(d2);
  };
  CounterfactualQuality q;
  q.rows = n;
  for (int i = 0; i < n; ++i) {
    const int row = static_cast<int>(goals.rows[i]);
    env::GoalObservation obs;
    obs.observation.assign(b.obs.begin() + row * a.dims.obs, b.obs.begin() + (row + 1) * a.dims.obs);
    obs.achieved_goal.assign(b.achieved.begin() + row * a.dims.goal,
                             b.achieved.begin() + (row + 1) * a.dims.goal);
    obs.desired_goal.assign(goals.raw.begin() + i * a.dims.goal,
                            goals.raw.begin() + (i + 1) * a.dims.goal);
    const std::vector<double> truth = expert_action(obs);
    q.cf += distance(truth, [&](int k) { return cf_v[i * a.dims.action + k]; });
    q.plain += distance(truth, [&](int k) { return plain_v[i * a.dims.action + k]; });
    q.random += distance(truth, [&](int) { return rng.Uniform(-1.0, 1.0); });
  }
  q.cf /= n, q.plain /= n, q.random /= n;
  return q;
}

void Agent::Save(const std::filesystem::path& dir) const {
  const Impl& a = *impl_;
  WriteJsonFile(dir / "normalisers.json",
                Json{{"obs", a.obs_norm.State()}, {"goal", a.goal_norm.State()}});
  const_cast<rl::Ddpg&>(a.ddpg).Save((dir / "ddpg.pt").string());
  if (a.disc) a.disc->Save((dir / "discriminator.pt").string());
  if (a.scm) a.scm->Save((dir / "scm.pt").string());
}

void Agent::Load(const std::filesystem::path& dir) {
  Impl& a = *impl_;
  const Json norms = ReadJsonFile(dir / "normalisers.json");
  a.obs_norm.SetState(JsonGet<Json>(norms, "obs", (dir / "normalisers.json").string()));
  a.goal_norm.SetState(JsonGet<Json>(norms, "goal", (dir / "normalisers.json").string()));
  a.ddpg.Load((dir / "ddpg.pt").string());
  if (a.disc) a.disc->Load((dir / "discriminator.pt").string());
  if (a.scm) a.scm->Load((dir / "scm.pt").string());
}

}  // namespace cfgail::train
