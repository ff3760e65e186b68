// Hion — sensor and actuator faults for the host closed loop (fault-injection HIL, issue #6).
//
// A FaultSpec describes what goes wrong between the plant and the controller; SimulateWithFaults
// runs SimulateLoop (hion/sim/closed_loop.h) with those faults applied on the plant's side, so
// that every controller kind meets exactly the same faults and none of them knows about them:
//
//   sensor noise      each observed state component gets + σ N(0, 1)
//   delay             the observation delivered at t is the plant state at t − d (d: whole ticks);
//                     it is stamped with its measurement time t − d (as firmware that timestamps
//                     its samples does), or, with DelayStamp::kArrival, with t (a firmware that
//                     does not know its latency)
//   dropout           each scheduled observation is lost with probability p
//   jitter            the n-th observation is taken at n Δ + e_n, e_n uniform on the whole ticks
//                     in [−j, j] (2 j < Δ, so observations stay ordered), stamped with the time it
//                     was actually taken
//   saturation        the actuator applies clamp(u, −u_max, u_max): the plant, the recorded command
//                     and J all see the applied value; the controller is not told
//   NaN burst         observations measured in [t0, t1) are NaN in every component (a sensor
//                     that fails); the controller's guards must reject them
//
// Noise, delay, dropout, jitter and saturation apply while the fault window [active_from,
// active_until) is open (default: the whole run; for delay and jitter the time that counts is the
// arrival, for saturation the tick); the NaN burst has its own interval. Order per scheduled
// observation: jitter picks the tick, dropout may lose it, delay picks the measured state, then
// NaN burst (by measurement time), then noise.
//
// Determinism: every fault draws from its own hion::RandomStream (hion/random.h: std::mt19937_64's
// raw output turned into 53-bit uniforms and Box–Muller normals, not by <random>'s distributions,
// whose algorithms differ between standard libraries) seeded from (seed, fault) through
// SplitMix64. The same spec gives the same run everywhere, and switching one fault on or off does
// not change the realisation of another (the dropout pattern of "dropout 20 %" is the same with
// or without noise).
//
// Host only (std::vector history, std::function hook).
#ifndef HION_SIM_FAULTS_H_
#define HION_SIM_FAULTS_H_

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "hion/controller.h"
#include "hion/random.h"
#include "hion/sim/closed_loop.h"

namespace hion::sim {

/// Which time an observation delayed by the sensor is stamped with.
enum class DelayStamp {
  kMeasurement,  ///< t − d: the time the state was measured (default; firmware with timestamps)
  kArrival,      ///< t: the time it reached the controller (the latency is unknown to it)
};

/// What goes wrong between plant and controller. Defaults: nothing (see the file comment).
struct FaultSpec {
  std::uint64_t seed = 1;
  /// The window in which noise, delay, dropout, jitter and saturation apply: [from, until).
  double active_from = 0.0;
  double active_until = std::numeric_limits<double>::infinity();
  double noise_sigma = 0.0;        ///< σ of the Gaussian noise on every observed component
  double delay = 0.0;              ///< s; a whole number of ticks
  DelayStamp delay_stamp = DelayStamp::kMeasurement;
  double dropout = 0.0;            ///< probability in [0, 1] that a scheduled observation is lost
  double jitter = 0.0;             ///< s, ±; a whole number of ticks, 2 jitter < Δ
  double saturation = std::numeric_limits<double>::infinity();  ///< |u| ≤ saturation (applied)
  double nan_from = 0.0;           ///< observations measured in [nan_from, nan_until) are NaN
  double nan_until = 0.0;

