// scm: the structural causal model of the paper (sections 3.1-3.2) learned as two VAEs:
// the u-VAE q^u(u | s, g, a) with decoder d^u(u) -> (s, g, a) (eq. 4), and the m-VAE
// q^m(m | s, g, u) with decoder d^m(m) -> (s, g, u) (eq. 5), updated alternately (Fig. 2);
// the deterministic encoders e_u, e_m, the inference noise mu_u* (section 4.3) and the
// counterfactual motivator m' = e_m(s, g', e_u(s, g, a)) (eq. 6). Inputs are normalised by the
// caller. Includes LibTorch.
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

#include "cfgail/core/collective.h"
#include "cfgail/core/config_fields.h"
#include "cfgail/core/json.h"

namespace cfgail::scm {

// Where eq. 8's counterfactuals start from: the policy's (s, g, a) as eq. 8 and Algorithm 1 write
// (s, g) ~ D_pi ("policy"), or the expert demonstrations as the text of section 4.2 says
// ("expert").
enum class CounterfactualSource { kPolicy, kExpert };

struct ScmConfig {
  int u_dim = 8;                         // size of the exogenous noise u
  int m_dim = 16;                        // size of the motivator m
  std::vector<int> hidden = {256, 256};  // encoder and decoder widths of both VAEs
  double lr = 1e-3;
  double kl_weight = 1.0;  // weight of the KL term in eq. 4 and eq. 5
  int batch_size = 256;
  int pretrain_iterations = 2000;  // Algorithm 1, n
  int updates_per_cycle = 10;      // finetuning steps per cycle
  // counterfactuals (eq. 6 and eq. 8's D_pi^cf)
  double cf_sigma = 0.05;      // std (m) of g' ~ N(g, diag(sigma^2))
  double cf_per_sample = 1.0;  // counterfactual rows per source row on D's policy side
  CounterfactualSource cf_source = CounterfactualSource::kPolicy;
  // both VAEs' hidden-layer products in bfloat16 (nn::ForwardBf16), as ddpg.bf16_matmul
  bool bf16_matmul = false;

  template <typename Self, typename Visit>
  static void Fields(Self& c, Visit&& visit) {
    visit("u_dim", c.u_dim, {"[1, 65536]", "size of the exogenous noise u"});
    visit("m_dim", c.m_dim, {"[1, 65536]", "size of the motivator m"});
    visit("hidden", c.hidden, {"[1, 1048576]", "encoder and decoder widths of both VAEs", 1});
    visit("lr", c.lr, {"(0, inf)", "Adam learning rate of both VAEs"});
    visit("kl_weight", c.kl_weight, {"[0, inf)", "weight of the KL term in eq. 4 and eq. 5"});
    visit("batch_size", c.batch_size, {"[1, 1048576]", "rows of an SCM batch"});
    visit("pretrain_iterations", c.pretrain_iterations,
          {"[0, 100000000]", "SCM updates on the demos before training (Algorithm 1, n)"});
    visit("updates_per_cycle", c.updates_per_cycle,
          {"[0, 1000000]", "SCM finetuning updates per cycle"});
    visit("cf_sigma", c.cf_sigma,
          {"[0, inf)", "std (m) of the counterfactual goals g' ~ N(g, sigma^2)"});
    visit("cf_per_sample", c.cf_per_sample,
          {"(0, 64]", "counterfactual rows per source row on D's policy side"});
    visit("cf_source", c.cf_source,
          {"", "where counterfactuals start: the policy's rows (eq. 8) or the demos"});
    visit("bf16_matmul", c.bf16_matmul, {"", "both VAEs' hidden-layer products in bfloat16"});
  }

