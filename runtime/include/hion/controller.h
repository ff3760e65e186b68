// Hion — what a controller provides: the one interface of RecedingController, of the
// simulator's controllers and of the baselines, so that a loop (firmware, hion-sim, a test)
// runs any of them.
//
//   using Scalar;                                   float or double
//   using Time;                                     what times are: Scalar seconds, or a
//                                                   clock's (hion/clock.h)
//   static constexpr int kStates, kControls, kReferenced;
//   using State = std::array<Scalar, kStates>;      likewise Control (kControls) and
//                                                   Reference (kReferenced): ControllerTypes
//   std::uint32_t Observe(const State& x, Time t);              a measured state at t
//   std::uint32_t SetReference(const Reference& x_r, Time t);   a new reference from t
//   std::uint32_t Command(Time t, Control* u);                  the command to apply from t
//   std::uint32_t Predict(Time t, State* x, Control* u);        the predicted state and
//                                                               control at t, for the record
//                                                               (a query: changes nothing)
//   void PredictCostate(Time t, State* costate);   optional (HasPredictCostate): λ(t)
//
// Every call returns ControllerStatus flags (no exceptions) and never hands a non-finite
// command to the actuator. A class states that it models this with
// static_assert(IsController<C>::value) in a member function (where C is complete).
//
// Header-only, no heap, no exceptions, no RTTI.
#ifndef HION_CONTROLLER_H_
#define HION_CONTROLLER_H_

#include <array>
#include <cstdint>
#include <type_traits>
#include <utility>

namespace hion {

/// A plan whose t̂ is more than this many horizons past its origin is stale (kStatusStale): the
/// receding controllers hold its end instead of rolling it forward one horizon at a time, so
/// that every call costs a bounded number of plan evaluations or solves.
inline constexpr int kStaleHorizons = 4;

/// Bit flags describing what a controller call did. Several may be set at once.
enum ControllerStatus : std::uint32_t {
  kStatusOk = 0,
  kStatusNoPlan = 1u << 0,             ///< no valid observation yet: fallback command
  kStatusRejectedObservation = 1u << 1,  ///< non-finite observation ignored
  kStatusRejectedReference = 1u << 2,    ///< non-finite reference ignored
  kStatusBeyondHorizon = 1u << 3,        ///< t̂ > t_f: the BeyondHorizon policy applied
  kStatusSaturated = 1u << 4,            ///< command clamped to the actuator limits
  kStatusFallback = 1u << 5,             ///< the plan was not finite: fallback command
  /// The plan in use comes from a state outside the training box (an observation, or a
  /// prediction re-planned from): still used, and said on every call that plays it.
  kStatusOutOfDistribution = 1u << 6,
  /// A command before the plan's origin (t̂ = 0 used), an observation older than the previous
  /// one (rejected, or accepted as a restart of the clock; RecedingController::Observe), or a
  /// reference change before the plan's origin (no re-plan).
  kStatusTimeReversed = 1u << 7,
  kStatusReplanned = 1u << 8,            ///< the plan restarted from its own prediction
  kStatusLateObservation = 1u << 9,      ///< an observation older than now re-based to now
  /// t̂ beyond the stale limit (kStaleHorizons horizons: no observation for that long, or a
  /// jump of the clock): the plan's end point is held, not rolled forward.
  kStatusStale = 1u << 10,
  /// The options are not valid (NaN or disordered limits, a hold that is negative, not finite or
  /// longer than the horizon, a non-finite fallback; ControllerOptions::Valid()): no plan, on
  /// every call; the command is the fallback made finite and clamped to what limits there are.
  kStatusInvalidOptions = 1u << 11,
  /// The reference in use is outside the trained range: still used, said on every call.
  kStatusReferenceOutOfRange = 1u << 12,
  /// The call's time is too coarse for the hold (kClockResolutionsPerHold): float seconds that
  /// have run too long (at a 1 ms hold, from 2^10 s, 17 minutes, on), or a tick longer than the
  /// hold. The command is still given; a TickClock (hion/clock.h) never runs out.
  kStatusCoarseClock = 1u << 13,
};

/// The types of the controller interface, once: a controller derives from this (and, being a
/// template, brings the names it uses into scope with `using typename Types::State;` etc.).
template <class S, int N, int M, int R, class T = S>
struct ControllerTypes {
  using Scalar = S;
  using Time = T;
  static constexpr int kStates = N;
  static constexpr int kControls = M;
  static constexpr int kReferenced = R;
  using State = std::array<S, N>;
  using Control = std::array<S, M>;
  using Reference = std::array<S, R>;
};

namespace internal {
template <class C>
using ControllerTypesOf =
    ControllerTypes<typename C::Scalar, C::kStates, C::kControls, C::kReferenced, typename C::Time>;

template <class C, class = void>
struct HasControllerTypes : std::false_type {};
template <class C>
struct HasControllerTypes<C, std::void_t<ControllerTypesOf<C>, typename C::State,
                                         typename C::Control, typename C::Reference>>
    : std::bool_constant<
          std::is_same_v<typename C::State, typename ControllerTypesOf<C>::State> &&
          std::is_same_v<typename C::Control, typename ControllerTypesOf<C>::Control> &&
          std::is_same_v<typename C::Reference, typename ControllerTypesOf<C>::Reference>> {};

template <class C>
using ObserveResult = decltype(std::declval<C&>().Observe(
    std::declval<const typename C::State&>(), std::declval<typename C::Time>()));
template <class C>
using SetReferenceResult = decltype(std::declval<C&>().SetReference(
    std::declval<const typename C::Reference&>(), std::declval<typename C::Time>()));
template <class C>
using CommandResult = decltype(std::declval<C&>().Command(std::declval<typename C::Time>(),
                                                          std::declval<typename C::Control*>()));
template <class C>
using PredictResult = decltype(std::declval<C&>().Predict(
    std::declval<typename C::Time>(), std::declval<typename C::State*>(),
    std::declval<typename C::Control*>()));

template <class C, class = void>
struct HasControllerCalls : std::false_type {};
template <class C>
struct HasControllerCalls<
    C, std::void_t<ObserveResult<C>, SetReferenceResult<C>, CommandResult<C>, PredictResult<C>>>
    : std::bool_constant<std::is_same_v<ObserveResult<C>, std::uint32_t> &&
                         std::is_same_v<SetReferenceResult<C>, std::uint32_t> &&
                         std::is_same_v<CommandResult<C>, std::uint32_t> &&
                         std::is_same_v<PredictResult<C>, std::uint32_t>> {};
}  // namespace internal

/// Whether C models the controller interface above: the aliases of ControllerTypes and the
/// four calls with their signatures and status results.
template <class C>
struct IsController
    : std::bool_constant<internal::HasControllerTypes<C>::value &&
                         internal::HasControllerCalls<C>::value> {};

/// Whether C also has the optional `void PredictCostate(Scalar t, State* costate)`: the co-state
/// estimate λ(t) of the plan under way, which the simulator records where there is one.
template <class C, class = void>
struct HasPredictCostate : std::false_type {};
template <class C>
struct HasPredictCostate<
    C, std::void_t<decltype(std::declval<C&>().PredictCostate(
           std::declval<typename C::Time>(),
           static_cast<std::array<typename C::Scalar, C::kStates>*>(nullptr)))>>
    : std::true_type {};

}  // namespace hion

#endif  // HION_CONTROLLER_H_
