#include "cfgail/train/reward_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cfgail/core/phase_times.h"

namespace cfgail::train {

std::vector<torch::Tensor> NoCounterfactualRows(const Rows&, const Rows&, Rng&) { return {}; }

// DDPG's target bounds for the D-rewarded methods, in units of the horizon 1/(1-gamma): the range
// of success_reward * success + d_reward_weight * T(D), with T(D) in [0, 1] for D, [-c, 0] for
// log D and [0, c] for -log(1 - D), c the reward clip (or -ln eps when smaller); or (-inf, 0]
// (target_clip "nonpositive")
rl::DdpgConfig DdpgConfigForDReward(const TrainConfig& c) {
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

RewardModel::RewardModel(const TrainConfig& config, AgentDims dims, Collective* world)
    : config_(config),
      dims_(dims),
      transform_(config.reward),
      world_(world),
      disc_(std::make_unique<gail::Discriminator>(dims.obs + dims.goal + dims.action,
                                                  config.discriminator, world)) {}

torch::Tensor RewardModel::Of(const Rows& rows) {
  torch::Tensor r = disc_->Reward(gail::JoinTuples(rows.Tuples()), transform_);
  if (config_.d_reward_weight != 1.0) r = config_.d_reward_weight * r;
  if (config_.success_reward != 0.0) {
    r = r + config_.success_reward * (rows.r_env == 0).to(torch::kFloat32);
  }
  return r;
}

gail::DiscriminatorBatch RewardModel::BatchFor(const PolicyLearner& learner,
                                               rl::ReplayBuffer& policy, rl::ReplayBuffer& expert,
                                               const PolicySideRows& extra, Rng& rng) {
  // the expert side relabelled at D's share, the policy side alike or with its own goals
  const gail::DiscriminatorConfig& c = disc_->Config();
  Rows p, e;
  {
    ScopedPhase phase("d/sampling");
    p = learner.Sample(policy, c.batch_size,
                       c.policy_goals == gail::PolicyGoals::kOwn ? 0.0 : c.relabel_p);
    e = learner.Sample(expert, c.batch_size, c.relabel_p);
  }
  // eq. 8's batch (eq. 7 without extra rows)
  const std::vector<torch::Tensor> rows = extra(p, e, rng);
  ScopedPhase phase("d/batch");
  gail::DiscriminatorBatch batch = gail::AssembleBatch(e.Tuples(), p.Tuples(), rows, c.mismatch_p);
  // both sides' actions blurred alike, so that D cannot tell them by their noise
  if (c.action_noise > 0) {
    batch.expert_in = gail::WithActionNoise(batch.expert_in, dims_.action, c.action_noise, rng);
    batch.policy_in = gail::WithActionNoise(batch.policy_in, dims_.action, c.action_noise, rng);
  }
  return batch;
}

Metrics RewardModel::Update(const PolicyLearner& learner, rl::ReplayBuffer& policy,
                            rl::ReplayBuffer& expert, const PolicySideRows& extra, Rng& rng) {
  MetricMeans mean;
  for (int k = 0; k < disc_->Config().updates_per_cycle; ++k) {
    // one step of D on eq. 8's batch
    const gail::DiscriminatorBatch batch = BatchFor(learner, policy, expert, extra, rng);
    const gail::DiscriminatorMetrics m = disc_->Update(batch.expert_in, batch.policy_in);
    mean.Add("gail/loss", m.loss);
    mean.Add("gail/accuracy", m.accuracy);
    mean.Add("gail/grad_penalty", m.grad_penalty);
  }
  return mean.Means();
}

void RewardModel::Reset(const gail::DiscriminatorConfig& config) {
  disc_ =
      std::make_unique<gail::Discriminator>(dims_.obs + dims_.goal + dims_.action, config, world_);
}

void RewardModel::Save(const std::filesystem::path& dir) const {
  disc_->Save((dir / "discriminator.pt").string());
}

void RewardModel::Load(const std::filesystem::path& dir) {
  disc_->Load((dir / "discriminator.pt").string());
}

}  // namespace cfgail::train
