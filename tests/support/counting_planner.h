// A Planner (hion/receding_controller.h) that counts its Plan evaluations and forwards
// everything else: how controller_adversarial_test and the controller fuzz target see that every
// RecedingController call stays within kMaxPlanEvaluationsPerCall.
#ifndef HION_TESTS_COUNTING_PLANNER_H_
#define HION_TESTS_COUNTING_PLANNER_H_

#include <array>

namespace hion::testing {

/// Wraps planner P; each Plan() call adds one to *count.
template <class P>
struct CountingPlanner {
  using Scalar = typename P::Scalar;
  static constexpr int kStates = P::kStates, kControls = P::kControls, kReferenced = P::kReferenced;
  P planner;
  long* count;
  Scalar Horizon() const { return planner.Horizon(); }
  void Plan(Scalar t_hat, const std::array<Scalar, kStates>& x_o,
            const std::array<Scalar, kReferenced>& x_r, std::array<Scalar, kStates>* x_h,
            std::array<Scalar, kControls>* u_h) const {
    ++*count;
    planner.Plan(t_hat, x_o, x_r, x_h, u_h);
  }
  const auto& TrainingMin() const { return planner.TrainingMin(); }
  const auto& TrainingMax() const { return planner.TrainingMax(); }
  const auto& ReferenceMin() const { return planner.ReferenceMin(); }
  const auto& ReferenceMax() const { return planner.ReferenceMax(); }
};

}  // namespace hion::testing

#endif  // HION_TESTS_COUNTING_PLANNER_H_
