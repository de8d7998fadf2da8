#include "cfgail/core/rng.h"

#include <cmath>
#include <sstream>

#include "cfgail/core/error.h"

namespace cfgail {
namespace {

uint64_t SplitMix64(uint64_t& x) {
  uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

}  // namespace

uint64_t SplitSeed(uint64_t seed, uint64_t stream) {
  uint64_t x = seed ^ (0x5851f42d4c957f2dULL * (stream + 1));
  SplitMix64(x);
  return SplitMix64(x);
}

// xoshiro256** seeded through splitmix64
Rng::Rng(uint64_t seed) {
  uint64_t x = seed;
  for (auto& s : s_) s = SplitMix64(x);
}

uint64_t Rng::NextU64() {
  const uint64_t result = Rotl(s_[1] * 5, 7) * 9;
  const uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = Rotl(s_[3], 45);
  return result;
}

double Rng::Uniform01() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }

double Rng::Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }

uint64_t Rng::UniformInt(uint64_t n) {
  if (n == 0) throw Error("Rng::UniformInt: n must be positive");
  // rejection sampling removes the modulo bias
  const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  uint64_t r;
  do {
    r = NextU64();
  } while (r >= limit);
  return r % n;
}

double Rng::Normal(double mean, double stddev) {
  if (has_spare_) {
    has_spare_ = false;
    return mean + stddev * spare_;
  }
  double u1;
  do {
    u1 = Uniform01();
  } while (u1 <= 0.0);
  const double u2 = Uniform01();
  const double radius = std::sqrt(-2.0 * std::log(u1));
  spare_ = radius * std::sin(2.0 * M_PI * u2);
  has_spare_ = true;
  return mean + stddev * radius * std::cos(2.0 * M_PI * u2);
}

std::string Rng::State() const {
  std::ostringstream out;
  out.precision(17);
  out << s_[0] << ' ' << s_[1] << ' ' << s_[2] << ' ' << s_[3] << ' ' << has_spare_ << ' '
      << std::hexfloat << spare_;
  return out.str();
}

void Rng::SetState(const std::string& state) {
  std::istringstream in(state);
  std::string spare_text;
  in >> s_[0] >> s_[1] >> s_[2] >> s_[3] >> has_spare_ >> spare_text;
  if (in.fail()) throw Error("Rng state: cannot parse '" + state + "'");
  spare_ = std::strtod(spare_text.c_str(), nullptr);
}

}  // namespace cfgail
