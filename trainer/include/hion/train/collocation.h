// Hion trainer — collocation points (t̂, x_o, x_r) drawn from a problem's distributions.
#ifndef HION_TRAIN_COLLOCATION_H_
#define HION_TRAIN_COLLOCATION_H_

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "hion/system.h"
#include "hion/train/spec.h"

namespace hion::train {

/// One training sample of Algorithm 1: an elapsed time, an observation and a reference.
template <int N, int R>
struct CollocationPoint {
  double t_hat = 0.0;
  StateVector<double, N> x_o{};
  ReferenceVector<double, R> x_r{};
};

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

/// The seed of the collocation points of one round of a training schedule.
inline std::uint64_t RoundSeed(std::uint64_t seed, int stage, int round) {
  return SplitMix64(SplitMix64(seed) ^
                    SplitMix64((static_cast<std::uint64_t>(stage) << 32) |
                               static_cast<unsigned>(round)));
}

/// `count` points: t̂ = t_f U^time_power with U ~ U(0, 1) (uniform for time_power = 1),
/// x_o ~ sampling.observed, x_r = x_o[referenced] + noise.
template <int N, int R>
std::vector<CollocationPoint<N, R>> DrawCollocationPoints(const ProblemSpec& problem, int count,
                                                          std::uint64_t seed,
                                                          double time_power = 1.0) {
  Sampler sampler(seed);
  std::vector<CollocationPoint<N, R>> points(static_cast<std::size_t>(count));
  for (auto& p : points) {
    p.t_hat = time_power == 1.0 ? sampler.Uniform(0.0, problem.horizon)
                                : problem.horizon * std::pow(sampler.Unit(), time_power);
    for (int i = 0; i < N; ++i) p.x_o[i] = sampler.Draw(problem.sampling.observed[i]);
    for (int j = 0; j < R; ++j)
      p.x_r[j] = p.x_o[problem.cost.referenced[j]] +
                 sampler.Draw(problem.sampling.reference_noise[j]);
  }
  return points;
}

}  // namespace hion::train

#endif  // HION_TRAIN_COLLOCATION_H_
