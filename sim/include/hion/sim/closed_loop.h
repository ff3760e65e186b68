// Hion — host-side closed-loop simulation ("hardware in the loop" on the host).
//
// The plant is integrated finely (RK4, `plant_substeps` steps per controller tick, the command
// held over the tick), and the controller runs exactly as in firmware: once per tick it may get
// a reference update and an observation, then it is asked for the command. The cost
// J = ∫ L(t, x, x_r, u) dt is integrated along with the plant (the same RK4 on an extra state),
// so it is measured on the plant's own trajectory, not on the controller's prediction.
//
// The wall time of the controller calls of each tick (SetReference, Observe, Command — not the
// Predict and PredictCostate calls that only feed the record) is measured with a steady clock
// and kept per tick, so that the compute cost per observation, per re-plan and per second of
// operation can be reported.
#ifndef HION_SIM_CLOSED_LOOP_H_
#define HION_SIM_CLOSED_LOOP_H_

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "hion/controller.h"
#include "hion/rk4.h"
#include "hion/system.h"

namespace hion::sim {

/// A reference value that takes effect at `time`.
template <int R>
struct ReferenceStep {
  double time = 0.0;
  std::array<double, R> value{};
};

/// The scenario: timing of the loop and the reference schedule.
template <int R>
struct LoopOptions {
  double duration = 20.0;
  double tick = 1e-3;          ///< controller period (the actuator is written every tick)
  int plant_substeps = 10;     ///< RK4 steps of the plant per tick
  int sample_ticks = 500;      ///< an observation every this many ticks (Δ = sample_ticks tick)
  std::vector<ReferenceStep<R>> references;  ///< sorted by time; the first applies from t = 0
};

/// One record per tick.
template <int N, int M, int R>
struct LoopSample {
  double t = 0.0;
  std::array<double, N> x{};        ///< plant state at t
  std::array<double, N> x_h{};      ///< the controller's predicted state at t
  std::array<double, M> u{};        ///< command applied over [t, t + tick)
  std::array<double, R> x_r{};
  bool observed = false;            ///< an observation was given at this tick
  bool replanned = false;           ///< the controller re-planned (reference change, horizon)
  std::uint32_t status = 0;
  /// The controller's co-state estimate λ(t), where it has one (see HasPredictCostate); NaN
  /// otherwise.
  std::array<double, N> costate = NaNArray<N>();
  /// Wall time of this tick's controller calls (SetReference, Observe, Command), in seconds.
  double compute_seconds = 0.0;