  bool HasNanBurst() const { return nan_until > nan_from; }
  bool HasSaturation() const { return std::isfinite(saturation); }
  /// True when any fault can change the loop (a spec with only zeros runs SimulateLoop as is).
  bool Any() const {
    return noise_sigma > 0.0 || delay > 0.0 || dropout > 0.0 || jitter > 0.0 ||
           HasSaturation() || HasNanBurst();
  }
  bool Active(double t) const { return t >= active_from - 1e-12 && t < active_until - 1e-12; }
};

/// What the faults did during one run.
struct FaultCounts {
  int scheduled = 0;        ///< observations the (jittered) schedule called for
  int delivered = 0;        ///< of those, reached the controller (possibly NaN or noisy)
  int dropped = 0;          ///< lost by dropout
  int nan = 0;              ///< delivered as NaN (NaN burst)
  int delayed = 0;          ///< delivered with a delay > 0
  int jittered = 0;         ///< taken off the nominal grid
  long saturated_ticks = 0; ///< ticks whose command the actuator clamped
};

namespace internal {

/// One fault's random stream (hion/random.h), seeded from the spec's seed and the fault's id.
class FaultStream : public RandomStream {
 public:
  FaultStream(std::uint64_t seed, std::uint64_t fault)
      : RandomStream(SplitMix64(SplitMix64(seed) ^ SplitMix64(fault))) {}
};

/// Stream ids: fixed, so that a fault's realisation does not depend on which others are on.
enum FaultStreamId : std::uint64_t { kNoiseStream = 1, kDropoutStream = 2, kJitterStream = 3 };

}  // namespace internal

/// The sensor side of the faults: decides, tick by tick, whether an observation reaches the
/// controller, which state it carries and the time it is stamped with. Its Observe() is
/// SimulateLoop's `observe` hook with the loop's own schedule switched off (sample_ticks = 1):
/// the sensor keeps the nominal schedule (every `sample_ticks`) itself, and a history of the plant
/// state for the delay.
template <int N>
class FaultySensor {
 public:
  FaultySensor(const FaultSpec& spec, double tick, int sample_ticks)
      : spec_(spec),
        tick_(tick),
        sample_ticks_(std::max(1, sample_ticks)),
        delay_ticks_(std::lround(spec.delay / tick)),
        jitter_ticks_(std::lround(spec.jitter / tick)),
        noise_(spec.seed, internal::kNoiseStream),
        dropout_(spec.seed, internal::kDropoutStream),
        jitter_(spec.seed, internal::kJitterStream),
        history_(static_cast<std::size_t>(delay_ticks_ + 1)) {
    next_due_ = DueTick(0);
  }

  /// The hook: `measured` holds the plant state at t on entry; returns whether an observation is
  /// delivered at t, with the state to deliver in `measured` and its stamp in last_stamp().
  bool Observe(double t, std::array<double, N>* measured) {
    const long k = std::lround(t / tick_);
    history_[static_cast<std::size_t>(k % (delay_ticks_ + 1))] = *measured;
    if (k != next_due_) return false;
    ++counts_.scheduled;
    if (next_due_ != next_sample_ * sample_ticks_) ++counts_.jittered;
    ++next_sample_;
    next_due_ = DueTick(next_sample_);

    const bool active = spec_.Active(t);
    // Draw from each stream at every scheduled observation, in or out of the window, so that the
    // realisation does not depend on where the window is.
    const double lost = spec_.dropout > 0.0 ? dropout_.Unit() : 1.0;
    if (active && lost < spec_.dropout) {
      ++counts_.dropped;
      if (spec_.noise_sigma > 0.0)
        for (int i = 0; i < N; ++i) noise_.Normal();
      return false;
    }
    long delay = active ? std::min(delay_ticks_, k) : 0;
    const long measured_tick = k - delay;
    *measured = history_[static_cast<std::size_t>(measured_tick % (delay_ticks_ + 1))];
    const double measured_at = measured_tick * tick_;
    if (delay > 0) ++counts_.delayed;
    stamp_ = spec_.delay_stamp == DelayStamp::kArrival ? t : measured_at;
    if (spec_.HasNanBurst() && measured_at >= spec_.nan_from - 1e-12 &&
        measured_at < spec_.nan_until - 1e-12) {
      measured->fill(std::numeric_limits<double>::quiet_NaN());
      ++counts_.nan;
    }
    if (spec_.noise_sigma > 0.0)
      for (int i = 0; i < N; ++i) {
        const double e = noise_.Normal();
        if (active) (*measured)[i] += spec_.noise_sigma * e;
      }
    ++counts_.delivered;
    return true;
  }

  /// The stamp of the observation delivered last (see DelayStamp).
  double last_stamp() const { return stamp_; }
  const FaultSpec& spec() const { return spec_; }
  FaultCounts& counts() { return counts_; }
  const FaultCounts& counts() const { return counts_; }

 private:
  /// The tick at which observation n is taken: n Δ, jittered while the window is open at n Δ.
  long DueTick(long n) {
    const long nominal = n * sample_ticks_;
    const long offset = spec_.jitter > 0.0 ? jitter_.Symmetric(jitter_ticks_) : 0;
    if (!spec_.Active(nominal * tick_)) return nominal;
    return std::max(0L, nominal + offset);
  }

