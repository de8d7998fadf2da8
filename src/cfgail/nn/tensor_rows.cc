#include "cfgail/nn/tensor_rows.h"

namespace cfgail::nn {

torch::Tensor RowsTensor(const float* data, int n, int d) {
  return torch::from_blob(const_cast<float*>(data), {n, d}, torch::kFloat32).clone();
}

torch::Tensor NormalisedRows(const Normaliser& norm, const std::vector<float>& raw, int n) {
  std::vector<float> out(raw.size());
  norm.Normalise(raw.data(), n, out.data());
  return RowsTensor(out.data(), n, norm.Dim());
}

std::vector<float> TensorValues(const torch::Tensor& t) {
  const torch::Tensor c = t.contiguous().to(torch::kFloat32);
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

}  // namespace cfgail::nn
