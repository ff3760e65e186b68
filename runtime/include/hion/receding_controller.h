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
// optional actuator limits; observations outside the training box and references outside the
// trained range are flagged (still used). By default the box comes from the planner when it
// knows it (a generated header's kTrainingMin/kTrainingMax/kReferenceMin/kReferenceMax, or a
// TManoPlanner given the weights' box; HasTrainingBox).
//
// The promise, for any input (any finite or non-finite time, state, reference, option):
//   - time: every call (Observe, SetReference, Command, Predict) makes at most
//     kMaxPlanEvaluationsPerCall Plan evaluations (and Command one RK4 step of the plant model);
//     no loop depends on the inputs. A gap of more than kStaleHorizons horizons since the plan's
//     origin is not rolled forward: kStatusStale, and the plan's end point is held;
//   - the command: with valid options (Options::Valid(), checked at construction: valid()) it
//     is finite and within [u_min, u_max], the fallback included (clamped at construction);
//     with invalid options every call says kStatusInvalidOptions and commands the fallback made
//     finite (0 for a non-finite component) and clamped to the limits that are numbers;
//   - time going backwards: an observation older than the previous one is rejected
//     (kStatusRejectedObservation | kStatusTimeReversed) unless older by more than
//     kStaleHorizons horizons, which is taken as a restart of the clock (accepted, flagged
//     kStatusTimeReversed); a command before the plan's origin plays t̂ = 0 (kStatusTimeReversed);
//     a reference change before the plan's origin or beyond the stale limit applies to the plan
//     under way without a re-plan (kStatusTimeReversed or kStatusStale).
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
#include "hion/training_box.h"

namespace hion {

/// What to do when no observation has arrived by the end of the plan (t̂ > t_f).
enum class BeyondHorizon {
  kReplanFromPrediction,  ///< x_o := x_h(t_f), t̂ -= t_f: keep receding on the prediction
  kHoldEnd,               ///< play the plan's end point x_h(t_f), u_h(t_f)
  kExtrapolate,           ///< evaluate the model beyond t_f (outside its training range)
};

/// Settings of a RecedingController (N states, M controls, R references).
template <class Scalar, int N, int M, int R = 1>
struct ControllerOptions {
  BeyondHorizon beyond_horizon = BeyondHorizon::kReplanFromPrediction;
  /// Command when there is no valid plan; clamped to [u_min, u_max] by the controller.
  std::array<Scalar, M> fallback{};
  std::array<Scalar, M> u_min;       ///< actuator limits (default: none, ±∞)
  std::array<Scalar, M> u_max;
  /// Training box, for kStatusOutOfDistribution, and trained reference range, for
  /// kStatusReferenceOutOfRange. Default ±∞: filled from the planner's own box where it has
  /// one (see training_box_from_planner).
  std::array<Scalar, N> x_min;
  std::array<Scalar, N> x_max;
  std::array<Scalar, R> r_min;
  std::array<Scalar, R> r_max;
  /// Bounds of x_min/x_max/r_min/r_max left infinite are taken from the planner's training box
  /// when it has one (HasTrainingBox: a generated header does; a TManoPlanner given a box).
  bool training_box_from_planner = true;
  /// Actuator limits u_min/u_max left infinite are taken from the control bounds the planner was
  /// trained within when it has them (HasControlBox: a generated header of a bounded problem).
  bool control_limits_from_planner = true;
  /// How long the actuator holds each command (the firmware tick), or 0. With a hold h, the
  /// command at t is the plan at t + h/2: the midpoint rule, so that the held command moves the
  /// plant as the plan's own varying u_h would to O(h^3) per tick instead of O(h^2) — which
  /// matters right after an observation, where the optimal u_h changes fast. No default (the
  /// constructor takes it): the controller cannot know the loop's tick, and a silent 0 in a
  /// loop that holds each command for a tick costs J +78% on the comparison scenario at
  /// Δ = 2.5 s. 0 is for a command applied only at the instant it is asked for. Valid: finite,
  /// 0 <= hold <= t_f (the controller checks the horizon; kStatusInvalidOptions otherwise).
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
  /// The hold in seconds (see `hold`); no actuator limits; the planner's training box.
  explicit ControllerOptions(Scalar hold_seconds) : hold(hold_seconds) {
    const Scalar inf = std::numeric_limits<Scalar>::infinity();
    u_min.fill(-inf);
    u_max.fill(inf);
    x_min.fill(-inf);
    x_max.fill(inf);
    r_min.fill(-inf);
    r_max.fill(inf);
  }

