// The Gaussian VAE block and the loss terms of eq. 4 and eq. 5.
#include "cfgail/scm/vae.h"

#include "cfgail/nn/mlp.h"
#include "cfgail/scm/causal_model.h"

namespace cfgail::scm {

// mu, logvar [B, k] -> scalar: 0.5 * sum_k (mu^2 + exp(logvar) - 1 - logvar), batch mean
torch::Tensor GaussianKl(const torch::Tensor& mu, const torch::Tensor& logvar) {
  TORCH_CHECK(mu.sizes() == logvar.sizes() && mu.dim() == 2, "GaussianKl: expected mu and logvar ",
              "[B, k] of one shape, got ", mu.sizes(), " and ", logvar.sizes());
  return (0.5 * (mu.pow(2) + logvar.exp() - 1.0 - logvar)).sum(1).mean();
}

// [B, d] x [B, d] -> scalar
torch::Tensor SquaredError(const torch::Tensor& recon, const torch::Tensor& target) {
  TORCH_CHECK(recon.sizes() == target.sizes() && recon.dim() == 2,
              "SquaredError: expected two [B, d] tensors of one shape, got ", recon.sizes(),
              " and ", target.sizes());
  return (recon - target).pow(2).sum(1).mean();
}

// mu, logvar [B, k] -> [B, k]
torch::Tensor Reparameterise(const torch::Tensor& mu, const torch::Tensor& logvar) {
  return mu + (0.5 * logvar).exp() * torch::randn_like(mu);
}

VaeImpl::VaeImpl(int in_dim, int latent_dim, const std::vector<int>& hidden, bool bf16)
    : in_dim_(in_dim), latent_dim_(latent_dim), bf16_(bf16) {
  encoder_ = register_module("encoder", nn::MakeMlp(in_dim, hidden, 2 * latent_dim));
  decoder_ = register_module("decoder", nn::MakeMlp(latent_dim, hidden, in_dim));
}

// x [B, in_dim] -> (mu, logvar) [B, latent_dim] each
std::pair<torch::Tensor, torch::Tensor> VaeImpl::Encode(const torch::Tensor& x) {
  TORCH_CHECK(x.dim() == 2 && x.size(1) == in_dim_, "Vae: expected input [B, ", in_dim_, "], got ",
              x.sizes());
  const torch::Tensor out = bf16_ ? nn::ForwardBf16(encoder_, x) : encoder_->forward(x);
  const auto halves = out.chunk(2, /*dim=*/1);
  return {halves[0], halves[1]};
}

// z [B, latent_dim] -> [B, in_dim]
torch::Tensor VaeImpl::Decode(const torch::Tensor& z) {
  return bf16_ ? nn::ForwardBf16(decoder_, z) : decoder_->forward(z);
}

// x [B, in_dim] -> losses (eq. 4 for the u-VAE, eq. 5 for the m-VAE)
VaeLoss VaeImpl::Loss(const torch::Tensor& x, double kl_weight) {
  const auto [mu, logvar] = Encode(x);
  const torch::Tensor recon = SquaredError(Decode(Reparameterise(mu, logvar)), x);
  const torch::Tensor kl = GaussianKl(mu, logvar);
  return {recon, kl, recon + kl_weight * kl};
}

}  // namespace cfgail::scm