  void Validate() const;
  Json ToJson() const;
  static ScmConfig FromJson(const Json& j);
};

// KL(N(mu, exp(logvar)) || N(0, I)), summed over latent dims, averaged over the batch.
// mu, logvar [B, k] -> scalar
torch::Tensor GaussianKl(const torch::Tensor& mu, const torch::Tensor& logvar);
// ||recon - target||^2 summed over dims, averaged over the batch. [B, d] x [B, d] -> scalar
torch::Tensor SquaredError(const torch::Tensor& recon, const torch::Tensor& target);
// u = mu + exp(logvar / 2) * eps, eps ~ N(0, I) (reparameterisation) [B, k]
torch::Tensor Reparameterise(const torch::Tensor& mu, const torch::Tensor& logvar);

struct ScmMetrics {
  double u_recon = 0.0, u_kl = 0.0;  // eq. 4 terms
  double m_recon = 0.0, m_kl = 0.0;  // eq. 5 terms
};

class CausalModel {
 public:
  // With a `world` of several ranks (core/collective.h) both VAEs start from rank 0's initial
  // weights, every step averages their gradients over the ranks first, and mu_u* is the running
  // mean over the rows of all ranks.
  CausalModel(int s_dim, int g_dim, int a_dim, const ScmConfig& config,
              Collective* world = nullptr);

  // One alternating step (Fig. 2): update the u-VAE on (s, g, a) with eq. 4, sample u from the
  // updated q^u, update the m-VAE on (s, g, u) with eq. 5. s [B, s_dim], g [B, g_dim], a [B,
  // a_dim].
  ScmMetrics Update(const torch::Tensor& s, const torch::Tensor& g, const torch::Tensor& a);
  // Update, then mu_u* over the same rows from the e_u the step drew u around (the updated
  // encoder's): what UpdateInferenceNoise(s, g, a) right after Update computes, without
  // encoding the rows a second time.
  ScmMetrics UpdateAndTrackNoise(const torch::Tensor& s, const torch::Tensor& g,
                                 const torch::Tensor& a);

  // e_u(s, g, a) = mu_u [B, u_dim], no gradient.
  torch::Tensor EncodeU(const torch::Tensor& s, const torch::Tensor& g, const torch::Tensor& a);
  // e_m(s, g, u) = mu_m [B, m_dim], no gradient.
  torch::Tensor EncodeM(const torch::Tensor& s, const torch::Tensor& g, const torch::Tensor& u);
  // eq. 6: e_m(s, g', e_u(s, g, a)) [B, m_dim].
  torch::Tensor CounterfactualMotivator(const torch::Tensor& s, const torch::Tensor& g,
                                        const torch::Tensor& a, const torch::Tensor& g_prime);
  // eq. 9-10 input: e_m(s, g, mu_u*) [B, m_dim].
  torch::Tensor Motivator(const torch::Tensor& s, const torch::Tensor& g);

  // mu_u*: the running mean of e_u over all expert and policy tuples seen by
  // UpdateInferenceNoise (section 4.3). s, g, a as in Update.
  void UpdateInferenceNoise(const torch::Tensor& s, const torch::Tensor& g, const torch::Tensor& a);
  torch::Tensor InferenceNoise() const;  // [u_dim]
  // the m-VAE encoder's parameters by their Sequential names ("0.weight", ...: Linear layers with
  // ReLU between them; its output [2 * m_dim] is (mu, logvar), e_m its mu)
  torch::OrderedDict<std::string, torch::Tensor> MotivatorEncoderParameters() const;

  void Save(const std::string& path) const;
  void Load(const std::string& path);
  const ScmConfig& Config() const { return config_; }
  // both VAEs' parameters, then mu_u* [u_dim] (float64)
  std::vector<torch::Tensor> State() const;

 private:
  // Update's step; also returns e_u(s, g, a) [B, u_dim] of the updated u-encoder
  std::pair<ScmMetrics, torch::Tensor> Step(const torch::Tensor& s, const torch::Tensor& g,
                                            const torch::Tensor& a);
  // mu_u* <- the count-weighted mean with the rows of e_u [B, u_dim]
  void AddToInferenceNoise(const torch::Tensor& e_u);

  struct Impl;
  std::shared_ptr<Impl> impl_;
  ScmConfig config_;
};

}  // namespace cfgail::scm

namespace cfgail {
template <>
struct EnumNames<scm::CounterfactualSource> {
  static const std::vector<std::string>& Get();  // "policy", "expert"
};
}  // namespace cfgail