  /// Whether the options can be used (RecedingController checks it, and the hold against the
  /// horizon, at construction): no NaN anywhere; hold finite and >= 0; fallback finite; each
  /// u_min <= u_max with u_min < +∞ and u_max > -∞ (so a clamped command is finite); each
  /// x_min <= x_max and r_min <= r_max.
  bool Valid() const {
    if (!std::isfinite(hold) || hold < Scalar(0) || !AllFinite(fallback)) return false;
    const Scalar inf = std::numeric_limits<Scalar>::infinity();
    for (int c = 0; c < M; ++c)  // the negated comparisons are false for NaN
      if (!(u_min[c] <= u_max[c]) || !(u_min[c] < inf) || !(u_max[c] > -inf)) return false;
    for (int i = 0; i < N; ++i)
      if (!(x_min[i] <= x_max[i])) return false;
    for (int j = 0; j < R; ++j)
      if (!(r_min[j] <= r_max[j])) return false;
    return true;
  }
};

/// Whether a Planner knows its training box: `TrainingMin()`, `TrainingMax()` (std::array of
/// kStates) and `ReferenceMin()`, `ReferenceMax()` (kReferenced), as a generated header's Model
/// and TManoPlanner have.
template <class P, class = void>
struct HasTrainingBox : std::false_type {};
template <class P>
struct HasTrainingBox<
    P, std::void_t<decltype(std::declval<const P&>().TrainingMin()[0]),
                   decltype(std::declval<const P&>().TrainingMax()[0]),
                   decltype(std::declval<const P&>().ReferenceMin()[0]),
                   decltype(std::declval<const P&>().ReferenceMax()[0])>> : std::true_type {};

/// Whether a Planner knows the control bounds it was trained within: `ControlMin()`,
/// `ControlMax()` (std::array of kControls), as a generated header's Model of a bounded problem
/// has.
template <class P, class = void>
struct HasControlBox : std::false_type {};
template <class P>
struct HasControlBox<P, std::void_t<decltype(std::declval<const P&>().ControlMin()[0]),
                                    decltype(std::declval<const P&>().ControlMax()[0])>>
    : std::true_type {};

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
  using Types::kReferenced;
  using Options = ControllerOptions<Scalar, kStates, kControls, kReferenced>;

  /// t̂ beyond this many horizons is stale (kStatusStale): the plan's end point is held instead
  /// of rolling the plan forward (kReplanFromPrediction) or extrapolating (kExtrapolate). Also
  /// the age beyond which an older observation is taken as a restart of the clock.
  static constexpr int kStaleHorizons = hion::kStaleHorizons;
  /// The most Plan evaluations any call makes: a late observation's re-base (2), the roll of
  /// the plan over at most kStaleHorizons horizons (4), the plan itself (1), and Command's
  /// re-plan after a clamped command (1).
  static constexpr int kMaxPlanEvaluationsPerCall = 2 + kStaleHorizons + 1 + 1;

  RecedingController(const Planner& planner, const Options& options)
      : planner_(planner), options_(options) {
    static_assert(IsController<RecedingController>::value,
                  "not a controller of hion/controller.h (its aliases; Observe, "
                  "SetReference, Command, Predict)");
    Configure();
  }
  /// With a plant model for ControllerOptions::replan_when_saturated.
  RecedingController(const Planner& planner, const PlantModel& plant, const Options& options)
      : planner_(planner), plant_(plant), options_(options) {
    static_assert(IsController<RecedingController>::value,
                  "not a controller of hion/controller.h (its aliases; Observe, "
                  "SetReference, Command, Predict)");
    Configure();
  }

  /// Whether the options (with the planner's box merged in) are valid and the planner's horizon
  /// is finite and positive with hold <= horizon. If not, every call says kStatusInvalidOptions.
  bool valid() const { return valid_; }
  /// The options in use: the planner's training box merged in, the fallback clamped.
  const Options& options() const { return options_; }

