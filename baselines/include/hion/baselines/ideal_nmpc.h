// Hion baselines — ideal NMPC: the fixed-horizon optimal-control problem solved to convergence
// at every observation (paper Table 1's "what an unlimited computer would do").
//
// Problem. At an observation x_o at time t_o, with reference x_r and horizon T (2.5 s by
// default), in the time since the observation t̂ = t − t_o:
//
//   minimise    J = ∫_0^T L(t̂, x(t̂), x_r, u(t̂)) dt̂
//   subject to  x' = f(t̂, x, u),   x(0) = x_o,   x[referenced[j]](T) = x_r[j]   (others free)
//               u_min <= u(t̂) <= u_max                         (if given a ControlBox)
//
// — the two-point boundary-value problem Hion's T-mano model is trained to solve (same L, same
// terminal condition, same horizon), so the comparison differs only in how it is solved.
//
// Method. hion::train::DirectTranscription (ocp/include/hion/ocp/direct_transcription.h):
// multiple shooting on t̂_k = k T/K, k = 0..K, with the control piecewise constant,
//
//   u(t̂) = u_k  for t̂ ∈ [t̂_k, t̂_{k+1}),
//
// each interval integrated by `substeps` RK4 steps, the running cost by the same RK4 (Mayer
// form), the defects x_{k+1} − Φ_k(x_k, u_k) driven to |d| <= 1e-12 (relative) by an augmented
// Lagrangian around Levenberg–Marquardt. The control grid is no coarser than the firmware tick:
// K = 2500 for T = 2.5 s gives h = T/K = 1 ms, so the plan is exactly what a 1 kHz actuator can
// play and the discrete optimum is within O(h) of the continuous infimum even for singular costs
// (u absent from L, impulsive optimum: the first move is then large, ~ Δv/h).
//
// Warm start. Each solve after the first starts from the previous solution shifted by the
// elapsed time (train::ShiftedGuess: states and co-states interpolated at t̂ + (t_o − t_o,prev),
// controls at the middle of each new interval, all held past the old horizon), with the previous
// multipliers and penalty. The first solve is cold (straight-line states, zero controls).
//
// Playback, reference changes, the horizon's end and failures are the shared receding-horizon
// loop of hion/baselines/receding_baseline.h: u_k for t − t_o in [t̂_k, t̂_{k+1}); a reference
// change between observations re-solves from the plan's predicted state at that time; past T
// without an observation, re-solve from the predicted end state; a solve that does not converge
// keeps the previous plan (flagged kStatusFallback, recorded as not accepted).
//
// Predicted state between nodes: the node integrated with its move by RK4 (`substeps` steps per
// interval), i.e. the transcription's own model of the plant.
//
// Cost (measured, Release, on a shared 2-core machine): one Levenberg–Marquardt iteration at
// K = 2500 is ~5 ms. The cold first solve of the comparison scenario takes 49 iterations
// (0.3–0.4 s); warm-started solves every 0.5 s take 28 on average (median 0.18–0.24 s, max
// 0.5–0.7 s at the reference steps) — the warm start saves less than one might hope because
// every augmented-Lagrangian round restarts Levenberg–Marquardt. Recorded per solve in stats().
//
// Host-side (Ceres, heap). No exceptions in the control path: invalid options make every solve
// fail (the message is in last_solution().message), so the commands stay zero, flagged.
#ifndef HION_BASELINES_IDEAL_NMPC_H_
#define HION_BASELINES_IDEAL_NMPC_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

#include "hion/baselines/receding_baseline.h"
#include "hion/control_box.h"
#include "hion/ocp/direct_transcription.h"

