// Rng: the one random generator type of the project. Each component owns one, seeded from the run
// seed with SplitSeed, so that a single --seed reproduces a run bit for bit on any platform (the
// distributions are implemented here, not taken from <random>, whose outputs vary by library).
#pragma once

#include <cstdint>
#include <string>

namespace cfgail {

// A deterministic child seed for stream `stream` of `seed` (splitmix64 mixing).
uint64_t SplitSeed(uint64_t seed, uint64_t stream);

class Rng {
 public:
  explicit Rng(uint64_t seed = 0);

  uint64_t NextU64();
  // uniform double in [0, 1) with 53 random bits
  double Uniform01();
  double Uniform(double lo, double hi);
  // uniform integer in [0, n); n > 0
  uint64_t UniformInt(uint64_t n);
  // Gaussian by Box-Muller (the second value is cached)
  double Normal(double mean = 0.0, double stddev = 1.0);

  // full generator state as text, for checkpoints
  std::string State() const;
  void SetState(const std::string& state);

 private:
  uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace cfgail
