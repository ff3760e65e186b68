// Hion — the template T-mano model as a Planner of hion::RecedingController.
//
// Firmware runs a generated header (itself a Planner) and needs only receding_controller.h;
// this header is for the host (tests, simulator, benchmarks), where the template model and its
// weights are at hand. It includes tmano.h and so Eigen.
//
// Header-only, no heap, no exceptions, no RTTI.
#ifndef HION_TMANO_PLANNER_H_
#define HION_TMANO_PLANNER_H_

#include <array>

#include "hion/tmano.h"

namespace hion {

/// A Planner over the template T-mano model and a flat weights array (not owned).
template <class Model, class S>
class TManoPlanner {
 public:
  using Scalar = S;
  static constexpr int kStates = Model::kStates;
  static constexpr int kControls = Model::kControls;
  static constexpr int kReferenced = Model::kReferenced;

  TManoPlanner(const Model* model, const Scalar* params, Scalar horizon)
      : model_(model), params_(params), horizon_(horizon) {}

  Scalar Horizon() const { return horizon_; }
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
};

}  // namespace hion

#endif  // HION_TMANO_PLANNER_H_
