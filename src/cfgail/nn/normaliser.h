// nn: network builders, the running observation/goal Normaliser and module save/load helpers.
// This header is LibTorch-free so rollouts and buffers can use it; mlp.h holds the torch parts.
#pragma once

#include <string>
#include <vector>

#include "cfgail/core/collective.h"
#include "cfgail/core/config_fields.h"
#include "cfgail/core/json.h"

namespace cfgail::nn {

struct NormaliserConfig {
  double eps = 0.01;        // floor of the std (baselines norm_eps)
  double clip_raw = 200.0;  // raw values are clipped to [-clip_raw, clip_raw] first (clip_obs)
  double clip_range = 5.0;  // normalised values are clipped to [-clip_range, clip_range]

  template <typename Self, typename Visit>
  static void Fields(Self& c, Visit&& visit) {
    visit("eps", c.eps, {"(0, inf)", "floor of the std of observations and goals"});
    visit("clip_raw", c.clip_raw, {"(0, inf)", "raw values are clipped to +-clip_raw first"});
    visit("clip_range", c.clip_range,
          {"(0, inf)", "normalised values are clipped to +-clip_range"});
  }
};

// Running mean/std over every value ever added, per dimension (sums kept in double).
// normalise(x) = clip((clip(x, +-clip_raw) - mean) / max(std, eps), +-clip_range)
// With a `world` of several ranks, every Update is collective: the rows of all ranks are added
// (as baselines' MPI normaliser), so every rank holds the statistics of the union.
class Normaliser {
 public:
  Normaliser(int dim, NormaliserConfig config = {}, Collective* world = nullptr);

  int Dim() const { return dim_; }
  // Adds n rows of `data` [n, dim] to the running sums (values clipped to +-clip_raw first) and
  // recomputes mean and std.
  void Update(const float* data, int n);
  // out[n, dim] = normalise(in[n, dim]); in and out may alias.
  void Normalise(const float* in, int n, float* out) const;

  const std::vector<double>& Mean() const { return mean_; }
  const std::vector<double>& Std() const { return std_; }
  double Count() const { return count_; }

  Json State() const;
  // Throws Error when `state` does not match this dimension.
  void SetState(const Json& state);

 private:
  // adds the clipped values of data [n, dim] to sum [dim] and sumsq [dim]
  void Accumulate(const float* data, int n, double* sum, double* sumsq) const;
  void RecomputeStats();

  int dim_;
  NormaliserConfig config_;
  Collective* world_;
  std::vector<double> sum_, sumsq_, mean_, std_;
  double count_ = 0.0;
};

}  // namespace cfgail::nn
