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
// RecedingController models the controller interface of hion/controller.h. Its times are those of
// a clock (hion/clock.h, the third template argument): seconds of the planner's Scalar by default
// (double on a host), or a free-running tick counter, TickClock<Hz>, which firmware should use —
// float seconds since boot run out of resolution within the hour (kStatusCoarseClock says when),
// a tick count never does. The controller keeps its own times relative to the last observation,
// so only differences of the clock's times reach the Scalar.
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
//   - queries: Predict changes nothing; only Command moves the plan on (re-bases a late
//     observation, rolls the plan past its horizon);
//   - flags that last: a plan from a state outside the training box says
//     kStatusOutOfDistribution on every Command and Predict that plays it, and a reference
//     outside the trained range kStatusReferenceOutOfRange, not only on the call that gave it;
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

#include "hion/clock.h"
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

/// A clock must tell apart times a sixteenth of the hold apart (with no hold: 1/16384 of the
/// horizon); a tick clock, whose times are exact, only needs ticks no longer than the hold.
/// Coarser, and every call says kStatusCoarseClock.
inline constexpr int kClockResolutionsPerHold = 16;

/// Receding-horizon control with a Hion planner (see file comment). PlantModel: a system (see
/// hion/system.h) used to predict the plant under clamped commands, or NoPlantModel. Clock: what
/// the calls' times are (hion/clock.h): seconds of the planner's Scalar by default, or a tick
/// counter (TickClock) for firmware that runs for days.
template <class Planner, class PlantModel = NoPlantModel,
          class Clock = SecondsClock<typename Planner::Scalar>>
