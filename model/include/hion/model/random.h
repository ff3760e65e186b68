// Hion model — one seeded, portable random stream for every draw the tools make.
//
// The same seed gives the same numbers on every platform and standard library: variates come
// from std::mt19937_64's raw output (specified bit for bit by the standard), never from the
// std::*_distribution classes (whose algorithms are implementation-defined).
#ifndef HION_MODEL_RANDOM_H_
#define HION_MODEL_RANDOM_H_

#include <cmath>
#include <cstdint>
#include <random>

#include "hion/model/spec.h"

namespace hion::model {

/// Deterministic draws: uniform and normal variates from std::mt19937_64's raw output (specified
/// bit for bit by the standard), never from std::*_distribution (implementation-defined).
class Sampler {
 public:
  explicit Sampler(std::uint64_t seed) : engine_(seed) {}

  /// Uniform on [0, 1) with 53 random bits.
  double Unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Unit(); }
  /// Standard normal by Box–Muller (one of the pair; simple, and the cost is negligible).
  double Normal() {
    const double u1 = 1.0 - Unit();  // (0, 1]: log is finite
    const double u2 = Unit();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  double Draw(const Distribution& d) {
    return d.kind == Distribution::Kind::kUniform ? Uniform(d.a, d.b) : d.a + d.b * Normal();
  }

 private:
  std::mt19937_64 engine_;
};

/// SplitMix64's output function: decorrelated seeds from one config seed.
inline std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace hion::model

#endif  // HION_MODEL_RANDOM_H_
