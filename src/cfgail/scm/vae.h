// Vae: one Gaussian VAE (encoder x -> (mu, logvar), decoder z -> x_hat) with its loss, the
// building block used twice by CausalModel (the u-VAE of eq. 4 and the m-VAE of eq. 5).
// Internal to scm. Includes LibTorch.
#pragma once

#include <torch/torch.h>

#include <utility>
#include <vector>

namespace cfgail::scm {

struct VaeLoss {
  torch::Tensor recon;  // ||d(z) - x||^2, scalar
  torch::Tensor kl;     // KL(q(z | x) || N(0, I)), scalar
  torch::Tensor total;  // recon + kl_weight * kl
};

class VaeImpl : public torch::nn::Module {
 public:
  // encoder in_dim -> hidden -> 2 * latent_dim, decoder latent_dim -> hidden -> in_dim (ReLU);
  // under `bf16` both run their hidden-layer products in bfloat16 (nn::ForwardBf16)
  VaeImpl(int in_dim, int latent_dim, const std::vector<int>& hidden, bool bf16 = false);

  // x [B, in_dim] -> (mu, logvar), each [B, latent_dim]
  std::pair<torch::Tensor, torch::Tensor> Encode(const torch::Tensor& x);
  // z [B, latent_dim] -> x_hat [B, in_dim]
  torch::Tensor Decode(const torch::Tensor& z);
  // eq. 4 / eq. 5 on x [B, in_dim]: reconstruct x from z ~ q(z | x), reparameterised
  VaeLoss Loss(const torch::Tensor& x, double kl_weight);

 private:
  int in_dim_;
  int latent_dim_;
  bool bf16_;
  torch::nn::Sequential encoder_{nullptr};
  torch::nn::Sequential decoder_{nullptr};
};
TORCH_MODULE(Vae);

}  // namespace cfgail::scm
