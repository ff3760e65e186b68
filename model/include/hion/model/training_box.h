// Hion model — the training box of a problem (where its inputs were drawn), by the one rule of
// hion/training_box.h: for the generated header's constexpr box (hion-codegen), the `hion`
// controller kind of hion-sim and tests that run a TManoPlanner from a weights file.
#ifndef HION_MODEL_TRAINING_BOX_H_
#define HION_MODEL_TRAINING_BOX_H_

#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include "hion/model/spec.h"
#include "hion/training_box.h"

namespace hion::model {

/// The intervals of a problem's training box: one per state (sampling.observed) and one per
/// reference (its referenced state's interval plus sampling.reference_noise's).
struct TrainingRanges {
  std::vector<std::pair<double, double>> observed;
  std::vector<std::pair<double, double>> reference;
};

inline std::pair<double, double> IntervalOf(const Distribution& d) {
  return TrainingInterval(d.kind == Distribution::Kind::kUniform, d.a, d.b);
}

/// The box of a validated problem (sizes as the weights reader checks them).
inline TrainingRanges TrainingRangesOf(const ProblemSpec& problem) {
  TrainingRanges r;
  for (const Distribution& d : problem.sampling.observed) r.observed.push_back(IntervalOf(d));
  for (std::size_t j = 0; j < problem.sampling.reference_noise.size(); ++j) {
    const auto state = static_cast<std::size_t>(problem.cost.referenced.at(j));
    r.reference.push_back(
        ReferenceInterval(r.observed.at(state), IntervalOf(problem.sampling.reference_noise[j])));
  }
  return r;
}

/// `v` rounded once to S, ±∞ beyond S's range (a bound that S cannot hold bounds nothing).
template <class S>
S BoundOf(double v) {
  if (v > static_cast<double>(std::numeric_limits<S>::max())) return std::numeric_limits<S>::infinity();
  if (v < -static_cast<double>(std::numeric_limits<S>::max())) return -std::numeric_limits<S>::infinity();
  return static_cast<S>(v);
}

/// The same as a TrainingBox of the runtime (for TManoPlanner), each bound rounded once to S.
template <class S, int N, int R>
TrainingBox<S, N, R> TrainingBoxOf(const ProblemSpec& problem) {
  const TrainingRanges r = TrainingRangesOf(problem);
  TrainingBox<S, N, R> box = TrainingBox<S, N, R>::Unbounded();
  for (int i = 0; i < N && static_cast<std::size_t>(i) < r.observed.size(); ++i) {
    box.x_min[i] = BoundOf<S>(r.observed[static_cast<std::size_t>(i)].first);
    box.x_max[i] = BoundOf<S>(r.observed[static_cast<std::size_t>(i)].second);
  }
  for (int j = 0; j < R && static_cast<std::size_t>(j) < r.reference.size(); ++j) {
    box.r_min[j] = BoundOf<S>(r.reference[static_cast<std::size_t>(j)].first);
    box.r_max[j] = BoundOf<S>(r.reference[static_cast<std::size_t>(j)].second);
  }
  return box;
}

}  // namespace hion::model

#endif  // HION_MODEL_TRAINING_BOX_H_
