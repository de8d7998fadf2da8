// nn: row-major float arrays to and from [n, d] tensors, the conversion every caller of the
// networks needs (replay batches in, actions and D values out). Includes LibTorch.
#pragma once

#include <torch/torch.h>

#include <vector>

#include "cfgail/nn/normaliser.h"

namespace cfgail::nn {

// [n, d] float32 tensor holding a copy of `data` (n * d values, row-major).
torch::Tensor RowsTensor(const float* data, int n, int d);

// [n, norm.Dim()] tensor of `raw` (n rows) normalised by `norm`.
torch::Tensor NormalisedRows(const Normaliser& norm, const std::vector<float>& raw, int n);

// The values of `t` as float32, row-major.
std::vector<float> TensorValues(const torch::Tensor& t);

}  // namespace cfgail::nn
