// Hion — the template T-mano model as a Planner of hion::RecedingController.
//
// Firmware runs a generated header (itself a Planner) and needs only receding_controller.h;
// this header is for the host (tests, simulator, benchmarks), where the template model and its
// weights are at hand. It includes tmano.h and so Eigen.
//
// The training box (hion/training_box.h) is not in the model's architecture but in the weights
// file: give it to the constructor (hion::model::TrainingBoxOf(problem) builds it from a weights
// file) and RecedingController flags observations and references outside it by default.
//
// Header-only, no heap, no exceptions, no RTTI.
#ifndef HION_TMANO_PLANNER_H_
#define HION_TMANO_PLANNER_H_

#include <array>

#include "hion/tmano.h"
#include "hion/training_box.h"

namespace hion {

/// A Planner over the template T-mano model and a flat weights array (not owned).
template <class Model, class S>
class TManoPlanner {
 public:
  using Scalar = S;
  static constexpr int kStates = Model::kStates;
  static constexpr int kControls = Model::kControls;
  static constexpr int kReferenced = Model::kReferenced;

  using Box = TrainingBox<Scalar, kStates, kReferenced>;

  /// No training box (nothing is flagged out of distribution).
  TManoPlanner(const Model* model, const Scalar* params, Scalar horizon)
      : TManoPlanner(model, params, horizon, Box::Unbounded()) {}
  /// With the training box of the weights.
  TManoPlanner(const Model* model, const Scalar* params, Scalar horizon, const Box& box)
      : model_(model), params_(params), horizon_(horizon), box_(box) {}

  Scalar Horizon() const { return horizon_; }
  /// The training box, for RecedingController (HasTrainingBox).
  const std::array<Scalar, kStates>& TrainingMin() const { return box_.x_min; }
  const std::array<Scalar, kStates>& TrainingMax() const { return box_.x_max; }
  const std::array<Scalar, kReferenced>& ReferenceMin() const { return box_.r_min; }
  const std::array<Scalar, kReferenced>& ReferenceMax() const { return box_.r_max; }
  void Plan(Scalar t_hat, const std::array<Scalar, kStates>& x_o,
            const std::array<Scalar, kReferenced>& x_r, std::array<Scalar, kStates>* x_h,
            std::array<Scalar, kControls>* u_h) const {
    const auto p = model_->template Evaluate<Model::kOrder, false>(params_, t_hat, x_o, x_r);
    *x_h = p.State();
    *u_h = p.Control();
  }

 private:
  const Model* model_;
  const Scalar* params_;
  Scalar horizon_;
  Box box_;
};

}  // namespace hion

#endif  // HION_TMANO_PLANNER_H_
