// The matrix products behind a phase of training, counted from the layer shapes and batch sizes,
// and the time those products alone take on this machine: a phase's limit. A phase that also
// does elementwise work, casts, Adam or dispatch takes longer; time / limit says how much.
#pragma once

#include <cstdint>
#include <map>
#include <tuple>
#include <vector>

namespace cfgail::bench {

// `count` products [m, k] x [k, n], in bfloat16 (accumulating in float32) or float32
struct Product {
  int64_t m, k, n;
  bool bf16;
  long count;
};

// A Linear/activation network by its widths in, hidden..., out; under `bf16` its hidden layers'
// products run in bfloat16 and the output layer's in float32 (nn::ForwardBf16)
struct NetShape {
  std::vector<int64_t> widths;
  bool bf16 = false;
};
NetShape MakeNetShape(int in, const std::vector<int>& hidden, int out, bool bf16);

// Appends the products of one pass of `net` over `rows` rows, `times` times: the forward, the
// gradients of the layers' inputs from the output back (to the network's input if asked), the
// gradients of the weights dW = dY^T X.
void AddForward(std::vector<Product>& out, const NetShape& net, int64_t rows, long times);
void AddInputGrads(std::vector<Product>& out, const NetShape& net, int64_t rows, bool to_input,
                   long times);
void AddWeightGrads(std::vector<Product>& out, const NetShape& net, int64_t rows, long times);
// The second backward of a gradient penalty: d/dW and d/dv of each v_i = v_{i+1} W_{i+1} of the
// input-gradient chain (the top layer's v is constant), the minimum that double backward needs.
void AddPenaltyDoubleBackward(std::vector<Product>& out, const NetShape& net, int64_t rows,
                              long times);

double Gflop(const std::vector<Product>& products);

// Seconds the products take run alone (torch::mm on one thread, each shape timed once and
// cached: the median of `repeats` rounds of at least `min_seconds`).
class ProductTimer {
 public:
  ProductTimer(int repeats, double min_seconds) : repeats_(repeats), min_seconds_(min_seconds) {}
  double Seconds(const std::vector<Product>& products);

 private:
  double ShapeSeconds(const Product& p);
  int repeats_;
  double min_seconds_;
  std::map<std::tuple<int64_t, int64_t, int64_t, bool>, double> cache_;
};

}  // namespace cfgail::bench
