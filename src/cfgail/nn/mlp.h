// MLP builder and module (de)serialisation. Includes LibTorch: include it only from .cc files of
// nn/, rl/, gail/, scm/ and train/.
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

namespace cfgail::nn {

enum class Activation { kRelu, kTanh };

// Linear layers in -> hidden... -> out with `activation` between them and none after the last.
// [B, in] -> [B, out]
torch::nn::Sequential MakeMlp(int in_dim, const std::vector<int>& hidden, int out_dim,
                              Activation activation = Activation::kRelu);

// Copies every parameter of `source` into `target` (same architecture).
void CopyParameters(const torch::nn::Module& source, torch::nn::Module& target);
// target = polyak * target + (1 - polyak) * source, parameter by parameter.
void PolyakUpdate(const torch::nn::Module& source, torch::nn::Module& target, double polyak);

}  // namespace cfgail::nn
