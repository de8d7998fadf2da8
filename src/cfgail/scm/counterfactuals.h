// scm: counterfactual data (sections 3.2.2 and 4.2). For source tuples (s, g, a):
// intervention g' ~ N(g, diag(sigma^2)) (eq. 8's relabelling), abduction and prediction
// m' = e_m(s, g', e_u(s, g, a)) (eq. 6), and the counterfactual action a' = pi(s, g', m') of the
// current policy, passed in as a function (scm never sees the RL code). The rows
// (s, g', a') are eq. 8's D_pi^cf. Inputs are normalised; goals are perturbed in env units and
// normalised with the caller's goal normaliser. Includes LibTorch.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <functional>
#include <vector>

#include "cfgail/core/rng.h"
#include "cfgail/nn/normaliser.h"
#include "cfgail/scm/causal_model.h"

namespace cfgail::scm {

// The actor: pi(s, g, m) [B, action] from normalised s [B, obs], g [B, goal] and m [B, m_dim].
using Actor = std::function<torch::Tensor(const torch::Tensor& s, const torch::Tensor& g,
                                          const torch::Tensor& m)>;

// Counterfactual goals for N = max(1, round(cf_per_sample * B)) source rows; g' number i
// perturbs source row i % B.
struct CounterfactualGoals {
  std::vector<int64_t> rows;  // [N] the source row of each g'
  torch::Tensor index;        // [N] the same rows as an int64 tensor
  std::vector<float> raw;     // [N * goal] g' in env units
  torch::Tensor normalised;   // [N, goal]
};

// g' = g + sigma * eps, eps ~ N(0, I) from `rng`, for the source goals `g_raw` [B * goal] (env
// units); sigma and the count from `config` (cf_sigma, cf_per_sample).
CounterfactualGoals SampleCounterfactualGoals(const std::vector<float>& g_raw, int goal_dim,
                                              const ScmConfig& config,
                                              const nn::Normaliser& goal_norm, Rng& rng);

// eq. 8's counterfactual rows for one set of goals.
struct Counterfactuals {
  CounterfactualGoals goals;
  torch::Tensor s;        // [N, obs] the source states
  torch::Tensor m_prime;  // [N, m_dim] eq. 6
  torch::Tensor a_prime;  // [N, action] pi(s, g', m')
};

// The intervention of eq. 8 alone for source rows with states s [B, obs] and goals g_raw
// [B * goal] (env units): goals g' (SampleCounterfactualGoals) and their source states s [N, obs];
// m_prime and a_prime undefined. MakeCounterfactuals and the plain policy's counterfactuals (no
// SCM) both start here.
Counterfactuals Intervene(const torch::Tensor& s, const std::vector<float>& g_raw, int goal_dim,
                          const ScmConfig& config, const nn::Normaliser& goal_norm, Rng& rng);

// D_pi^cf of eq. 8 for source tuples s [B, obs], g [B, goal], a [B, action] (normalised) whose
// goals are g_raw [B * goal] in env units.
Counterfactuals MakeCounterfactuals(CausalModel& model, const torch::Tensor& s,
                                    const torch::Tensor& g, const torch::Tensor& a,
                                    const std::vector<float>& g_raw,
                                    const nn::Normaliser& goal_norm, Rng& rng, const Actor& actor);

}  // namespace cfgail::scm
