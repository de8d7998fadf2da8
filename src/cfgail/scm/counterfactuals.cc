#include "cfgail/scm/counterfactuals.h"

#include <algorithm>
#include <cmath>

#include "cfgail/core/phase_times.h"
#include "cfgail/nn/tensor_rows.h"

namespace cfgail::scm {

CounterfactualGoals SampleCounterfactualGoals(const std::vector<float>& g_raw, int goal_dim,
                                              const ScmConfig& config,
                                              const nn::Normaliser& goal_norm, Rng& rng) {
  const int sources = static_cast<int>(g_raw.size()) / goal_dim;
  const int count = std::max(1, static_cast<int>(std::lround(config.cf_per_sample * sources)));
  CounterfactualGoals out;
  out.rows.resize(count);
  out.raw.resize(static_cast<size_t>(count) * goal_dim);
  // intervention: g' ~ N(g, diag(sigma^2)), in env units
  for (int i = 0; i < count; ++i) {
    out.rows[i] = i % sources;
    for (int k = 0; k < goal_dim; ++k) {
      out.raw[i * goal_dim + k] =
          g_raw[out.rows[i] * goal_dim + k] + static_cast<float>(config.cf_sigma * rng.Normal());
    }
  }
  out.normalised = nn::NormalisedRows(goal_norm, out.raw, count);
  out.index = torch::tensor(out.rows, torch::kInt64);
  return out;
}

Counterfactuals Intervene(const torch::Tensor& s, const std::vector<float>& g_raw, int goal_dim,
                          const ScmConfig& config, const nn::Normaliser& goal_norm, Rng& rng) {
  ScopedPhase phase("cf/goals");
  Counterfactuals cf;
  cf.goals = SampleCounterfactualGoals(g_raw, goal_dim, config, goal_norm, rng);
  cf.s = s.index_select(0, cf.goals.index);
  return cf;
}

Counterfactuals MakeCounterfactuals(CausalModel& model, const torch::Tensor& s,
                                    const torch::Tensor& g, const torch::Tensor& a,
                                    const std::vector<float>& g_raw,
                                    const nn::Normaliser& goal_norm, Rng& rng, const Actor& actor) {
  Counterfactuals cf =
      Intervene(s, g_raw, static_cast<int>(g.size(1)), model.Config(), goal_norm, rng);
  // abduction and prediction: m' = e_m(s, g', e_u(s, g, a)) (eq. 6)
  ScopedPhase phase("cf/motivators");
  cf.m_prime =
      model.CounterfactualMotivator(cf.s, g.index_select(0, cf.goals.index),
                                    a.index_select(0, cf.goals.index), cf.goals.normalised);
  // the current policy's action for the counterfactual motivator
  cf.a_prime = actor(cf.s, cf.goals.normalised, cf.m_prime);
  return cf;
}

}  // namespace cfgail::scm