  /// A measured state at time t: the plan restarts from it. Rejected when not finite, or older
  /// than the previous observation by up to kStaleHorizons horizons (kStatusTimeReversed);
  /// older by more is a restart of the clock: accepted, flagged kStatusTimeReversed.
  std::uint32_t Observe(const State& x, Scalar t) {
    if (!valid_) return kStatusInvalidOptions | kStatusRejectedObservation;
    if (!AllFinite(x) || !std::isfinite(t)) return kStatusRejectedObservation;
    std::uint32_t status = kStatusOk;
    if (has_observation_ && t < last_observation_t_) {
      if (last_observation_t_ - t <= StaleGap()) return kStatusRejectedObservation | kStatusTimeReversed;
      status |= kStatusTimeReversed;
    }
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
    last_observation_t_ = t;
    has_observation_ = true;
    observation_pending_ = true;
    saturation_replan_ = false;
    return status;
  }

  /// A new reference at time t. With a plan under way, re-plans from the predicted state, unless
  /// t is before the plan's origin or stale (then the plan under way takes the new reference).
  std::uint32_t SetReference(const Reference& x_r, Scalar t) {
    if (!valid_) return kStatusInvalidOptions | kStatusRejectedReference;
    if (!AllFinite(x_r) || !std::isfinite(t)) return kStatusRejectedReference;
    std::uint32_t status = kStatusOk;
    for (int j = 0; j < kReferenced; ++j)
      if (x_r[j] < options_.r_min[j] || x_r[j] > options_.r_max[j]) status |= kStatusReferenceOutOfRange;
    if (has_observation_ && has_reference_ && x_r != x_r_) {
      State x;
      Control u;
      const std::uint32_t predicted = Predict(t, &x, &u);
      status |= predicted;
      if (AllFinite(x) && !(predicted & (kStatusStale | kStatusTimeReversed))) {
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
    if (!valid_) {
      *u = options_.fallback;
      return kStatusInvalidOptions | kStatusNoPlan;
    }
    State x;
    std::uint32_t status = RebaseLateObservation(t);
    status |= Predict(t + options_.hold / Scalar(2), &x, u);
    if (status & (kStatusNoPlan | kStatusFallback)) return status;  // the fallback is in limits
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
    if (!valid_) {
      *u = options_.fallback;
      x->fill(std::numeric_limits<Scalar>::quiet_NaN());
      return kStatusInvalidOptions | kStatusNoPlan;
    }
    std::uint32_t rebased = RebaseLateObservation(t);
    if (!has_observation_ || !has_reference_ || !std::isfinite(t)) {
      *u = options_.fallback;
      x->fill(std::numeric_limits<Scalar>::quiet_NaN());
      return kStatusNoPlan;
    }
    Scalar t_hat;
    const std::uint32_t status = PlanTime(t, &t_hat);
    planner_.Plan(t_hat, x_o_, x_r_, x, u);
    if (!AllFinite(*u)) {
      *u = options_.fallback;
      return status | rebased | kStatusFallback;
    }
    return status | rebased;
  }

  bool has_plan() const { return has_observation_ && has_reference_; }
  const State& plan_origin() const { return x_o_; }  ///< x_o of the plan under way
  Scalar plan_time() const { return t_o_; }          ///< t_o of the plan under way
  const Reference& reference() const { return x_r_; }

 private:
  /// Merges the planner's training box and control bounds into the options, checks them and
  /// clamps the fallback.
  void Configure() {
    if constexpr (HasControlBox<Planner>::value) {
      if (options_.control_limits_from_planner) {
        const Scalar inf = std::numeric_limits<Scalar>::infinity();
        for (int c = 0; c < kControls; ++c) {
          if (options_.u_min[c] == -inf) options_.u_min[c] = planner_.ControlMin()[c];
          if (options_.u_max[c] == inf) options_.u_max[c] = planner_.ControlMax()[c];
        }
      }
    }
    if constexpr (HasTrainingBox<Planner>::value) {
      if (options_.training_box_from_planner) {
        const Scalar inf = std::numeric_limits<Scalar>::infinity();
        for (int i = 0; i < kStates; ++i) {
          if (options_.x_min[i] == -inf) options_.x_min[i] = planner_.TrainingMin()[i];
          if (options_.x_max[i] == inf) options_.x_max[i] = planner_.TrainingMax()[i];
        }
        for (int j = 0; j < kReferenced; ++j) {
          if (options_.r_min[j] == -inf) options_.r_min[j] = planner_.ReferenceMin()[j];
          if (options_.r_max[j] == inf) options_.r_max[j] = planner_.ReferenceMax()[j];
        }
      }
    }
    const Scalar horizon = planner_.Horizon();
    valid_ = options_.Valid() && std::isfinite(horizon) && horizon > Scalar(0) &&
             options_.hold <= horizon;
    for (int c = 0; c < kControls; ++c) {  // finite and within the limits that are numbers
      Scalar v = std::isfinite(options_.fallback[c]) ? options_.fallback[c] : Scalar(0);
      if (std::isfinite(options_.u_min[c]) && v < options_.u_min[c]) v = options_.u_min[c];
      if (std::isfinite(options_.u_max[c]) && v > options_.u_max[c]) v = options_.u_max[c];
      options_.fallback[c] = v;
    }
  }

  /// kStaleHorizons horizons, in seconds.
  Scalar StaleGap() const { return Scalar(kStaleHorizons) * planner_.Horizon(); }

  /// The t̂ at which to evaluate the plan for time t, after the BeyondHorizon policy (which may
  /// roll the plan forward, at most kStaleHorizons times); its status flags.
  std::uint32_t PlanTime(Scalar t, Scalar* t_hat_out) {
    std::uint32_t status = kStatusOk;
    Scalar t_hat = t - t_o_;  // finite t and t_o: ±∞ at worst, never NaN
    if (t_hat < Scalar(0)) {
      // A saturation re-plan starts at t + hold; the next tick's t may round to just below it.
      if (!(saturation_replan_ && t_hat > -options_.hold / Scalar(2))) status |= kStatusTimeReversed;
      t_hat = Scalar(0);
    }
    const Scalar horizon = planner_.Horizon();
    if (t_hat > horizon) {
      status |= kStatusBeyondHorizon;
      if (!(t_hat <= StaleGap())) {
        status |= kStatusStale;
        t_hat = horizon;
      } else {
        switch (options_.beyond_horizon) {
          case BeyondHorizon::kReplanFromPrediction:
            // Roll the plan forward one horizon at a time: at most kStaleHorizons steps, as
            // t̂ <= kStaleHorizons t_f (a count, so that rounding cannot make it loop on).
            for (int k = 0; k < kStaleHorizons && t_hat > horizon; ++k) {
              State end;
              Control u_end;
              planner_.Plan(horizon, x_o_, x_r_, &end, &u_end);
              if (!AllFinite(end)) break;
              x_o_ = end;
              t_o_ += horizon;
              t_hat -= horizon;
              status |= kStatusReplanned;
            }
            if (t_hat > horizon) t_hat = horizon;  // a non-finite end: the end point
            break;
          case BeyondHorizon::kHoldEnd:
            t_hat = horizon;
            break;
          case BeyondHorizon::kExtrapolate:
            break;
        }
      }
    }
    *t_hat_out = t_hat;
    return status;
  }

  /// ControllerOptions::replan_when_saturated: the plant model's state after holding the clamped
  /// command u from t for one hold becomes the origin of a new plan at t + hold.
  std::uint32_t ReplanAfterClampedCommand(Scalar t, const Control& u) {
    if constexpr (std::is_same<PlantModel, NoPlantModel>::value) {
      return kStatusOk;
    } else {
      const Scalar h = options_.hold;
      if (!options_.replan_when_saturated || !(h > Scalar(0))) return kStatusOk;
      Scalar t_hat = t - t_o_ > Scalar(0) ? t - t_o_ : Scalar(0);
      const Scalar horizon = planner_.Horizon();
      // Where Predict evaluated the plan: the end point beyond t_f unless extrapolating.
      if (t_hat > horizon && (options_.beyond_horizon != BeyondHorizon::kExtrapolate ||
                              !(t_hat <= StaleGap())))
        t_hat = horizon;
      State x;
      Control unused;
      planner_.Plan(t_hat, x_o_, x_r_, &x, &unused);
      x = Rk4Step(plant_, u, t, h, x);
      if (!AllFinite(x)) return kStatusOk;
      x_o_ = x;
      t_o_ = t + h;
      saturation_replan_ = true;
      return kStatusReplanned;
    }
  }

  /// The first call at time t after an observation stamped t_o < t re-bases it to t (see
  /// ControllerOptions::rebase_late_observations). Later calls do nothing. At most 2 plans.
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
  bool valid_ = false;
  State x_o_{};
  Reference x_r_{};
  Scalar t_o_ = Scalar(0);
  Scalar last_observation_t_ = Scalar(0);  ///< the stamp of the last accepted observation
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
