// Hion runtime — the one seeded, portable random stream behind every draw Hion makes: the
// trainer's and PINC's collocation samples (hion::model::Sampler), the fault injector's noise,
// dropout and jitter (hion::sim::FaultySensor), the tests' random models and inputs.
//
// The same seed gives the same numbers on every platform and standard library: variates come
// from std::mt19937_64's raw output (specified bit for bit by the standard), never from the
// std::*_distribution classes (whose algorithms are implementation-defined). Published results
// (training bytes, examples/experiments/FAULTS.md, test tolerances) depend on these exact
// numbers: change no operation here.
//
// Heap-free and exception-free (std::mt19937_64 is a plain value of 312 words).
#ifndef HION_RANDOM_H_
#define HION_RANDOM_H_

#include <cmath>
#include <cstdint>
#include <random>

namespace hion {

/// SplitMix64's output function: decorrelated seeds from one seed (and a stream id).
inline std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// Box–Muller's transform of two uniforms, u1 in (0, 1] and u2 in [0, 1): one standard normal
/// variate (one of the pair; simple, and the cost is negligible).
inline double BoxMuller(double u1, double u2) {
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

/// A seeded stream of uniform and normal variates.
class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed) : engine_(seed) {}

  /// Uniform on [0, 1) with 53 random bits.
  double Unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  /// Uniform on [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Unit(); }

  /// Standard normal: BoxMuller(1 - Unit(), Unit()), the first uniform mapped to (0, 1] so that
  /// its log is finite. The stream of the trainer, PINC and the fault injector.
  double Normal() {
    const double u1 = 1.0 - Unit();
    const double u2 = Unit();
    return BoxMuller(u1, u2);
  }

  /// Standard normal: BoxMuller(Uniform(2^-53, 1), Unit()), the first uniform mapped to
  /// [2^-53, 1) instead. Different numbers from Normal() for the same stream; the tests' random
  /// inputs (tests/support/test_support.h) were drawn, and their tolerances chosen, with this one.
  double NormalAwayFromZero() {
    const double u1 = Uniform(0x1.0p-53, 1.0);
    const double u2 = Unit();
    return BoxMuller(u1, u2);
  }

  /// A whole number uniform on [-k, k] (0 for k <= 0).
  long Symmetric(long k) {
    return k <= 0 ? 0 : static_cast<long>(std::floor(Unit() * (2 * k + 1))) - k;
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace hion

#endif  // HION_RANDOM_H_
