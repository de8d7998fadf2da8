#include "cfgail/nn/mlp.h"

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <ATen/autocast_mode.h>

#include "cfgail/core/error.h"
#include "cfgail/nn/blas.h"

namespace cfgail::nn {
namespace {

// y[out_padded] = b + x[in] W^T, the portable loop (axpy order, which compilers vectorise)
void LinearPortable(const float* x, int in, const float* weight_t, const float* bias,
                    int out_padded, float* y) {
  std::memcpy(y, bias, out_padded * sizeof(float));
  for (int i = 0; i < in; ++i) {
    const float xi = x[i];
    const float* row = weight_t + static_cast<long>(i) * out_padded;
    for (int o = 0; o < out_padded; ++o) y[o] += xi * row[o];
  }
}

#if defined(__x86_64__)
// y[o, o + 8 * kBlocks) with AVX2+FMA: kBlocks independent accumulators across the whole input
// (eight hide the FMA latency at two FMAs per cycle)
template <int kBlocks>
__attribute__((target("avx2,fma"))) inline void BlockAvx2(const float* x, int in,
                                                          const float* weight_t, const float* bias,
                                                          int out_padded, int o, float* y) {
  __m256 acc[kBlocks];
  for (int k = 0; k < kBlocks; ++k) acc[k] = _mm256_loadu_ps(bias + o + 8 * k);
  const float* w = weight_t + o;
  for (int i = 0; i < in; ++i, w += out_padded) {
    const __m256 xi = _mm256_broadcast_ss(x + i);
    for (int k = 0; k < kBlocks; ++k)
      acc[k] = _mm256_fmadd_ps(xi, _mm256_loadu_ps(w + 8 * k), acc[k]);
  }
  for (int k = 0; k < kBlocks; ++k) _mm256_storeu_ps(y + o + 8 * k, acc[k]);
}

__attribute__((target("avx2,fma"))) void LinearAvx2(const float* x, int in, const float* weight_t,
                                                    const float* bias, int out_padded, float* y) {
  int o = 0;
  for (; o + 64 <= out_padded; o += 64) BlockAvx2<8>(x, in, weight_t, bias, out_padded, o, y);
  for (; o < out_padded; o += 8) BlockAvx2<1>(x, in, weight_t, bias, out_padded, o, y);
}

bool HasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
}
#endif

void Linear(const float* x, int in, const float* weight_t, const float* bias, int out_padded,
            float* y) {
#if defined(__x86_64__)
  if (HasAvx2()) return LinearAvx2(x, in, weight_t, bias, out_padded, y);
#endif
  LinearPortable(x, in, weight_t, bias, out_padded, y);
}

// CPU bfloat16 autocast for a scope; the previous state is restored, and the weight-cast cache
// cleared, on exit, also when a forward throws (cached bfloat16 copies of the weights would
// otherwise outlive the next optimiser step)
struct Bf16Autocast {
  Bf16Autocast() {
    at::autocast::set_cpu_enabled(true);
    at::autocast::set_autocast_cpu_dtype(torch::kBFloat16);
  }
  ~Bf16Autocast() {
    at::autocast::set_cpu_enabled(was_enabled);
    at::autocast::set_autocast_cpu_dtype(was_dtype);
    at::autocast::clear_cache();
  }
  const bool was_enabled = at::autocast::is_cpu_enabled();
  const at::ScalarType was_dtype = at::autocast::get_autocast_cpu_dtype();
};

// `net` on x: under bf16 the layers before the last Linear one in bfloat16 (that layer and what
// follows it, e.g. a Tanh, in float32); under masked_relu each ReLU as h * 1[h > 0], the mask
// carrying no gradient. [B, in] -> [B, out] float32
torch::Tensor ForwardLayers(torch::nn::Sequential& net, const torch::Tensor& x, bool bf16,
                            bool masked_relu) {
  size_t last_linear = 0;
  for (size_t i = 0; i < net->size(); ++i) {
    if (net->ptr(i)->as<torch::nn::Linear>() != nullptr) last_linear = i;
  }
  auto layer = [&](size_t i, const torch::Tensor& h) {
    if (masked_relu && net->ptr(i)->as<torch::nn::ReLU>() != nullptr) {
      return h * (h > 0).to(h.scalar_type());
    }
    return (net->begin() + static_cast<long>(i))->forward(h);
  };
  torch::Tensor h = x;
  {
    std::optional<Bf16Autocast> autocast;
    if (bf16) {
      Bf16ProductPath();  // decided before the first bfloat16 product (CFGAIL_NO_NATIVE_BF16)
      autocast.emplace();
    }
    for (size_t i = 0; i < last_linear; ++i) h = layer(i, h);
  }
  if (bf16) h = h.to(torch::kFloat);
  for (size_t i = last_linear; i < net->size(); ++i) h = layer(i, h);
  return h;
}

}  // namespace

torch::nn::Sequential MakeMlp(int in_dim, const std::vector<int>& hidden, int out_dim,
                              Activation activation) {
  if (in_dim <= 0 || out_dim <= 0) {
    throw Error("MakeMlp: dimensions must be positive, got in " + std::to_string(in_dim) +
                ", out " + std::to_string(out_dim));
  }
  // linear layers with Glorot-uniform weights and zero biases (the TF dense default baselines
  // used), the activation between them
  torch::nn::Sequential net;
  int width = in_dim;
  for (size_t i = 0; i <= hidden.size(); ++i) {
    const int next = i < hidden.size() ? hidden[i] : out_dim;
    if (next <= 0) throw Error("MakeMlp: hidden width must be positive");
    torch::nn::Linear layer(width, next);
    torch::nn::init::xavier_uniform_(layer->weight);
    torch::nn::init::zeros_(layer->bias);
    net->push_back(layer);
    if (i < hidden.size()) {
      if (activation == Activation::kRelu) {
        net->push_back(torch::nn::ReLU());
      } else {
        net->push_back(torch::nn::Tanh());
      }
    }
    width = next;
  }
  return net;
}