namespace hion::baselines {

/// Settings of IdealNmpc.
struct IdealNmpcOptions {
  double horizon = 2.5;  ///< T, seconds
  /// K: control intervals over the horizon. The default makes T/K = 1 ms, the firmware tick, for
  /// the default horizon; keep T/K a whole number of ticks so that moves switch on ticks.
  int intervals = 2500;
  /// RK4 steps per interval, in the transcription and in the predicted state. Two steps of
  /// 0.5 ms already give the closed-loop J to 6 digits on the comparison scenario (1, 2 and 4
  /// steps give the same J = 0.316517 for its first horizon; the plant is RK4 at 0.1 ms).
  int substeps = 2;
  /// Start each solve from the previous solution shifted by the elapsed time (else cold).
  bool warm_start = true;
  /// Everything else of the transcription (tolerances, penalties, iteration limits, linear
  /// solver, threads). Its `intervals` and `substeps` are replaced by the two fields above.
  ocp::TranscriptionOptions transcription;
};

/// Ideal NMPC with the interface of hion::RecedingController (see the file comment).
///
///   IdealNmpc<VanDerPol, SecondOrderCost> nmpc(VanDerPol{}, TrackingAndSpeedCost(), {});
///   nmpc.SetReference({0.0}, 0.0);
///   nmpc.Observe({1.0, 0.0}, 0.0);
///   nmpc.Command(t, &u);            // solves at the first call after an observation
///   nmpc.stats().median_seconds();
template <class System, class Cost>
class IdealNmpc
    : public internal::RecedingBaseline<IdealNmpc<System, Cost>, System::kStates,
                                        System::kControls, Cost::kReferenced> {
  using Base = internal::RecedingBaseline<IdealNmpc<System, Cost>, System::kStates,
                                          System::kControls, Cost::kReferenced>;
  friend Base;

 public:
  using typename Base::Control;
  using typename Base::Plan;
  using typename Base::Reference;
  using typename Base::State;
  using Transcription = ocp::DirectTranscription<System, Cost>;
  using Solution = typename Transcription::Result;

  /// `box`: bounds on the controls (default none); the transcription then solves the bounded
  /// problem (ocp::DirectTranscription's active set), so every move is inside the box.
  IdealNmpc(const System& model, const Cost& cost, const IdealNmpcOptions& options,
            const ControlBox<System::kControls>& box = {})
      : model_(model), options_(options), solver_(model, cost, TranscriptionFor(options), box) {}

  const IdealNmpcOptions& options() const { return options_; }
  /// The plant model the plans are computed with.
  const System& model() const { return model_; }
  /// The last transcription result, accepted or not (message, co-states, defects, timing).
  const Solution& last_solution() const { return last_; }

  /// The plan's co-state estimate λ(t) (the transcription's multipliers, H = L + λᵀf),
  /// interpolated linearly between nodes and held past the horizon; NaN without a plan. Does not
  /// solve: call after Command/Predict. hion::sim::SimulateLoop records it when present.
  std::uint32_t PredictCostate(double t, State* costate) const {
    if (!this->has_plan() || accepted_.costates.empty() || !std::isfinite(t)) {
      costate->fill(std::numeric_limits<double>::quiet_NaN());
      return kStatusNoPlan;
    }
    *costate = ocp::InterpolateNodes(accepted_.times, accepted_.costates,
                                                 std::max(0.0, t - this->plan().start));
    return kStatusOk;
  }

 private:
  static ocp::TranscriptionOptions TranscriptionFor(const IdealNmpcOptions& options) {
    ocp::TranscriptionOptions o = options.transcription;
    o.intervals = options.intervals;
    o.substeps = options.substeps;
    return o;
  }

  /// One solve from (x_o, t_o), warm-started from the accepted solution behind `previous`.
  bool SolvePlan(const State& x_o, double t_o, const Reference& x_r, const Plan* previous,
                 Plan* plan, SolveRecord* record) {
    const int intervals = options_.intervals;
    typename Transcription::Guess shifted;
    const typename Transcription::Guess* guess = nullptr;
    if (options_.warm_start && previous != nullptr && accepted_.converged &&
        static_cast<int>(accepted_.controls.size()) == intervals) {
      shifted = ocp::ShiftedGuess(accepted_, t_o - previous->start, intervals);
      if (static_cast<int>(shifted.controls.size()) == intervals) guess = &shifted;
    }
    last_ = solver_.Solve(x_o, x_r, options_.horizon, guess);
    record->iterations = last_.iterations;
    record->converged = last_.converged;
    record->predicted_cost = last_.cost;
    record->constraint_violation = last_.constraint_violation;
    if (!last_.converged) return false;
    plan->start = t_o;
    plan->step = options_.horizon / intervals;
    plan->steps_per_interval = options_.substeps;
    plan->nodes = last_.states;
    plan->moves = last_.controls;
    if (!plan->AllFinite()) return false;
    accepted_ = last_;
    return true;
  }

  System model_;
  IdealNmpcOptions options_;
  Transcription solver_;
  Solution last_;      // the last solve's result
  Solution accepted_;  // the result behind the plan under way (the warm start of the next solve)
};

}  // namespace hion::baselines

#endif  // HION_BASELINES_IDEAL_NMPC_H_
