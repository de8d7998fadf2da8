#include "cfgail/nn/data_parallel.h"

#include "cfgail/core/sha256.h"

namespace cfgail::nn {
namespace {

// the tensors, flattened into one contiguous float32 vector [sum of numel]
torch::Tensor Flatten(const std::vector<torch::Tensor>& tensors) {
  std::vector<torch::Tensor> flat;
  flat.reserve(tensors.size());
  for (const torch::Tensor& t : tensors) flat.push_back(t.reshape({-1}));
  return torch::cat(flat).contiguous();
}

// copies the slices of `flat` back into `tensors`, in order
void Unflatten(const torch::Tensor& flat, const std::vector<torch::Tensor>& tensors) {
  int64_t offset = 0;
  for (const torch::Tensor& t : tensors) {
    t.copy_(flat.narrow(0, offset, t.numel()).view_as(t));
    offset += t.numel();
  }
}

}  // namespace

void AverageGradients(const std::vector<torch::Tensor>& params, Collective* world) {
  if (SizeOf(world) == 1 || params.empty()) return;
  std::vector<torch::Tensor> grads;
  grads.reserve(params.size());
  for (const torch::Tensor& p : params) {
    TORCH_CHECK(p.grad().defined() && p.grad().scalar_type() == torch::kFloat32,
                "AverageGradients: every parameter needs a float32 gradient");
    grads.push_back(p.grad());
  }
  torch::NoGradGuard no_grad;
  torch::Tensor flat = Flatten(grads);
  world->Sum(flat.data_ptr<float>(), flat.numel());
  flat.div_(world->Size());
  Unflatten(flat, grads);
}

void BroadcastFromRank0(const std::vector<torch::Tensor>& tensors, Collective* world) {
  if (SizeOf(world) == 1 || tensors.empty()) return;
  torch::NoGradGuard no_grad;
  torch::Tensor flat = Flatten(tensors);
  TORCH_CHECK(flat.scalar_type() == torch::kFloat32, "BroadcastFromRank0: float32 tensors only");
  world->Broadcast(flat.data_ptr<float>(), flat.numel());
  Unflatten(flat, tensors);
}

std::string TensorsDigest(const std::vector<torch::Tensor>& tensors) {
  std::string bytes;
  for (const torch::Tensor& t : tensors) {
    const torch::Tensor c = t.detach().contiguous();
    bytes.append(static_cast<const char*>(c.data_ptr()), c.numel() * c.element_size());
  }
  return Sha256Hex(bytes);
}

}  // namespace cfgail::nn
