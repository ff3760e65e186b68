// Hion — the training box: where a model was trained, as intervals, so that a controller can flag
// inputs the networks have seen next to nothing of (kStatusOutOfDistribution,
// kStatusReferenceOutOfRange in hion/controller.h).
//
// The one definition, used by the generated header's constexpr box (hion-codegen), the weights'
// box on the host (hion::model::TrainingBoxOf) and the simulator's `hion` controller kind:
//   observed state i, x_o[i] ~ uniform [a, b)  → [a, b];
//                          ~ normal (m, s)     → m ± kTrainingBoxDeviations · s;
//   reference j, x_r[j] = x_o[referenced[j]] + noise[j] → the sum of the two intervals
//                          (the observed state's and the noise's, each by the rule above).
//
// Header-only, no heap, no exceptions, no RTTI.
#ifndef HION_TRAINING_BOX_H_
#define HION_TRAINING_BOX_H_

#include <array>
#include <limits>
#include <utility>

namespace hion {

/// Standard deviations of a normal training distribution that count as inside the training box
/// (4: a normal draw falls outside with probability 6e-5).
inline constexpr double kTrainingBoxDeviations = 4.0;

/// The interval of one training distribution: uniform [a, b) gives [a, b]; normal with mean a
/// and deviation b gives a ± deviations · b.
constexpr std::pair<double, double> TrainingInterval(bool uniform, double a, double b,
                                                     double deviations = kTrainingBoxDeviations) {
  if (uniform) return {a, b};
  return {a - deviations * b, a + deviations * b};
}

/// The interval of a reference x_r = x_o[referenced] + noise: the sum of the observed state's
/// interval and the noise's.
constexpr std::pair<double, double> ReferenceInterval(std::pair<double, double> observed,
                                                      std::pair<double, double> noise) {
  return {observed.first + noise.first, observed.second + noise.second};
}

/// The training box of a model with N states and R references: x_min ≤ x_o ≤ x_max and
/// r_min ≤ x_r ≤ r_max. Unbounded() (±∞ everywhere) flags nothing.
template <class Scalar, int N, int R>
struct TrainingBox {
  std::array<Scalar, N> x_min, x_max;
  std::array<Scalar, R> r_min, r_max;

  static TrainingBox Unbounded() {
    TrainingBox box;
    box.x_min.fill(-std::numeric_limits<Scalar>::infinity());
    box.x_max.fill(std::numeric_limits<Scalar>::infinity());
    box.r_min.fill(-std::numeric_limits<Scalar>::infinity());
    box.r_max.fill(std::numeric_limits<Scalar>::infinity());
    return box;
  }
};

}  // namespace hion

#endif  // HION_TRAINING_BOX_H_
