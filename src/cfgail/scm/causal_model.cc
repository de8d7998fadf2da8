// CausalModel: the two VAEs of the SCM (sections 3.1-3.2), their alternating update (Fig. 2),
// the deterministic encoders, counterfactual motivators (eq. 6), the inference noise mu_u*
// (section 4.3) and checkpoint files.
#include "cfgail/scm/causal_model.h"

#include <string>

#include "cfgail/core/error.h"
#include "cfgail/core/phase_times.h"
#include "cfgail/nn/archive.h"
#include "cfgail/nn/data_parallel.h"
#include "cfgail/scm/vae.h"

namespace cfgail::scm {
namespace {

const char* const kWhere = "scm config";

}  // namespace

void ScmConfig::Validate() const { CheckFieldRanges(*this, kWhere); }

Json ScmConfig::ToJson() const { return ConfigToJson(*this); }

ScmConfig ScmConfig::FromJson(const Json& j) {
  ScmConfig c;
  ConfigFromJson(j, kWhere, c);
  c.Validate();
  return c;
}

struct CausalModel::Impl {
  int s_dim, g_dim, a_dim;
  Vae u_vae;  // q^u(u | s, g, a), d^u(u) -> (s, g, a)
  Vae m_vae;  // q^m(m | s, g, u), d^m(m) -> (s, g, u)
  torch::optim::Adam u_optimiser, m_optimiser;
  torch::Tensor mu_u_star;                        // [u_dim] float64, running mean of e_u
  int64_t mu_u_count = 0;                         // rows behind mu_u_star
  std::vector<torch::Tensor> u_params, m_params;  // the VAEs' parameters' handles, listed once
  Collective* world;  // the ranks whose gradients each step averages (null: one process)

  Impl(int s, int g, int a, const ScmConfig& config, Collective* world_in)
      : s_dim(s),
        g_dim(g),
        a_dim(a),
        u_vae(s + g + a, config.u_dim, config.hidden, config.bf16_matmul),
        m_vae(s + g + config.u_dim, config.m_dim, config.hidden, config.bf16_matmul),
        u_optimiser(u_vae->parameters(), torch::optim::AdamOptions(config.lr)),
        m_optimiser(m_vae->parameters(), torch::optim::AdamOptions(config.lr)),
        mu_u_star(torch::zeros({config.u_dim}, torch::kFloat64)),
        u_params(u_vae->parameters()),
        m_params(m_vae->parameters()),
        world(world_in) {
    // every rank starts from rank 0's weights
    nn::BroadcastFromRank0(u_params, world);
    nn::BroadcastFromRank0(m_params, world);
  }

  // s [B, s_dim], g [B, g_dim], third [B, third_dim] -> [B, s_dim + g_dim + third_dim]
  torch::Tensor Join(const torch::Tensor& s, const torch::Tensor& g, const torch::Tensor& third,
                     int third_dim, const char* third_name) const {
    TORCH_CHECK(s.dim() == 2 && s.size(1) == s_dim, "CausalModel: expected s [B, ", s_dim,
                "], got ", s.sizes());
    TORCH_CHECK(g.dim() == 2 && g.size(1) == g_dim && g.size(0) == s.size(0),
                "CausalModel: expected g [", s.size(0), ", ", g_dim, "], got ", g.sizes());
    TORCH_CHECK(third.dim() == 2 && third.size(1) == third_dim && third.size(0) == s.size(0),
                "CausalModel: expected ", third_name, " [", s.size(0), ", ", third_dim, "], got ",
                third.sizes());
    return torch::cat({s, g, third}, /*dim=*/1);
  }