void CopyParameters(const torch::nn::Module& source, torch::nn::Module& target) {
  const auto from = source.parameters();
  const auto to = target.parameters();
  TORCH_CHECK(from.size() == to.size(), "CopyParameters: architectures differ");
  torch::NoGradGuard no_grad;
  for (size_t i = 0; i < from.size(); ++i) to[i].copy_(from[i]);
}

void PolyakUpdate(const torch::nn::Module& source, torch::nn::Module& target, double polyak) {
  const auto from = source.parameters();
  const auto to = target.parameters();
  TORCH_CHECK(from.size() == to.size(), "PolyakUpdate: architectures differ");
  // target + (1 - polyak) * (source - target) = polyak * target + (1 - polyak) * source
  torch::NoGradGuard no_grad;
  for (size_t i = 0; i < from.size(); ++i) to[i].lerp_(from[i], 1.0 - polyak);
}

torch::Tensor ForwardBf16(torch::nn::Sequential& net, const torch::Tensor& x) {
  return ForwardLayers(net, x, /*bf16=*/true, /*masked_relu=*/false);
}

torch::Tensor ForwardForInputGradient(torch::nn::Sequential& net, const torch::Tensor& x,
                                      bool bf16) {
  return ForwardLayers(net, x, bf16, /*masked_relu=*/true);
}

void SetNumThreads(int threads) {
  torch::set_num_threads(threads);
  // OpenBLAS keeps its own pool; look its setter up so builds on other BLASes still link
  using SetThreads = void (*)(int);
  if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) {
    set(threads);
  }
}

void FastMlp::Refresh(const torch::nn::Sequential& net) {
  // walk the layers: each Linear starts a layer, a following ReLU/Tanh becomes its activation
  layers_.clear();
  torch::NoGradGuard no_grad;
  for (const auto& child : net->children()) {
    if (const auto* linear = child->as<torch::nn::Linear>()) {
      const auto w = linear->weight.detach().to(torch::kFloat32).contiguous();  // [out, in]
      Layer layer;
      layer.out = static_cast<int>(w.size(0));
      layer.in = static_cast<int>(w.size(1));
      if (!layers_.empty() && layers_.back().out != layer.in) {
        throw Error("FastMlp: layer widths do not chain");
      }
      layer.out_padded = (layer.out + 7) / 8 * 8;
      layer.weight_t.assign(static_cast<size_t>(layer.in) * layer.out_padded, 0.0f);
      layer.bias.assign(layer.out_padded, 0.0f);
      const float* wp = w.data_ptr<float>();
      for (int o = 0; o < layer.out; ++o) {
        for (int i = 0; i < layer.in; ++i) {
          layer.weight_t[static_cast<size_t>(i) * layer.out_padded + o] = wp[o * layer.in + i];
        }
      }
      if (linear->bias.defined()) {
        const auto b = linear->bias.detach().to(torch::kFloat32).contiguous();
        std::copy(b.data_ptr<float>(), b.data_ptr<float>() + layer.out, layer.bias.begin());
      }
      layers_.push_back(std::move(layer));
    } else if (child->as<torch::nn::ReLU>() || child->as<torch::nn::Tanh>()) {
      if (layers_.empty() || layers_.back().post != Post::kNone) {
        throw Error("FastMlp: an activation must follow a Linear layer");
      }
      layers_.back().post = child->as<torch::nn::ReLU>() ? Post::kRelu : Post::kTanh;
    } else {
      throw Error("FastMlp: unsupported layer " + child->name());
    }
  }
  if (layers_.empty()) throw Error("FastMlp: the network has no Linear layer");
  // scratch wide enough for any layer
  size_t width = 0;
  for (const auto& layer : layers_) {
    width = std::max({width, static_cast<size_t>(layer.in), static_cast<size_t>(layer.out_padded)});
  }
  buffer_a_.assign(width, 0.0f);
  buffer_b_.assign(width, 0.0f);
}

void FastMlp::Forward(const float* in, float* out) const {
  TORCH_CHECK(!layers_.empty(), "FastMlp::Forward before Refresh");
  const float* x = in;
  float* y = buffer_a_.data();
  for (const auto& layer : layers_) {
    Linear(x, layer.in, layer.weight_t.data(), layer.bias.data(), layer.out_padded, y);
    if (layer.post == Post::kRelu) {
      for (int o = 0; o < layer.out; ++o) y[o] = std::max(y[o], 0.0f);
    } else if (layer.post == Post::kTanh) {
      for (int o = 0; o < layer.out; ++o) y[o] = std::tanh(y[o]);
    }
    x = y;
    y = (y == buffer_a_.data()) ? buffer_b_.data() : buffer_a_.data();
  }
  std::copy(x, x + layers_.back().out, out);
}

}  // namespace cfgail::nn

namespace cfgail {
const std::vector<std::string>& EnumNames<nn::Activation>::Get() {
  static const std::vector<std::string> names = {"relu", "tanh"};
  return names;
}
}  // namespace cfgail
