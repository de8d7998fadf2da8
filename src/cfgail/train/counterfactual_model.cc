#include "cfgail/train/counterfactual_model.h"

#include "cfgail/core/phase_times.h"
#include "cfgail/nn/tensor_rows.h"

namespace cfgail::train {

int MotivatorActorInDim(const TrainConfig& c, AgentDims d) {
  return c.PolicyOnMotivatorOnly() ? c.scm.m_dim : d.obs + d.goal + c.scm.m_dim;
}

CounterfactualModel::CounterfactualModel(const TrainConfig& config, AgentDims dims,
                                         Collective* world, PolicyLearner& learner)
    : config_(config),
      dims_(dims),
      learner_(learner),
      scm_(dims.obs, dims.goal, dims.action, config.scm, world) {}

torch::Tensor CounterfactualModel::WithMotivator(const torch::Tensor& s, const torch::Tensor& g,
                                                 const torch::Tensor& m) const {
  return config_.PolicyOnMotivatorOnly() ? m : torch::cat({s, g, m}, 1);
}

// the actor's input with the motivator m = e_m(s, g, mu_u*) (eq. 9-10)
torch::Tensor CounterfactualModel::Batch(const torch::Tensor& s, const torch::Tensor& g) {
  return WithMotivator(s, g, scm_.Motivator(s, g));
}

std::vector<float> CounterfactualModel::One(const std::vector<float>& s,
                                            const std::vector<float>& g) {
  return nn::TensorValues(
      Batch(nn::RowsTensor(s.data(), 1, dims_.obs), nn::RowsTensor(g.data(), 1, dims_.goal)));
}

Metrics CounterfactualModel::Pretrain(rl::ReplayBuffer& expert) {
  // Algorithm 1: D_SCM <- D_E, n updates of eq. 4 and eq. 5
  MetricMeans mean;
  for (int k = 0; k < config_.scm.pretrain_iterations; ++k) {
    Rows e;
    {
      ScopedPhase phase("scm/sampling");
      e = learner_.Sample(expert, config_.scm.batch_size, config_.future_p);
    }
    ScopedPhase phase("scm/update");
    const scm::ScmMetrics m = scm_.UpdateAndTrackNoise(e.s, e.g, e.a);
    mean.Add("scm/pretrain_u_recon", m.u_recon);
    mean.Add("scm/pretrain_m_recon", m.m_recon);
  }
  return mean.Means();
}

Metrics CounterfactualModel::Finetune(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert) {
  // section 4.1: D_SCM <- D_E u D_pi, half of each batch from either, eq. 4 and eq. 5
  const scm::ScmConfig& c = config_.scm;
  MetricMeans mean;
  for (int k = 0; k < c.updates_per_cycle; ++k) {
    Rows r;
    {
      ScopedPhase phase("scm/sampling");
      const rl::RewardFn& reward = learner_.EnvReward();
      rl::TransitionBatch b = expert.Sample(c.batch_size / 2, config_.future_p, reward);
      AppendTransitions(b,
                        policy.Sample(c.batch_size - c.batch_size / 2, config_.future_p, reward));
      r = learner_.Normalise(b);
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
scm::Counterfactuals CounterfactualModel::Counterfactuals(const Rows& source, Rng& rng) {
  const scm::Actor actor = [this](const torch::Tensor& s, const torch::Tensor& g,
                                  const torch::Tensor& m) {
    ScopedPhase phase("cf/actions");
    return learner_.Ddpg().Act(WithMotivator(s, g, m));
  };
  return scm::MakeCounterfactuals(scm_, source.s, source.g, source.a, source.g_raw,
                                  learner_.GoalNorm(), rng, actor);
}

torch::Tensor CounterfactualModel::CounterfactualRows(const Rows& policy, const Rows& expert,
                                                      Rng& rng) {
  ScopedPhase phase("cf/rows");
  const bool from_expert = config_.scm.cf_source == scm::CounterfactualSource::kExpert;
  const scm::Counterfactuals cf = Counterfactuals(from_expert ? expert : policy, rng);
  return gail::JoinTuples({cf.s, cf.goals.normalised, cf.a_prime});
}

NamedTensors CounterfactualModel::PolicyTensors() const {
  NamedTensors named;
  for (const auto& p : scm_.MotivatorEncoderParameters()) {
    named.emplace_back("scm.m_encoder." + p.key(), p.value().detach().clone());
  }
  named.emplace_back("scm.mu_u_star", scm_.InferenceNoise());
  return named;
}

void CounterfactualModel::Save(const std::filesystem::path& dir) const {
  scm_.Save((dir / "scm.pt").string());
}

void CounterfactualModel::Load(const std::filesystem::path& dir) {
  scm_.Load((dir / "scm.pt").string());
}

}  // namespace cfgail::train