  // the architecture a checkpoint must match
  std::string Signature(const ScmConfig& config) const {
    return Json{{"module", "causal_model"}, {"s_dim", s_dim},        {"g_dim", g_dim},
                {"a_dim", a_dim},           {"u_dim", config.u_dim}, {"m_dim", config.m_dim},
                {"hidden", config.hidden}}
        .dump();
  }
};

CausalModel::CausalModel(int s_dim, int g_dim, int a_dim, const ScmConfig& config,
                         Collective* world)
    : config_(config) {
  config_.Validate();
  if (s_dim <= 0 || g_dim <= 0 || a_dim <= 0) {
    throw Error("CausalModel: dimensions must be > 0, got s " + std::to_string(s_dim) + ", g " +
                std::to_string(g_dim) + ", a " + std::to_string(a_dim));
  }
  impl_ = std::make_shared<Impl>(s_dim, g_dim, a_dim, config_, world);
}

// s [B, s_dim], g [B, g_dim], a [B, a_dim]
ScmMetrics CausalModel::Update(const torch::Tensor& s, const torch::Tensor& g,
                               const torch::Tensor& a) {
  return Step(s, g, a).first;
}

// s [B, s_dim], g [B, g_dim], a [B, a_dim]
ScmMetrics CausalModel::UpdateAndTrackNoise(const torch::Tensor& s, const torch::Tensor& g,
                                            const torch::Tensor& a) {
  auto [metrics, e_u] = Step(s, g, a);
  AddToInferenceNoise(e_u);
  return metrics;
}

std::pair<ScmMetrics, torch::Tensor> CausalModel::Step(const torch::Tensor& s,
                                                       const torch::Tensor& g,
                                                       const torch::Tensor& a) {
  Impl& impl = *impl_;
  ScmMetrics metrics;

  // (1) the u-VAE on (s, g, a), eq. 4
  const torch::Tensor sga = impl.Join(s, g, a, impl.a_dim, "a");
  const VaeLoss u_loss = impl.u_vae->Loss(sga, config_.kl_weight);
  impl.u_optimiser.zero_grad();
  u_loss.total.backward();
  nn::AverageGradients(impl.u_params, impl.world);
  {
    ScopedPhase adam("scm/adam");
    impl.u_optimiser.step();
  }
  metrics.u_recon = u_loss.recon.item<double>();
  metrics.u_kl = u_loss.kl.item<double>();

  // (2) u ~ q^u(u | s, g, a) from the updated encoder, no gradient into the u-VAE
  torch::Tensor u, e_u;
  {
    torch::NoGradGuard no_grad;
    const auto [mu, logvar] = impl.u_vae->Encode(sga);
    u = Reparameterise(mu, logvar);
    e_u = mu;
  }

  // (3) the m-VAE on (s, g, u), eq. 5
  const VaeLoss m_loss = impl.m_vae->Loss(torch::cat({s, g, u}, /*dim=*/1), config_.kl_weight);
  impl.m_optimiser.zero_grad();
  m_loss.total.backward();
  nn::AverageGradients(impl.m_params, impl.world);
  {
    ScopedPhase adam("scm/adam");
    impl.m_optimiser.step();
  }
  metrics.m_recon = m_loss.recon.item<double>();
  metrics.m_kl = m_loss.kl.item<double>();
  return {metrics, e_u};
}

// e_u(s, g, a) = mu_u: [B, u_dim]
torch::Tensor CausalModel::EncodeU(const torch::Tensor& s, const torch::Tensor& g,
                                   const torch::Tensor& a) {
  torch::NoGradGuard no_grad;
  return impl_->u_vae->Encode(impl_->Join(s, g, a, impl_->a_dim, "a")).first;
}

// e_m(s, g, u) = mu_m: [B, m_dim]
torch::Tensor CausalModel::EncodeM(const torch::Tensor& s, const torch::Tensor& g,
                                   const torch::Tensor& u) {
  torch::NoGradGuard no_grad;
  return impl_->m_vae->Encode(impl_->Join(s, g, u, config_.u_dim, "u")).first;
}

// eq. 6: abduction u = e_u(s, g, a), intervention g -> g', prediction e_m(s, g', u): [B, m_dim]
torch::Tensor CausalModel::CounterfactualMotivator(const torch::Tensor& s, const torch::Tensor& g,
                                                   const torch::Tensor& a,
                                                   const torch::Tensor& g_prime) {
  return EncodeM(s, g_prime, EncodeU(s, g, a));
}

// eq. 9-10: e_m(s, g, mu_u*) with mu_u* on every row: [B, m_dim]
torch::Tensor CausalModel::Motivator(const torch::Tensor& s, const torch::Tensor& g) {
  const torch::Tensor u = InferenceNoise().to(s.dtype()).expand({s.size(0), config_.u_dim});
  return EncodeM(s, g, u);
}

// section 4.3: count-weighted running mean of e_u over every row ever passed
void CausalModel::UpdateInferenceNoise(const torch::Tensor& s, const torch::Tensor& g,
                                       const torch::Tensor& a) {
  AddToInferenceNoise(EncodeU(s, g, a));
}

// e_u [B, u_dim]
void CausalModel::AddToInferenceNoise(const torch::Tensor& e_u) {
  Impl& impl = *impl_;
  int64_t n = e_u.size(0);
  torch::Tensor batch_mean;
  if (SizeOf(impl.world) == 1) {
    if (n == 0) return;
    batch_mean = e_u.to(torch::kFloat64).mean(0);
  } else {
    // the rows of every rank: [sum of e_u over the rows | rows], summed over the ranks
    torch::Tensor sums = torch::cat(
        {e_u.to(torch::kFloat64).sum(0), torch::tensor({static_cast<double>(n)}, torch::kFloat64)});
    impl.world->Sum(sums.data_ptr<double>(), sums.numel());
    n = static_cast<int64_t>(sums[-1].item<double>());
    if (n == 0) return;
    batch_mean = sums.narrow(0, 0, config_.u_dim) / static_cast<double>(n);
  }
  impl.mu_u_count += n;
  impl.mu_u_star += (batch_mean - impl.mu_u_star) * (static_cast<double>(n) / impl.mu_u_count);
}

// [u_dim] float32
torch::Tensor CausalModel::InferenceNoise() const { return impl_->mu_u_star.to(torch::kFloat32); }

torch::OrderedDict<std::string, torch::Tensor> CausalModel::MotivatorEncoderParameters() const {
  torch::OrderedDict<std::string, torch::Tensor> encoder;
  for (const auto& item : impl_->m_vae->named_parameters()) {
    if (item.key().rfind("encoder.", 0) == 0) encoder.insert(item.key().substr(8), item.value());
  }
  return encoder;
}

std::vector<torch::Tensor> CausalModel::State() const {
  std::vector<torch::Tensor> all = impl_->u_vae->parameters();
  for (const torch::Tensor& p : impl_->m_vae->parameters()) all.push_back(p);
  all.push_back(impl_->mu_u_star);
  return all;
}

void CausalModel::Save(const std::string& path) const {
  // both VAEs, both optimisers and mu_u* in one archive
  Impl& impl = *impl_;
  torch::serialize::OutputArchive archive;
  nn::WriteState(archive, "u_vae", *impl.u_vae);
  nn::WriteState(archive, "m_vae", *impl.m_vae);
  nn::WriteState(archive, "u_optimiser", impl.u_optimiser);
  nn::WriteState(archive, "m_optimiser", impl.m_optimiser);
  archive.write("mu_u_star", impl.mu_u_star);
  archive.write("mu_u_count", torch::tensor(impl.mu_u_count, torch::kInt64));
  nn::SaveArchive(archive, impl.Signature(config_), path);
}

void CausalModel::Load(const std::string& path) {
  Impl& impl = *impl_;
  nn::LoadArchive(path, "causal model", impl.Signature(config_),
                  [&impl](torch::serialize::InputArchive& archive) {
                    nn::ReadState(archive, "u_vae", *impl.u_vae);
                    nn::ReadState(archive, "m_vae", *impl.m_vae);
                    nn::ReadState(archive, "u_optimiser", impl.u_optimiser);
                    nn::ReadState(archive, "m_optimiser", impl.m_optimiser);
                    torch::Tensor mu_u_star, mu_u_count;
                    archive.read("mu_u_star", mu_u_star);
                    archive.read("mu_u_count", mu_u_count);
                    impl.mu_u_star = mu_u_star.to(torch::kFloat64).clone();
                    impl.mu_u_count = mu_u_count.item<int64_t>();
                  });
}

}  // namespace cfgail::scm

namespace cfgail {
const std::vector<std::string>& EnumNames<scm::CounterfactualSource>::Get() {
  static const std::vector<std::string> names = {"policy", "expert"};
  return names;
}
}  // namespace cfgail
