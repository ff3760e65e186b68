// Hion — the receding-horizon controller for firmware loops (paper §4.3–4.4).
//
// A Hion controller is an explicit NMPC: one observation x_o at time t_o gives a whole plan
// x_h(t̂), u_h(t̂) for t̂ = t - t_o in [0, t_f]. Between observations the firmware plays the plan;
// a new observation restarts it; a reference change before the next observation re-plans from
// the predicted state (x_o := x_h(t̂), t̂ := 0), as in paper §4.4.
//
// The controller is templated on a Planner, so it runs a generated header and the template
// T-mano model (TManoPlanner, hion/tmano_planner.h) alike. A Planner provides
//
//   using Scalar;                         float or double
//   static constexpr int kStates, kControls, kReferenced;
//   Scalar Horizon() const;               t_f
//   void Plan(Scalar t_hat, const std::array<Scalar, kStates>& x_o,
//             const std::array<Scalar, kReferenced>& x_r,
//             std::array<Scalar, kStates>* x_h, std::array<Scalar, kControls>* u_h) const;
//
// RecedingController models the controller interface of hion/controller.h.
//
// Guards, reported as Status flags (no exceptions): non-finite observations and references are
// rejected and the last valid plan continues; a non-finite plan never reaches the actuator (a
// fallback command does, flagged); t̂ beyond t_f is handled by a chosen policy (flagged);
// optional actuator limits; observations outside the training box are flagged.
//
// Actuator limits and a plant model: a clamped command does not move the plant along the plan,
// and the plan's later commands assume it did. Given a model of the plant (any system header,
// the second template argument) and ControllerOptions::replan_when_saturated, each clamped
// command is followed by a re-plan from where the model says the clamped command takes the
// plant over one hold (one RK4 step), so while the actuator saturates the controller re-plans
// every tick from its own prediction, and the plan is played as usual once it fits the limits.
//
// Header-only, no heap, no exceptions, no RTTI, and no Eigen: firmware that runs a generated
// header needs nothing else (ctest -R firmware_without_eigen checks it).
#ifndef HION_RECEDING_CONTROLLER_H_
#define HION_RECEDING_CONTROLLER_H_

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "hion/controller.h"
#include "hion/finite.h"
#include "hion/rk4.h"

