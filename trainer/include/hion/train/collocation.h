// Hion trainer — collocation points (t̂, x_o, x_r) drawn from a problem's distributions.
#ifndef HION_TRAIN_COLLOCATION_H_
#define HION_TRAIN_COLLOCATION_H_

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "hion/system.h"
#include "hion/model/random.h"
#include "hion/model/spec.h"

namespace hion::train {

/// One training sample of Algorithm 1: an elapsed time, an observation and a reference.
template <int N, int R>
struct CollocationPoint {
  double t_hat = 0.0;
  StateVector<double, N> x_o{};
  ReferenceVector<double, R> x_r{};
};

/// The seed of the collocation points of one round of a training schedule.
inline std::uint64_t RoundSeed(std::uint64_t seed, int stage, int round) {
  return model::SplitMix64(model::SplitMix64(seed) ^
                    model::SplitMix64((static_cast<std::uint64_t>(stage) << 32) |
                               static_cast<unsigned>(round)));
}

/// `count` points: t̂ = t_f U^time_power with U ~ U(0, 1) (uniform for time_power = 1),
/// x_o ~ sampling.observed, x_r = x_o[referenced] + noise.
template <int N, int R>
std::vector<CollocationPoint<N, R>> DrawCollocationPoints(const model::ProblemSpec& problem, int count,
                                                          std::uint64_t seed,
                                                          double time_power = 1.0,
                                                          const model::StageSpec::TowardRest&
                                                              toward_rest = {}) {
  model::Sampler sampler(seed);
  std::vector<CollocationPoint<N, R>> points(static_cast<std::size_t>(count));
  for (auto& p : points) {
    p.t_hat = time_power == 1.0 ? sampler.Uniform(0.0, problem.horizon)
                                : problem.horizon * std::pow(sampler.Unit(), time_power);
    for (int i = 0; i < N; ++i) p.x_o[i] = sampler.Draw(problem.sampling.observed[i]);
    for (int j = 0; j < R; ++j)
      p.x_r[j] = p.x_o[problem.cost.referenced[j]] +
                 sampler.Draw(problem.sampling.reference_noise[j]);
    // Drawn only when asked for, so that the points of every other config keep their bits.
    if (toward_rest.fraction > 0.0 && sampler.Unit() < toward_rest.fraction) {
      const double scale = std::exp(std::log(toward_rest.down_to) * sampler.Unit());
      std::array<double, N> rest{};
      for (int j = 0; j < R; ++j) rest[problem.cost.referenced[j]] = p.x_r[j];
      for (int i = 0; i < N; ++i) p.x_o[i] = rest[i] + scale * (p.x_o[i] - rest[i]);
    }
  }
  return points;
}

}  // namespace hion::train

#endif  // HION_TRAIN_COLLOCATION_H_