  template <int K>
  static std::array<double, K> NaNArray() {
    std::array<double, K> a;
    a.fill(std::numeric_limits<double>::quiet_NaN());
    return a;
  }
};

template <int N, int M, int R>
struct LoopResult {
  std::vector<LoopSample<N, M, R>> trace;
  double cost = 0.0;                ///< J = ∫ L dt on the plant trajectory
  double tracking = 0.0;            ///< ∫ (x[referenced_0] - x_r)^2 dt
  double max_abs_u = 0.0;
  double max_replan_jump = 0.0;     ///< largest |Δu| between consecutive ticks at a re-plan
  /// max_c |u_c(t) − u_c(t − tick)| at every observation delivered on a tick where the reference
  /// did not change (the jump a new plan alone makes: smooth commands across re-plans).
  std::vector<double> observation_jumps;
  bool finite = true;               ///< every command and state stayed finite
  double compute_seconds = 0.0;     ///< Σ of LoopSample::compute_seconds over the trace
};

/// Runs `controller` (any model of hion/controller.h) on `plant` from x0. `cost` is the Lagrangian L(t, x, x_r, u) whose
/// integral is reported; `observe` may alter what the controller sees (noise, dropouts) and
/// returns false to drop an observation. Controllers that also have PredictCostate (see
/// HasPredictCostate) get their co-state recorded.
template <class System, class Cost, class Controller>
LoopResult<System::kStates, System::kControls, Cost::kReferenced> SimulateLoop(
    const System& plant, const Cost& cost, Controller& controller,
    const std::array<double, System::kStates>& x0, const LoopOptions<Cost::kReferenced>& options,
    std::function<bool(double t, std::array<double, System::kStates>* measured)> observe = {}) {
  static_assert(IsController<Controller>::value,
                "not a controller of hion/controller.h (its aliases; Observe, "
                "SetReference, Command, Predict)");
  constexpr int N = System::kStates, M = System::kControls, R = Cost::kReferenced;
  using Scalar = typename Controller::Scalar;
  LoopResult<N, M, R> out;
  std::array<double, N> x = x0;
  std::array<double, R> x_r = options.references.empty() ? std::array<double, R>{}
                                                         : options.references.front().value;
  std::size_t next_reference = 0;
  const long ticks = std::lround(options.duration / options.tick);
  const double h = options.tick / options.plant_substeps;
  std::array<double, M> previous_u{};
  out.trace.reserve(static_cast<std::size_t>(ticks) + 1);

  auto to_scalar = [](const auto& a) {
    std::array<Scalar, std::tuple_size<std::decay_t<decltype(a)>>::value> s;
    for (std::size_t i = 0; i < a.size(); ++i) s[i] = static_cast<Scalar>(a[i]);
    return s;
  };

  for (long k = 0; k <= ticks; ++k) {
    const double t = k * options.tick;
    LoopSample<N, M, R> s;
    s.t = t;
    s.x = x;
    // The observation is measured before the clock starts: `observe` stands for the sensor.
    std::array<double, N> measured = x;
    const bool sample_due = k % options.sample_ticks == 0;
    const bool deliver = sample_due && (!observe || observe(t, &measured));
    const auto started = std::chrono::steady_clock::now();
    bool reference_changed = false;
    while (next_reference < options.references.size() &&
           options.references[next_reference].time <= t + 1e-12) {
      reference_changed = true;
      x_r = options.references[next_reference++].value;
      s.status |= controller.SetReference(to_scalar(x_r), static_cast<Scalar>(t));
    }
    if (deliver) {
      s.status |= controller.Observe(to_scalar(measured), static_cast<Scalar>(t));
      s.observed = true;
    }
    std::array<Scalar, M> u_s;
    s.status |= controller.Command(static_cast<Scalar>(t), &u_s);
    s.compute_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    out.compute_seconds += s.compute_seconds;
    std::array<Scalar, N> xh_s;
    std::array<Scalar, M> unused;
    controller.Predict(static_cast<Scalar>(t), &xh_s, &unused);
    for (int i = 0; i < N; ++i) s.x_h[i] = static_cast<double>(xh_s[i]);
    for (int c = 0; c < M; ++c) s.u[c] = static_cast<double>(u_s[c]);
    if constexpr (HasPredictCostate<Controller>::value) {
      std::array<Scalar, N> costate;
      controller.PredictCostate(static_cast<Scalar>(t), &costate);
      for (int i = 0; i < N; ++i) s.costate[i] = static_cast<double>(costate[i]);
    }
    s.x_r = x_r;
    s.replanned = (s.status & kStatusReplanned) != 0;
    double jump = 0.0;
    for (int c = 0; c < M; ++c) {
      if (!std::isfinite(s.u[c])) out.finite = false;
      out.max_abs_u = std::max(out.max_abs_u, std::abs(s.u[c]));
      if (k > 0) jump = std::max(jump, std::abs(s.u[c] - previous_u[c]));
      if (k > 0 && (s.observed || s.replanned))
        out.max_replan_jump = std::max(out.max_replan_jump, std::abs(s.u[c] - previous_u[c]));
    }
    if (k > 0 && s.observed && !reference_changed) out.observation_jumps.push_back(jump);
    previous_u = s.u;
    out.trace.push_back(s);
    if (k == ticks) break;

    // Plant over [t, t + tick) with the command held; J and the tracking integral ride along
    // as two more states (x, J, ∫ e²).
    const ControlVector<double, M> u = s.u;
    const auto deriv = [&](double tt, const std::array<double, N + 2>& y) {
      std::array<double, N> xx;
      std::copy(y.begin(), y.begin() + N, xx.begin());
      const std::array<double, N> f = plant.Dynamics(tt, xx, u);
      std::array<double, N + 2> dy;
      std::copy(f.begin(), f.end(), dy.begin());
      dy[N] = cost(tt, xx, x_r, u);
      const double e = xx[cost.referenced[0]] - x_r[0];
      dy[N + 1] = e * e;
      return dy;
    };
    std::array<double, N + 2> y;
    std::copy(x.begin(), x.end(), y.begin());
    y[N] = out.cost;
    y[N + 1] = out.tracking;
    for (int sub = 0; sub < options.plant_substeps; ++sub) y = Rk4Step(deriv, t + sub * h, h, y);
    std::copy(y.begin(), y.begin() + N, x.begin());
    out.cost = y[N];
    out.tracking = y[N + 1];
    for (int i = 0; i < N; ++i)
      if (!std::isfinite(x[i])) out.finite = false;
    if (!out.finite) break;
  }
  return out;
}

}  // namespace hion::sim

#endif  // HION_SIM_CLOSED_LOOP_H_
