#include "bench/matmul_limits.h"

#include <torch/torch.h>

#include <algorithm>
#include <chrono>

#include "bench/bench.h"

namespace cfgail::bench {
namespace {

using Clock = std::chrono::steady_clock;

// layer i maps widths[i] to widths[i + 1]; all but the output layer run in bfloat16 under bf16
bool LayerBf16(const NetShape& net, size_t layer) {
  return net.bf16 && layer + 2 < net.widths.size();
}

size_t Layers(const NetShape& net) { return net.widths.size() - 1; }

}  // namespace

NetShape MakeNetShape(int in, const std::vector<int>& hidden, int out, bool bf16) {
  NetShape net;
  net.widths.push_back(in);
  net.widths.insert(net.widths.end(), hidden.begin(), hidden.end());
  net.widths.push_back(out);
  net.bf16 = bf16;
  return net;
}

void AddForward(std::vector<Product>& out, const NetShape& net, int64_t rows, long times) {
  const auto& w = net.widths;
  for (size_t i = 0; i < Layers(net); ++i) {
    out.push_back({rows, w[i], w[i + 1], LayerBf16(net, i), times});
  }
}

void AddInputGrads(std::vector<Product>& out, const NetShape& net, int64_t rows, bool to_input,
                   long times) {
  const auto& w = net.widths;
  for (size_t i = Layers(net); i-- > (to_input ? 0 : 1);) {
    out.push_back({rows, w[i + 1], w[i], LayerBf16(net, i), times});
  }
}

void AddWeightGrads(std::vector<Product>& out, const NetShape& net, int64_t rows, long times) {
  const auto& w = net.widths;
  for (size_t i = Layers(net); i-- > 0;) {
    out.push_back({w[i + 1], rows, w[i], LayerBf16(net, i), times});
  }
}

void AddPenaltyDoubleBackward(std::vector<Product>& out, const NetShape& net, int64_t rows,
                              long times) {
  const auto& w = net.widths;
  for (size_t i = Layers(net); i-- > 0;) {
    // dW_i = v_{i+1}^T dv_i, and below the top layer dv_{i+1} = dv_i W_i^T
    out.push_back({w[i + 1], rows, w[i], LayerBf16(net, i), times});
    if (i + 1 < Layers(net)) out.push_back({rows, w[i], w[i + 1], LayerBf16(net, i), times});
  }
}

double Gflop(const std::vector<Product>& products) {
  double flop = 0.0;
  for (const Product& p : products) flop += 2.0 * p.m * p.k * p.n * p.count;
  return 1e-9 * flop;
}

double ProductTimer::ShapeSeconds(const Product& p) {
  const auto key = std::make_tuple(p.m, p.k, p.n, p.bf16);
  if (auto it = cache_.find(key); it != cache_.end()) return it->second;
  const auto dtype = p.bf16 ? torch::kBFloat16 : torch::kFloat32;
  const torch::Tensor a = torch::randn({p.m, p.k}).to(dtype),
                      b = torch::randn({p.k, p.n}).to(dtype);
  torch::NoGradGuard no_grad;
  torch::mm(a, b);  // warm up
  // rounds of at least min_seconds each; the median call time
  std::vector<double> per_call;
  for (int r = 0; r < std::max(1, repeats_); ++r) {
    long calls = 0;
    const auto start = Clock::now();
    double elapsed = 0.0;
    do {
      torch::mm(a, b);
      ++calls;
      elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    } while (elapsed < min_seconds_);
    per_call.push_back(elapsed / calls);
  }
  return cache_[key] = Median(per_call);
}

double ProductTimer::Seconds(const std::vector<Product>& products) {
  double seconds = 0.0;
  for (const Product& p : products) seconds += p.count * ShapeSeconds(p);
  return seconds;
}

}  // namespace cfgail::bench