class RecedingController
    : public ControllerTypes<typename Planner::Scalar, Planner::kStates, Planner::kControls,
                             Planner::kReferenced, typename Clock::Time> {
  using Types = ControllerTypes<typename Planner::Scalar, Planner::kStates, Planner::kControls,
                                Planner::kReferenced, typename Clock::Time>;

 public:
  using typename Types::Scalar;
  using typename Types::Time;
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
  /// older by more is a restart of the clock: accepted, flagged kStatusTimeReversed. Outside the
  /// training box: used, and every call that plays the plan from it says
  /// kStatusOutOfDistribution, until an observation inside the box.
  std::uint32_t Observe(const State& x, Time t) {
    if (!valid_) return kStatusInvalidOptions | kStatusRejectedObservation;
    if (!AllFinite(x) || !Clock::IsFinite(t)) return kStatusRejectedObservation;
    std::uint32_t status = ClockStatus(t);
    const Scalar now = Local(t);
    if (has_observation_ && now < last_observation_t_) {
      if (last_observation_t_ - now <= StaleGap())
        return status | kStatusRejectedObservation | kStatusTimeReversed;
      status |= kStatusTimeReversed;
    }
    if (has_observation_ && has_reference_) {  // the plan that drives the plant until now
      previous_x_o_ = x_o_;
      previous_t_o_ = t_o_;
      has_previous_ = true;
    } else {
      has_previous_ = false;
    }
    x_o_ = x;
    t_o_ = now;
    last_observation_t_ = now;
    has_observation_ = true;
    observation_pending_ = true;
    saturation_replan_ = false;
    origin_flags_ = OutsideTrainingBox(x);
    MoveEpochTo(t);  // this observation is the clock's new zero
    return status | origin_flags_;
  }

  /// A new reference at time t. With a plan under way, re-plans from the predicted state, unless
  /// t is before the plan's origin or stale (then the plan under way takes the new reference).
  /// Outside the trained range: used, and every call that plays a plan toward it says
  /// kStatusReferenceOutOfRange.
  std::uint32_t SetReference(const Reference& x_r, Time t) {
    if (!valid_) return kStatusInvalidOptions | kStatusRejectedReference;
    if (!AllFinite(x_r) || !Clock::IsFinite(t)) return kStatusRejectedReference;
    std::uint32_t status = ClockStatus(t);
    KeepEpochNear(t);
    std::uint32_t range = kStatusOk;
    for (int j = 0; j < kReferenced; ++j)
      if (x_r[j] < options_.r_min[j] || x_r[j] > options_.r_max[j]) range = kStatusReferenceOutOfRange;
    if (has_observation_ && has_reference_ && x_r != x_r_) {
      const Scalar now = Local(t);
      Playback p;
      const std::uint32_t resolved = Resolve(now, now, &p);
      State x;
      Control u;
      planner_.Plan(p.t_hat, p.x_o, x_r_, &x, &u);
      status |= resolved | origin_flags_;
      if (AllFinite(x) && !(resolved & (kStatusStale | kStatusTimeReversed))) {
        x_o_ = x;
        t_o_ = now;
        observation_pending_ = false;  // the prediction replaces the observation's origin
        origin_flags_ |= OutsideTrainingBox(x);
        status |= kStatusReplanned;
      }
    }
    x_r_ = x_r;
    has_reference_ = true;
    reference_flags_ = range;
    return status | range;
  }

  /// The command at time t (the plan's u_h at t̂ = t - t_o, or at its middle t̂ + hold/2 when
  /// the options set a hold), guarded and limited. The one call that moves the plan on: a late
  /// observation is re-based here, and a plan past its horizon rolled forward.
  std::uint32_t Command(Time t, Control* u) {
    if (!valid_) {
      *u = options_.fallback;
      return kStatusInvalidOptions | kStatusNoPlan;
    }
    if (!has_plan() || !Clock::IsFinite(t)) {
      *u = options_.fallback;
      return kStatusNoPlan | (Clock::IsFinite(t) ? ClockStatus(t) : kStatusOk);
    }
    std::uint32_t status = ClockStatus(t);
    KeepEpochNear(t);
    const Scalar now = Local(t);
    Playback p;
    // A late observation re-based to now; the plan's time at the middle of the hold.
    status |= Resolve(now, now + options_.hold / Scalar(2), &p);
    // What this call moved on stays moved: the re-based observation, the rolled plan.
    x_o_ = p.x_o;
    t_o_ = p.t_o;
    observation_pending_ = false;
    if (status & kStatusReplanned) origin_flags_ |= OutsideTrainingBox(x_o_);
    status |= origin_flags_ | reference_flags_;
    State x;
    planner_.Plan(p.t_hat, p.x_o, x_r_, &x, u);
    if (!AllFinite(*u)) {
      *u = options_.fallback;
      return status | kStatusFallback;  // the fallback is in limits
    }
    for (int c = 0; c < kControls; ++c) {
      if ((*u)[c] < options_.u_min[c]) {
        (*u)[c] = options_.u_min[c];
        status |= kStatusSaturated;
      } else if ((*u)[c] > options_.u_max[c]) {
        (*u)[c] = options_.u_max[c];
        status |= kStatusSaturated;
      }
    }
    if (status & kStatusSaturated) status |= ReplanAfterClampedCommand(now, *u);
    return status;
  }

  /// The predicted state and (unlimited) control at time t, with the same guards as Command().
  /// A query: it changes nothing, so a look-ahead (any t, past the horizon too) leaves the plan
  /// that later commands play as it was.
  std::uint32_t Predict(Time t, State* x, Control* u) const {
    if (!valid_) {
      *u = options_.fallback;
      x->fill(std::numeric_limits<Scalar>::quiet_NaN());
      return kStatusInvalidOptions | kStatusNoPlan;
    }
    if (!has_plan() || !Clock::IsFinite(t)) {
      *u = options_.fallback;
      x->fill(std::numeric_limits<Scalar>::quiet_NaN());
      return kStatusNoPlan | (Clock::IsFinite(t) ? ClockStatus(t) : kStatusOk);
    }
    const Scalar now = Local(t);
    Playback p;
    std::uint32_t status = ClockStatus(t) | Resolve(now, now, &p) | origin_flags_ | reference_flags_;
    if (status & kStatusReplanned) status |= OutsideTrainingBox(p.x_o);
    planner_.Plan(p.t_hat, p.x_o, x_r_, x, u);
    if (!AllFinite(*u)) {
      *u = options_.fallback;
      return status | kStatusFallback;
    }
    return status;
  }

  bool has_plan() const { return has_observation_ && has_reference_; }
  const State& plan_origin() const { return x_o_; }  ///< x_o of the plan under way
  /// t_o of the plan under way, in seconds on the controller's own scale: the clock's time for
  /// a SecondsClock of the planner's Scalar; for other clocks, seconds since the last
  /// observation's time (which is 0).
  Scalar plan_time() const { return t_o_; }
  const Reference& reference() const { return x_r_; }

 private:
  /// Where a call plays the plan: its origin (the observation, re-based or rolled forward as
  /// this call would) and the t̂ of the call's time, after the BeyondHorizon policy.
  struct Playback {
    State x_o;
    Scalar t_o;
    Scalar t_hat;
  };

  /// Whether the controller keeps its times relative to a moving epoch: when the clock's Time
  /// is not the Scalar (ticks, or double seconds for a float planner), so that differences are
  /// taken in the clock's own type and only small numbers reach the Scalar. A SecondsClock of
  /// the Scalar itself keeps its zero (the arithmetic is that of the clock's own times).
  static constexpr bool kMovingEpoch = !std::is_same<Time, Scalar>::value;

  /// The time t on the controller's scale: seconds since the epoch.
  Scalar Local(Time t) const { return Clock::template Seconds<Scalar>(t, epoch_); }

  /// Makes t the epoch (kMovingEpoch only): every time kept moves with it. Times more than
  /// twice the stale gap back are kept at that: anything older behaves the same (stale).
  void MoveEpochTo(Time t) {
    if constexpr (kMovingEpoch) {
      const Scalar shift = Local(t);
      epoch_ = t;
      const Scalar oldest = Scalar(-2) * StaleGap();
      const auto move = [&](Scalar* time) {
        *time -= shift;
        if (*time < oldest) *time = oldest;
      };
      move(&t_o_);
      move(&last_observation_t_);
      move(&previous_t_o_);
    } else {
      (void)t;
    }
  }

  /// Moves the epoch to t when t is more than twice the stale gap past it, so that a loop that
  /// runs for weeks without an observation still compares small numbers (and a tick counter's
  /// differences stay far inside its 2^31 ticks).
  void KeepEpochNear(Time t) {
    if constexpr (kMovingEpoch) {
      if (Local(t) > Scalar(2) * StaleGap()) MoveEpochTo(t);
    } else {
      (void)t;
    }
  }

  /// kStatusCoarseClock when the clock cannot resolve time at t finely enough for the hold
  /// (kClockResolutionsPerHold), else kStatusOk.
  std::uint32_t ClockStatus(Time t) const {
    const Scalar resolution = Clock::template Resolution<Scalar>(t);
    if (Clock::kExact) return options_.hold > Scalar(0) && resolution > options_.hold ? kStatusCoarseClock : kStatusOk;
    const Scalar needed = (options_.hold > Scalar(0) ? options_.hold : planner_.Horizon() / Scalar(1024)) /
                          Scalar(kClockResolutionsPerHold);
    return resolution > needed ? kStatusCoarseClock : kStatusOk;
  }

  /// kStatusOutOfDistribution when x is outside the training box, else kStatusOk.
  std::uint32_t OutsideTrainingBox(const State& x) const {
    for (int i = 0; i < kStates; ++i)
      if (x[i] < options_.x_min[i] || x[i] > options_.x_max[i]) return kStatusOutOfDistribution;
    return kStatusOk;
  }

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

  /// The plan a call at `now` plays at `when` (Command: the middle of the hold; else now), see
  /// Playback, without changing anything: the late observation re-based to now (the first
  /// command after it; at most 2 plans), then t̂ of `when` after the BeyondHorizon policy, which
  /// may roll the origin forward (at most kStaleHorizons plans).
  std::uint32_t Resolve(Scalar now, Scalar when, Playback* p) const {
    p->x_o = x_o_;
    p->t_o = t_o_;
    std::uint32_t status = RebaseLateObservation(now, p);
    Scalar t_hat = when - p->t_o;  // finite: ±∞ at worst, never NaN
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
              planner_.Plan(horizon, p->x_o, x_r_, &end, &u_end);
              if (!AllFinite(end)) break;
              p->x_o = end;
              p->t_o += horizon;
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
    p->t_hat = t_hat;
    return status;
  }

  /// ControllerOptions::replan_when_saturated: the plant model's state after holding the clamped
  /// command u from `now` for one hold becomes the origin of a new plan at now + hold.
  std::uint32_t ReplanAfterClampedCommand(Scalar now, const Control& u) {
    if constexpr (std::is_same<PlantModel, NoPlantModel>::value) {
      (void)now;
      (void)u;
      return kStatusOk;
    } else {
      const Scalar h = options_.hold;
      if (!options_.replan_when_saturated || !(h > Scalar(0))) return kStatusOk;
      Scalar t_hat = now - t_o_ > Scalar(0) ? now - t_o_ : Scalar(0);
      const Scalar horizon = planner_.Horizon();
      // Where Command evaluated the plan: the end point beyond t_f unless extrapolating.
      if (t_hat > horizon && (options_.beyond_horizon != BeyondHorizon::kExtrapolate ||
                              !(t_hat <= StaleGap())))
        t_hat = horizon;
      State x;
      Control unused;
      planner_.Plan(t_hat, x_o_, x_r_, &x, &unused);
      x = Rk4Step(plant_, u, now, h, x);
      if (!AllFinite(x)) return kStatusOk;
      x_o_ = x;
      t_o_ = now + h;
      saturation_replan_ = true;
      origin_flags_ |= OutsideTrainingBox(x);
      return kStatusReplanned;
    }
  }

  /// The first command at `now` after an observation stamped t_o < now re-bases it to now (see
  /// ControllerOptions::rebase_late_observations), into p; Resolve() for Predict shows what
  /// that command would play. At most 2 plans.
  std::uint32_t RebaseLateObservation(Scalar now, Playback* p) const {
    if (!observation_pending_ || !options_.rebase_late_observations || !(now > t_o_)) return kStatusOk;
    State x_now = x_o_;
    if (has_previous_) {
      const Scalar horizon = planner_.Horizon();
      const Scalar then = t_o_ - previous_t_o_, elapsed = now - previous_t_o_;
      if (then >= Scalar(0) && elapsed <= horizon) {
        State a, b;
        Control unused;
        planner_.Plan(elapsed, previous_x_o_, x_r_, &a, &unused);
        planner_.Plan(then, previous_x_o_, x_r_, &b, &unused);
        for (int i = 0; i < kStates; ++i) x_now[i] += a[i] - b[i];
      }
    }
    if (!AllFinite(x_now)) return kStatusOk;  // keep the observation as it came
    p->x_o = x_now;
    p->t_o = now;
    return kStatusLateObservation;
  }

  Planner planner_;
  PlantModel plant_{};
  Options options_;
  bool valid_ = false;
  Time epoch_{};  ///< the time kept times are measured from (kMovingEpoch: the last observation)
  State x_o_{};
  Reference x_r_{};
  Scalar t_o_ = Scalar(0);
  Scalar last_observation_t_ = Scalar(0);  ///< the time of the last accepted observation
  bool has_observation_ = false;
  bool has_reference_ = false;
  bool observation_pending_ = false;  ///< no Command since the last Observe
  State previous_x_o_{};              ///< origin of the plan before the last observation
  Scalar previous_t_o_ = Scalar(0);
  bool has_previous_ = false;
  bool saturation_replan_ = false;  ///< the plan under way was started by a clamped command
  /// kStatusOutOfDistribution while the plan under way comes from a state outside the training
  /// box (the observation, or a prediction re-planned from).
  std::uint32_t origin_flags_ = kStatusOk;
  std::uint32_t reference_flags_ = kStatusOk;  ///< kStatusReferenceOutOfRange for x_r_
};

}  // namespace hion

#endif  // HION_RECEDING_CONTROLLER_H_
