// Hion — a receding-horizon Hion controller over a template T-mano model, with its co-state.
//
// RecedingController plays the plan x_h, u_h; this wrapper owns the model and the weights, runs
// the RecedingController on them exactly as firmware does (TManoPlanner, double), and adds
// PredictCostate: λ_h(t̂) of the plan under way (T-mano's co-state generator, Evaluate<K, true>),
// so that closed-loop records can show the co-states the paper plots.
//
// The training box: RecedingController flags an observation outside ControllerOptions::x_min /
// x_max with kStatusOutOfDistribution (it is still used). TrainingInterval() (hion/training_box.h,
// the one rule, here under its old name too) turns one of the weights file's training
// distributions (problem.sampling.observed, docs/formats.md) into that box: uniform [a, b] →
// [a, b]; normal (m, s) → m ± kTrainingBoxDeviations s (4: a normal draw falls outside with
// probability 6e-5, so the network has seen next to nothing there).
//
// Host only (owns a std::vector of weights). Not copyable or movable: the planner points into it.
#ifndef HION_SIM_HION_CONTROLLER_H_
#define HION_SIM_HION_CONTROLLER_H_

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "hion/controller.h"
#include "hion/receding_controller.h"
#include "hion/tmano_planner.h"
#include "hion/training_box.h"

namespace hion::sim {

using hion::kTrainingBoxDeviations;  // hion/training_box.h
using hion::TrainingInterval;

/// RecedingController<TManoPlanner<Model, double>> owning its model and weights, plus co-states.
template <class Model>
class HionController
    : public ControllerTypes<double, Model::kStates, Model::kControls, Model::kReferenced> {
  using Types = ControllerTypes<double, Model::kStates, Model::kControls, Model::kReferenced>;

 public:
  using typename Types::State;
  using typename Types::Control;
  using typename Types::Reference;
  using Planner = TManoPlanner<Model, double>;
  using System = std::decay_t<decltype(std::declval<const Model&>().system())>;
  /// The model's own system is the plant model for ControllerOptions::replan_when_saturated.
  using Receding = RecedingController<Planner, System>;
  using Options = typename Receding::Options;

  /// `params`: both generators' weights in T-mano's flat order (train::FlatParams);
  /// `horizon`: the t_f the model was trained for.
  HionController(Model model, std::vector<double> params, double horizon, const Options& options)
      : model_(std::move(model)),
        params_(std::move(params)),
        horizon_(horizon),
        options_(options),
        controller_(Planner(&model_, params_.data(), horizon_), model_.system(), options_) {
    static_assert(IsController<HionController>::value,
                  "not a controller of hion/controller.h (its aliases; Observe, "
                  "SetReference, Command, Predict)");
  }
  HionController(const HionController&) = delete;
  HionController& operator=(const HionController&) = delete;

  std::uint32_t Observe(const State& x, double t) { return controller_.Observe(x, t); }
  std::uint32_t SetReference(const Reference& x_r, double t) {
    return controller_.SetReference(x_r, t);
  }
  std::uint32_t Command(double t, Control* u) { return controller_.Command(t, u); }
  std::uint32_t Predict(double t, State* x, Control* u) { return controller_.Predict(t, x, u); }

  /// λ_h at t of the plan under way: at t̂ = t − t_o, clamped to [0, t_f] where the
  /// RecedingController clamps (kHoldEnd), beyond t_f with kExtrapolate. Call it after
  /// Command(t), which rolls the plan forward past the horizon (Predict, a query, does not).
  /// NaN without a plan.
  void PredictCostate(double t, State* costate) const {
    if (!controller_.has_plan() || !std::isfinite(t)) {
      costate->fill(std::numeric_limits<double>::quiet_NaN());
      return;
    }
    double t_hat = std::max(0.0, t - controller_.plan_time());
    if (options_.beyond_horizon != BeyondHorizon::kExtrapolate) t_hat = std::min(t_hat, horizon_);
    *costate = model_.template Evaluate<Model::kOrder, true>(
                         params_.data(), t_hat, controller_.plan_origin(), controller_.reference())
                   .Costate();
  }

  const Receding& receding() const { return controller_; }
  double horizon() const { return horizon_; }

 private:
  Model model_;
  std::vector<double> params_;
  double horizon_;
  Options options_;
  Receding controller_;
};

}  // namespace hion::sim

#endif  // HION_SIM_HION_CONTROLLER_H_