  FaultSpec spec_;
  double tick_;
  long sample_ticks_;
  long delay_ticks_;
  long jitter_ticks_;
  internal::FaultStream noise_, dropout_, jitter_;
  std::vector<std::array<double, N>> history_;  ///< plant state of the last delay + 1 ticks
  long next_sample_ = 0;
  long next_due_ = 0;
  double stamp_ = 0.0;
  FaultCounts counts_;
};

/// A controller seen through the faults: Observe() takes the sensor's stamp instead of the loop's
/// time, and Command() goes through the saturating actuator. Everything else is passed on. The
/// wrapped controller (any model of hion/controller.h) is not owned.
template <class Controller>
class FaultInjectingController
    : public ControllerTypes<typename Controller::Scalar, Controller::kStates,
                             Controller::kControls, Controller::kReferenced> {
  using Types = ControllerTypes<typename Controller::Scalar, Controller::kStates,
                                Controller::kControls, Controller::kReferenced>;

 public:
  using typename Types::Scalar;
  using typename Types::State;
  using typename Types::Control;
  using typename Types::Reference;
  using Types::kStates;

  FaultInjectingController(Controller* controller, FaultySensor<kStates>* sensor)
      : controller_(controller), sensor_(sensor) {
    static_assert(IsController<FaultInjectingController>::value,
                  "not a controller of hion/controller.h (its aliases; Observe, "
                  "SetReference, Command, Predict)");
  }

  std::uint32_t Observe(const State& x, Scalar /*arrival*/) {
    return controller_->Observe(x, static_cast<Scalar>(sensor_->last_stamp()));
  }
  std::uint32_t SetReference(const Reference& x_r, Scalar t) { return controller_->SetReference(x_r, t); }
  /// The controller's command, then the actuator: clamp to ±saturation while the window is open.
  std::uint32_t Command(Scalar t, Control* u) {
    const std::uint32_t status = controller_->Command(t, u);
    const FaultSpec& spec = sensor_->spec();
    if (spec.HasSaturation() && spec.Active(static_cast<double>(t))) {
      const Scalar limit = static_cast<Scalar>(spec.saturation);
      bool clamped = false;
      for (Scalar& v : *u) {
        // NaN stays NaN (the loop records it as non-finite): the actuator does not hide it.
        if (v > limit || v < -limit) {
          v = v > limit ? limit : -limit;
          clamped = true;
        }
      }
      sensor_->counts().saturated_ticks += clamped;
    }
    return status;
  }
  std::uint32_t Predict(Scalar t, State* x, Control* u) { return controller_->Predict(t, x, u); }
  /// The wrapped controller's co-state where it has one; NaN otherwise.
  void PredictCostate(Scalar t, State* costate) {
    if constexpr (HasPredictCostate<Controller>::value) {
      controller_->PredictCostate(t, costate);
    } else {
      costate->fill(std::numeric_limits<Scalar>::quiet_NaN());
    }
  }

 private:
  Controller* controller_;
  FaultySensor<kStates>* sensor_;
};

/// A closed loop under faults: the loop's record plus what the faults did.
template <int N, int M, int R>
struct FaultyLoopResult {
  LoopResult<N, M, R> loop;
  FaultCounts counts;
};

/// SimulateLoop (same arguments) with `faults` applied on the plant's side. Without any fault
/// (FaultSpec::Any() false) this is SimulateLoop itself; with faults the recorded `u` is the
/// command the actuator applied and `observed` marks the observations that reached the
/// controller.
template <class System, class Cost, class Controller>
FaultyLoopResult<System::kStates, System::kControls, Cost::kReferenced> SimulateWithFaults(
    const System& plant, const Cost& cost, Controller& controller,
    const std::array<double, System::kStates>& x0, const LoopOptions<Cost::kReferenced>& options,
    const FaultSpec& faults) {
  constexpr int N = System::kStates;
  FaultyLoopResult<N, System::kControls, Cost::kReferenced> out;
  if (!faults.Any()) {
    out.loop = SimulateLoop(plant, cost, controller, x0, options);
    for (const auto& s : out.loop.trace) out.counts.scheduled += s.observed;
    out.counts.delivered = out.counts.scheduled;
    return out;
  }
  FaultySensor<N> sensor(faults, options.tick, options.sample_ticks);
  FaultInjectingController<Controller> faulty(&controller, &sensor);
  LoopOptions<Cost::kReferenced> every_tick = options;
  every_tick.sample_ticks = 1;  // the sensor keeps the schedule
  out.loop = SimulateLoop(plant, cost, faulty, x0, every_tick,
                          [&sensor](double t, std::array<double, N>* measured) {
                            return sensor.Observe(t, measured);
                          });
  out.counts = sensor.counts();
  return out;
}

}  // namespace hion::sim

#endif  // HION_SIM_FAULTS_H_