namespace hion {

/// What to do when no observation has arrived by the end of the plan (t̂ > t_f).
enum class BeyondHorizon {
  kReplanFromPrediction,  ///< x_o := x_h(t_f), t̂ -= t_f: keep receding on the prediction
  kHoldEnd,               ///< play the plan's end point x_h(t_f), u_h(t_f)
  kExtrapolate,           ///< evaluate the model beyond t_f (outside its training range)
};

/// Settings of a RecedingController.
template <class Scalar, int N, int M>
struct ControllerOptions {
  BeyondHorizon beyond_horizon = BeyondHorizon::kReplanFromPrediction;
  std::array<Scalar, M> fallback{};  ///< command when there is no valid plan
  std::array<Scalar, M> u_min;       ///< actuator limits (default: none)
  std::array<Scalar, M> u_max;
  std::array<Scalar, N> x_min;       ///< training box, for kStatusOutOfDistribution
  std::array<Scalar, N> x_max;
  /// How long the actuator holds each command (the firmware tick), or 0. With a hold h, the
  /// command at t is the plan at t + h/2: the midpoint rule, so that the held command moves the
  /// plant as the plan's own varying u_h would to O(h^3) per tick instead of O(h^2) — which
  /// matters right after an observation, where the optimal u_h changes fast. No default (the
  /// constructor takes it): the controller cannot know the loop's tick, and a silent 0 in a
  /// loop that holds each command for a tick costs J +78% on the comparison scenario at
  /// Δ = 2.5 s. 0 is for a command applied only at the instant it is asked for.
  Scalar hold;
  /// An observation stamped earlier than the first command after it (a sensor or bus delay d)
  /// is re-based to that command's time t: the state there is predicted as
  /// x_o + x_h'(t) − x_h'(t_o), with x_h' the plan that drove the plant meanwhile, and the new
  /// plan starts at t̂ = 0 at t. Without this the new plan is entered at t̂ = d and its first
  /// d seconds never reach the actuator — for a singular problem that is the whole opening
  /// move (measured on the comparison scenario: a 10 ms delay costs J ×24 without, see
  /// examples/experiments/FAULTS.md). The prediction is first order in the plan's error. Off by
  /// default: the controller cannot tell a late observation from one followed by a command only
  /// later (a firmware that calls Command sparsely), and re-basing the latter would be wrong.
  bool rebase_late_observations = false;
  /// With a plant model (RecedingController's second template argument) and a hold > 0: after
  /// a command clamped to u_min/u_max, restart the plan at t + hold from the model's prediction
  /// of the state the clamped command reaches (kStatusReplanned). Without it a plan whose
  /// opening move exceeds the limits is played on as if the plant had followed it (measured on
  /// the comparison scenario with |u| <= 40: J x147, examples/experiments/FAULTS.md). On by
  /// default; without a plant model or finite limits it does nothing.
  bool replan_when_saturated = true;
  /// The hold in seconds (see `hold`); no actuator limits, no training box.
  explicit ControllerOptions(Scalar hold_seconds) : hold(hold_seconds) {
    u_min.fill(-std::numeric_limits<Scalar>::infinity());
    u_max.fill(std::numeric_limits<Scalar>::infinity());
    x_min.fill(-std::numeric_limits<Scalar>::infinity());
    x_max.fill(std::numeric_limits<Scalar>::infinity());
  }
};

/// The default plant model of a RecedingController: none (clamped commands are only clamped).
struct NoPlantModel {};

/// Receding-horizon control with a Hion planner (see file comment). PlantModel: a system (see
/// hion/system.h) used to predict the plant under clamped commands, or NoPlantModel.
template <class Planner, class PlantModel = NoPlantModel>
class RecedingController
    : public ControllerTypes<typename Planner::Scalar, Planner::kStates, Planner::kControls,
                             Planner::kReferenced> {
  using Types = ControllerTypes<typename Planner::Scalar, Planner::kStates, Planner::kControls,
                                Planner::kReferenced>;

 public:
  using typename Types::Scalar;
  using typename Types::State;
  using typename Types::Control;
  using typename Types::Reference;
  using Types::kStates;
  using Types::kControls;
  using Options = ControllerOptions<Scalar, kStates, kControls>;

  RecedingController(const Planner& planner, const Options& options)
      : planner_(planner), options_(options) {
    static_assert(IsController<RecedingController>::value,
                  "not a controller of hion/controller.h (its aliases; Observe, "
                  "SetReference, Command, Predict)");
  }
  /// With a plant model for ControllerOptions::replan_when_saturated.
  RecedingController(const Planner& planner, const PlantModel& plant, const Options& options)
      : planner_(planner), plant_(plant), options_(options) {
    static_assert(IsController<RecedingController>::value,
                  "not a controller of hion/controller.h (its aliases; Observe, "
                  "SetReference, Command, Predict)");
  }

  /// A measured state at time t: the plan restarts from it.
  std::uint32_t Observe(const State& x, Scalar t) {
    if (!AllFinite(x) || !std::isfinite(t)) return kStatusRejectedObservation;
    std::uint32_t status = kStatusOk;
    for (int i = 0; i < kStates; ++i)
      if (x[i] < options_.x_min[i] || x[i] > options_.x_max[i]) status |= kStatusOutOfDistribution;
    if (has_observation_ && has_reference_) {  // the plan that drives the plant until now
      previous_x_o_ = x_o_;
      previous_t_o_ = t_o_;
      has_previous_ = true;
    } else {
      has_previous_ = false;
    }
    x_o_ = x;
    t_o_ = t;
    has_observation_ = true;
    observation_pending_ = true;
    saturation_replan_ = false;
    return status;
  }

  /// A new reference at time t. With a plan under way, re-plans from the predicted state.
  std::uint32_t SetReference(const Reference& x_r, Scalar t) {
    if (!AllFinite(x_r) || !std::isfinite(t)) return kStatusRejectedReference;
    std::uint32_t status = kStatusOk;
    if (has_observation_ && has_reference_ && x_r != x_r_) {
      State x;
      Control u;
      status |= Predict(t, &x, &u);
      if (AllFinite(x)) {
        x_o_ = x;
        t_o_ = t;
        status |= kStatusReplanned;
      }
    }
    x_r_ = x_r;
    has_reference_ = true;
    return status;
  }

  /// The command at time t (the plan's u_h at t̂ = t - t_o, or at its middle t̂ + hold/2 when
  /// the options set a hold), guarded and limited.
  std::uint32_t Command(Scalar t, Control* u) {
    State x;
    std::uint32_t status = RebaseLateObservation(t);
    status |= Predict(t + options_.hold / Scalar(2), &x, u);
    if (status & (kStatusNoPlan | kStatusFallback)) return status;
    for (int c = 0; c < kControls; ++c) {
      if ((*u)[c] < options_.u_min[c]) {
        (*u)[c] = options_.u_min[c];
        status |= kStatusSaturated;
      } else if ((*u)[c] > options_.u_max[c]) {
        (*u)[c] = options_.u_max[c];
        status |= kStatusSaturated;
      }
    }
    if (status & kStatusSaturated) status |= ReplanAfterClampedCommand(t, *u);
    return status;
  }

  /// The predicted state and (unlimited) control at time t, with the same guards as Command().
  std::uint32_t Predict(Scalar t, State* x, Control* u) {
    std::uint32_t rebased = RebaseLateObservation(t);
    if (!has_observation_ || !has_reference_ || !std::isfinite(t)) {
      *u = options_.fallback;
      x->fill(std::numeric_limits<Scalar>::quiet_NaN());
      return kStatusNoPlan;
    }
    std::uint32_t status = kStatusOk;
    Scalar t_hat = t - t_o_;
    if (t_hat < Scalar(0)) {
      // A saturation re-plan starts at t + hold; the next tick's t may round to just below it.
      if (!(saturation_replan_ && t_hat > -options_.hold / Scalar(2))) status |= kStatusTimeReversed;
      t_hat = Scalar(0);
    }
    const Scalar horizon = planner_.Horizon();
    if (t_hat > horizon) {
      status |= kStatusBeyondHorizon;
      switch (options_.beyond_horizon) {
        case BeyondHorizon::kReplanFromPrediction:
          while (t_hat > horizon) {  // roll the plan forward one horizon at a time
            State end;
            Control u_end;
            planner_.Plan(horizon, x_o_, x_r_, &end, &u_end);
            if (!AllFinite(end)) break;
            x_o_ = end;
            t_o_ += horizon;
            t_hat -= horizon;
            status |= kStatusReplanned;
          }
          break;
        case BeyondHorizon::kHoldEnd:
          t_hat = horizon;
          break;
        case BeyondHorizon::kExtrapolate:
          break;
      }
    }
    planner_.Plan(t_hat, x_o_, x_r_, x, u);
    if (!AllFinite(*u)) {
      *u = options_.fallback;
      status |= kStatusFallback;
    }
    return status | rebased;
  }

  bool has_plan() const { return has_observation_ && has_reference_; }
  const State& plan_origin() const { return x_o_; }  ///< x_o of the plan under way
  Scalar plan_time() const { return t_o_; }          ///< t_o of the plan under way
  const Reference& reference() const { return x_r_; }

 private:
  /// ControllerOptions::replan_when_saturated: the plant model's state after holding the clamped
  /// command u from t for one hold becomes the origin of a new plan at t + hold.
  std::uint32_t ReplanAfterClampedCommand(Scalar t, const Control& u) {
    if constexpr (std::is_same<PlantModel, NoPlantModel>::value) {
      return kStatusOk;
    } else {
      const Scalar h = options_.hold;
      if (!options_.replan_when_saturated || !(h > Scalar(0))) return kStatusOk;
      State x;
      Control unused;
      planner_.Plan(t - t_o_ > Scalar(0) ? t - t_o_ : Scalar(0), x_o_, x_r_, &x, &unused);
      x = Rk4Step(plant_, u, t, h, x);
      if (!AllFinite(x)) return kStatusOk;
      x_o_ = x;
      t_o_ = t + h;
      saturation_replan_ = true;
      return kStatusReplanned;
    }
  }

  /// The first call at time t after an observation stamped t_o < t re-bases it to t (see
  /// ControllerOptions::rebase_late_observations). Later calls do nothing.
  std::uint32_t RebaseLateObservation(Scalar t) {
    if (!observation_pending_ || !has_reference_ || !std::isfinite(t)) return kStatusOk;
    observation_pending_ = false;
    if (!options_.rebase_late_observations || !(t > t_o_)) return kStatusOk;
    State x_now = x_o_;
    if (has_previous_) {
      const Scalar horizon = planner_.Horizon();
      const Scalar then = t_o_ - previous_t_o_, now = t - previous_t_o_;
      if (then >= Scalar(0) && now <= horizon) {
        State a, b;
        Control unused;
        planner_.Plan(now, previous_x_o_, x_r_, &a, &unused);
        planner_.Plan(then, previous_x_o_, x_r_, &b, &unused);
        for (int i = 0; i < kStates; ++i) x_now[i] += a[i] - b[i];
      }
    }
    if (!AllFinite(x_now)) return kStatusOk;  // keep the observation as it came
    x_o_ = x_now;
    t_o_ = t;
    return kStatusLateObservation;
  }

  Planner planner_;
  PlantModel plant_{};
  Options options_;
  State x_o_{};
  Reference x_r_{};
  Scalar t_o_ = Scalar(0);
  bool has_observation_ = false;
  bool has_reference_ = false;
  bool observation_pending_ = false;  ///< no Command/Predict since the last Observe
  State previous_x_o_{};              ///< origin of the plan before the last observation
  Scalar previous_t_o_ = Scalar(0);
  bool has_previous_ = false;
  bool saturation_replan_ = false;  ///< the plan under way was started by a clamped command
};

}  // namespace hion

#endif  // HION_RECEDING_CONTROLLER_H_
