#include "cfgail/nn/normaliser.h"

#include <algorithm>
#include <cmath>

#include "cfgail/core/error.h"

namespace cfgail::nn {
namespace {

// a double array under `key` of exactly `dim` numbers, else an Error naming the key
std::vector<double> ReadArray(const Json& state, const std::string& key, int dim) {
  const auto values = JsonGet<std::vector<double>>(state, key, "normaliser state");
  if (static_cast<int>(values.size()) != dim) {
    throw Error("normaliser state: key '" + key + "' has " + std::to_string(values.size()) +
                " values, expected " + std::to_string(dim));
  }
  return values;
}

}  // namespace

Normaliser::Normaliser(int dim, NormaliserConfig config, Collective* world)
    : dim_(dim),
      config_(config),
      world_(world),
      sum_(dim, 0.0),
      sumsq_(dim, 0.0),
      mean_(dim, 0.0),
      std_(dim, 1.0) {
  if (dim <= 0) throw Error("Normaliser: dim must be positive, got " + std::to_string(dim));
  if (!(config.eps > 0.0)) throw Error("Normaliser: eps must be positive");
}

void Normaliser::Accumulate(const float* data, int n, double* sum, double* sumsq) const {
  for (int i = 0; i < n; ++i) {
    const float* row = data + static_cast<long>(i) * dim_;
    for (int d = 0; d < dim_; ++d) {
      const double x = std::clamp(static_cast<double>(row[d]), -config_.clip_raw, config_.clip_raw);
      sum[d] += x;
      sumsq[d] += x * x;
    }
  }
}

void Normaliser::Update(const float* data, int n) {
  if (SizeOf(world_) == 1) {
    // one process: the clipped values straight into the running sums (in double)
    Accumulate(data, n, sum_.data(), sumsq_.data());
    count_ += n;
  } else {
    // several ranks: this rank's sums [sum dim | sumsq dim | count], summed over the ranks, added
    std::vector<double> delta(2 * dim_ + 1, 0.0);
    Accumulate(data, n, delta.data(), delta.data() + dim_);
    delta[2 * dim_] = n;
    world_->Sum(delta.data(), static_cast<long>(delta.size()));
    for (int d = 0; d < dim_; ++d) sum_[d] += delta[d], sumsq_[d] += delta[dim_ + d];
    count_ += delta[2 * dim_];
  }
  RecomputeStats();
}

void Normaliser::RecomputeStats() {
  // mean, and std floored at eps like baselines: sqrt(max(eps^2, E[x^2] - mean^2))
  if (count_ <= 0.0) {
    std::fill(mean_.begin(), mean_.end(), 0.0);
    std::fill(std_.begin(), std_.end(), 1.0);
    return;
  }
  const double eps_sq = config_.eps * config_.eps;
  for (int d = 0; d < dim_; ++d) {
    mean_[d] = sum_[d] / count_;
    std_[d] = std::sqrt(std::max(eps_sq, sumsq_[d] / count_ - mean_[d] * mean_[d]));
  }
}

void Normaliser::Normalise(const float* in, int n, float* out) const {
  // clip raw, standardise, clip normalised
  const double range = config_.clip_range;
  for (int i = 0; i < n; ++i) {
    const long offset = static_cast<long>(i) * dim_;
    for (int d = 0; d < dim_; ++d) {
      const double x =
          std::clamp(static_cast<double>(in[offset + d]), -config_.clip_raw, config_.clip_raw);
      out[offset + d] = static_cast<float>(std::clamp((x - mean_[d]) / std_[d], -range, range));
    }
  }
}

Json Normaliser::State() const {
  // sums and count as JSON numbers, which nlohmann writes with round-trip precision
  return Json{{"dim", dim_}, {"count", count_}, {"sum", sum_}, {"sumsq", sumsq_}};
}

void Normaliser::SetState(const Json& state) {
  const int dim = JsonGet<int>(state, "dim", "normaliser state");
  if (dim != dim_) {
    throw Error("normaliser state: dim " + std::to_string(dim) + " does not match " +
                std::to_string(dim_));
  }
  const double count = JsonGet<double>(state, "count", "normaliser state");
  if (!(count >= 0.0)) throw Error("normaliser state: key 'count' must be >= 0");
  sum_ = ReadArray(state, "sum", dim_);
  sumsq_ = ReadArray(state, "sumsq", dim_);
  count_ = count;
  RecomputeStats();
}

}  // namespace cfgail::nn
