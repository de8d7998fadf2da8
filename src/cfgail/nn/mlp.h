// MLP builder and module (de)serialisation. Includes LibTorch: include it only from .cc files of
// nn/, rl/, gail/, scm/ and train/.
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

#include "cfgail/core/config_fields.h"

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

// Forward of a Linear/activation Sequential with its hidden layers' matmuls in bfloat16 (CPU
// autocast: float32 weights are cast per call, products accumulate in float32) and the last
// Linear layer and what follows it in float32, so outputs keep float32 resolution. Autograd flows
// through it. DDPG updates ran 1.3-1.5x faster than float32 on an AVX512-BF16 CPU (`cfgail bench
// update`, rows "her" and "her bf16"). [B, in] -> [B, out] float32
torch::Tensor ForwardBf16(torch::nn::Sequential& net, const torch::Tensor& x);

// The forward of a Linear/ReLU Sequential (under `bf16` as ForwardBf16) with each ReLU written
// as z * 1[z > 0], the mask detached: the same values and first derivatives, for a function of
// the input gradient such as a gradient penalty. ReLU's second derivative is zero, but the double
// backward of torch's ReLU still carries zero tensors back through every layer of the forward
// (input and weight gradients of zeros); with the detached mask that part is never reached.
// [B, in] -> [B, out]
torch::Tensor ForwardForInputGradient(torch::nn::Sequential& net, const torch::Tensor& x,
                                      bool bf16);

// Sets LibTorch's intra-op threads and, when LibTorch runs on OpenBLAS, OpenBLAS's own pool (which
// torch::set_num_threads leaves alone), so "one thread" means one core.
void SetNumThreads(int threads);

// Batch-1 forward of a Linear/ReLU/Tanh Sequential from cached contiguous float weights, for
// rollouts: no autograd, no dispatch, no allocation per call (AVX2+FMA when the CPU has it).
// Call Refresh again after the network's weights change.
class FastMlp {
 public:
  // Copies the weights of `net`; throws Error on a layer other than Linear, ReLU or Tanh.
  void Refresh(const torch::nn::Sequential& net);
  // [in_dim] -> [out_dim]
  void Forward(const float* in, float* out) const;

  int InDim() const { return layers_.empty() ? 0 : layers_.front().in; }
  int OutDim() const { return layers_.empty() ? 0 : layers_.back().out; }

 private:
  enum class Post { kNone, kRelu, kTanh };
  struct Layer {
    int in = 0, out = 0, out_padded = 0;  // out_padded: out rounded up to a multiple of 8
    std::vector<float> weight_t;          // [in, out_padded], transposed, zero padded
    std::vector<float> bias;              // [out_padded]
    Post post = Post::kNone;
  };
  std::vector<Layer> layers_;
  mutable std::vector<float> buffer_a_, buffer_b_;
};

}  // namespace cfgail::nn

namespace cfgail {
template <>
struct EnumNames<nn::Activation> {
  static const std::vector<std::string>& Get();  // "relu", "tanh"
};
}  // namespace cfgail
