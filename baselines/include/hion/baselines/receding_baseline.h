// Hion baselines — the receding-horizon machinery the optimisation-based baselines share
// (IdealNmpc in ideal_nmpc.h, Slmpc in slmpc.h): a zero-order-hold plan, its playback between
// observations, re-solving on a reference change or past the horizon, and solve statistics.
//
// A plan starts at t_o and holds the move u_k on [t_o + k h, t_o + (k + 1) h), k = 0..K−1, with
// node states x_k = x(t_o + k h) of the controller's model. Between nodes the predicted state is
// the model integrated from the node with u_k held (RK4, `steps_per_interval` steps per h), so
// prediction and playback agree with what the solver optimised.
//
// The loop (RecedingBaseline) has the interface hion::sim::SimulateLoop and firmware loops use
// (the same as hion::RecedingController):
//
//   Observe(x, t)          records the problem (x_o = x, t_o = t);
//   SetReference(x_r, t)   with a plan under way and x_r changed: records the problem from the
//                          plan's predicted state at t (x_o := x_h(t), t_o := t), as Hion does
//                          (paper §4.4), flagged kStatusReplanned;
//   Command(t, &u)         solves a recorded problem if there is one, then plays u_k for
//                          t − t_o in [t_k, t_{k+1});
//   Predict(t, &x, &u)     the same, and the predicted state.
//
// Solves are deferred to the next Command/Predict so that a reference change and an observation
// in the same tick cost one solve, from the observation; the solve still happens at the tick
// where the change or observation arrived. Past the horizon (t − t_o >= K h, no observation
// since) the baseline re-solves from its predicted end state x_K at t_o + K h, flagged
// kStatusBeyondHorizon | kStatusReplanned: the same policy as Hion's default
// (BeyondHorizon::kReplanFromPrediction), so neither side is penalised by a hold.
//
// Failures never reach the actuator as NaN: a solve that fails (not converged, non-finite) leaves
// the previous plan in place, and every command played from it is flagged kStatusFallback until a
// solve succeeds; with no previous plan the command is zero, flagged kStatusNoPlan. Past the end of
// such a stale plan the last move is held (no re-solve is attempted until the next observation or
// reference change). Non-finite observations and references are rejected (flagged), as in
// RecedingController.
//
// Host-side (std::vector, Ceres through the solvers); no exceptions in the control path.
#ifndef HION_BASELINES_RECEDING_BASELINE_H_
#define HION_BASELINES_RECEDING_BASELINE_H_

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "hion/controller.h"
#include "hion/finite.h"
#include "hion/system.h"
#include "hion/ocp/direct_transcription.h"  // ocp::IntegrateInterval (RK4)

namespace hion::baselines {

/// Why a controller solved its horizon problem.
enum class SolveReason {
  kObservation,      ///< a measured state arrived
  kReferenceChange,  ///< x_r changed between observations: solved from the predicted state
  kBeyondHorizon,    ///< no observation by the end of the plan: solved from its predicted end
};

/// One solve of the horizon problem.
struct SolveRecord {
  double time = 0.0;           ///< t_o: the time the solved problem starts at
  SolveReason reason = SolveReason::kObservation;
  double seconds = 0.0;        ///< wall time of the solve (std::chrono::steady_clock)
  /// IdealNmpc: Levenberg–Marquardt iterations over all augmented-Lagrangian rounds.
  /// Slmpc: linearisations (QPs) solved.
  int iterations = 0;
  /// IdealNmpc: the transcription met its tolerances. Slmpc: the successive linearisation met
  /// SlmpcOptions::iteration_tolerance within SlmpcOptions::iterations.
  bool converged = false;
  /// The new plan replaced the one under way. False after a failed solve: the previous plan
  /// continues (flagged kStatusFallback) and no non-finite command is ever produced.
  bool accepted = false;
  /// J = ∫ L dt of the plan over the horizon, from the controller's own model of the plant:
  /// IdealNmpc re-simulates its controls finely (TranscriptionResult::cost); Slmpc simulates its
  /// moves on the non-linear model. NaN when the solve failed.
  double predicted_cost = std::numeric_limits<double>::quiet_NaN();
  /// How far the plan misses its constraints, in state units. IdealNmpc: the transcription's
  /// defects and terminal miss. Slmpc: max_j |x[referenced[j]](T) − x_r[j]| of the non-linear
  /// prediction (the linearised model meets it exactly; this is the linearisation's error).
  double constraint_violation = std::numeric_limits<double>::quiet_NaN();
  /// Slmpc only: max |u^(i) − u^(i−1)| of the last linearisation, the convergence measure of
  /// the successive linearisation (NaN for IdealNmpc and after a failed first QP).
  double last_update = std::numeric_limits<double>::quiet_NaN();
};

/// Every solve of a controller, with summaries.
struct SolveStats {
  std::vector<SolveRecord> records;

  /// Number of solves.
  int solves() const { return static_cast<int>(records.size()); }
  /// Solves whose plan was not used (the previous plan continued).
  int failures() const {
    return static_cast<int>(std::count_if(records.begin(), records.end(),
                                          [](const SolveRecord& r) { return !r.accepted; }));
  }
  /// Solves that did not converge (accepted or not).
  int unconverged() const {
    return static_cast<int>(std::count_if(records.begin(), records.end(),
                                          [](const SolveRecord& r) { return !r.converged; }));
  }
  int total_iterations() const {
    int sum = 0;
    for (const SolveRecord& r : records) sum += r.iterations;
    return sum;
  }
  double total_seconds() const {
    double sum = 0.0;
    for (const SolveRecord& r : records) sum += r.seconds;
    return sum;
  }
  double max_seconds() const {
    double m = 0.0;
    for (const SolveRecord& r : records) m = std::max(m, r.seconds);
    return m;
  }
  /// Median wall time of one solve (mean of the two middle ones for an even count; 0 if none).
  double median_seconds() const {
    if (records.empty()) return 0.0;
    std::vector<double> s;
    s.reserve(records.size());
    for (const SolveRecord& r : records) s.push_back(r.seconds);
    std::sort(s.begin(), s.end());
    const std::size_t n = s.size();
    return n % 2 == 1 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
  }
};


/// A zero-order-hold plan: moves u_k on [start + k step, start + (k + 1) step) and the model's
/// node states x_k at start + k step, k = 0..K (K = moves.size()).
template <int N, int M>
struct ZeroOrderHoldPlan {
  using State = StateVector<double, N>;
  using Control = ControlVector<double, M>;

  double start = 0.0;           ///< t_o
  double step = 0.0;            ///< h: length of one move
  int steps_per_interval = 1;   ///< RK4 steps per move when predicting between nodes
  std::vector<State> nodes;     ///< x_k, k = 0..K
  std::vector<Control> moves;   ///< u_k, k = 0..K−1

  /// The grid index is floor(s / h) up to this fraction of a move, so that times on the grid
  /// computed in floating point (k * tick) fall in the move they start, not the one before.
  static constexpr double kGridTolerance = 1e-6;

  double Horizon() const { return step * static_cast<double>(moves.size()); }

  /// Index of the move under way at s = t − start (K past the horizon), s >= 0. Clamped in
  /// double before the conversion: s may be any number of moves away (or NaN: 0).
  std::size_t Index(double s) const {
    const double k = std::floor(s / step + kGridTolerance);
    if (!(k > 0.0)) return 0;
    return k >= static_cast<double>(moves.size()) ? moves.size() : static_cast<std::size_t>(k);
  }
  bool IsBeyond(double s) const { return Index(s) >= moves.size(); }

  /// u_k at s (the last move past the horizon).
  const Control& MoveAt(double s) const { return moves[std::min(Index(s), moves.size() - 1)]; }

  /// The model's state at s: node k integrated with u_k over s − t_k (the end node past the
  /// horizon). The model's time argument is the time since `start`, as in the solvers.
  template <class System>
  State StateAt(const System& model, double s) const {
    const std::size_t k = std::min(Index(s), moves.size());
    const double rest = s - step * static_cast<double>(k);
    if (k == moves.size() || rest <= 1e-12 * step) return nodes[k];
    const int n = std::max(1, static_cast<int>(std::ceil(steps_per_interval * rest / step - 1e-9)));
    return ocp::IntegrateInterval(model, step * static_cast<double>(k), rest, n,
                                              nodes[k], moves[k], [](double, double, const State&) {});
  }

  bool AllFinite() const {
    if (nodes.size() != moves.size() + 1 || moves.empty()) return false;
    for (const State& x : nodes)
      if (!hion::AllFinite(x)) return false;
    for (const Control& u : moves)
      if (!hion::AllFinite(u)) return false;
    return true;
  }
};

namespace internal {

/// The receding-horizon loop of a baseline (see the file comment), by CRTP. Derived provides
///
///   const System& model() const;
///   bool SolvePlan(const State& x_o, double t_o, const Reference& x_r, const Plan* previous,
///                  Plan* plan, SolveRecord* record);
///
/// where SolvePlan fills a finite plan starting at t_o and returns true, or returns false (the
/// plan under way, `previous`, then continues). It fills the record's iterations, converged,
/// predicted_cost, constraint_violation and last_update; the loop times the call and fills the
/// rest.
template <class Derived, int N, int M, int R>
class RecedingBaseline : public ControllerTypes<double, N, M, R> {
  using Types = ControllerTypes<double, N, M, R>;

 public:
  using typename Types::State;
  using typename Types::Control;
  using typename Types::Reference;
  using Plan = ZeroOrderHoldPlan<N, M>;

  /// A measured state at time t: the next Command/Predict solves from it.
  std::uint32_t Observe(const State& x, double t) {
    if (!AllFinite(x) || !std::isfinite(t)) return kStatusRejectedObservation;
    SetPending(x, t, SolveReason::kObservation);
    has_observation_ = true;
    return kStatusOk;
  }

  /// A new reference at time t. With a plan under way and x_r changed, the next Command/Predict
  /// solves from the plan's predicted state at t (flagged kStatusReplanned).
  std::uint32_t SetReference(const Reference& x_r, double t) {
    if (!AllFinite(x_r) || !std::isfinite(t)) return kStatusRejectedReference;
    std::uint32_t status = kStatusOk;
    if (has_reference_ && x_r != x_r_) {
      // A problem recorded earlier than t is solved against the reference it was recorded with;
      // one recorded at t itself is simply solved against the new reference.
      if (pending_ && !SameTime(pending_t_, t)) status |= SolvePending();
      if (!pending_ && has_plan_) {
        State x;
        Control u;
        const double s = t - plan_.start;
        if (s >= 0.0 && s <= plan_.Horizon() + Plan::kGridTolerance * plan_.step) {
          // Up to and including the plan's end the state is known without solving: at t_o + T
          // exactly (a step on an observation tick at Δ = T) no beyond-horizon solve is wasted.
          x = plan_.StateAt(derived().model(), s);
          if (stale_) status |= kStatusFallback;
        } else {
          status |= Playback(t, &x, &u);
        }
        if (AllFinite(x)) {
          SetPending(x, t, SolveReason::kReferenceChange);
          status |= kStatusReplanned;
        }
      }
    }
    x_r_ = x_r;
    has_reference_ = true;
    return status;
  }

  /// The command at time t: u_k of the plan for t − t_o in [t_k, t_{k+1}) (solving first if an
  /// observation or reference change is pending). Never non-finite.
  std::uint32_t Command(double t, Control* u) {
    State x;
    return Playback(t, &x, u, /*with_state=*/false);
  }

  /// The predicted state and the command at time t, with the same flags as Command().
  std::uint32_t Predict(double t, State* x, Control* u) { return Playback(t, x, u); }

  /// Every solve so far.
  const SolveStats& stats() const { return stats_; }
  bool has_plan() const { return has_plan_; }
  /// The plan under way (valid when has_plan()).
  const Plan& plan() const { return plan_; }
  const Reference& reference() const { return x_r_; }

 protected:
  RecedingBaseline() {
    static_assert(IsController<Derived>::value,
                  "not a controller of hion/controller.h (its aliases; Observe, "
                  "SetReference, Command, Predict)");
  }

 private:
  Derived& derived() { return static_cast<Derived&>(*this); }

  static bool SameTime(double a, double b) {
    return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(a));
  }
  void SetPending(const State& x, double t, SolveReason reason) {
    pending_ = true;
    pending_x_ = x;
    pending_t_ = t;
    pending_reason_ = reason;
  }

  /// Solves from (x_o, t_o); installs the plan on success, else keeps the previous one (stale).
  std::uint32_t Solve(const State& x_o, double t_o, SolveReason reason) {
    SolveRecord record;
    record.time = t_o;
    record.reason = reason;
    Plan candidate;
    const auto start = std::chrono::steady_clock::now();
    const bool ok =
        derived().SolvePlan(x_o, t_o, x_r_, has_plan_ ? &plan_ : nullptr, &candidate, &record);
    record.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    record.accepted = ok && candidate.AllFinite();
    stats_.records.push_back(record);
    if (!record.accepted) {
      stale_ = true;
      return kStatusFallback;
    }
    plan_ = std::move(candidate);
    has_plan_ = true;
    stale_ = false;
    return kStatusOk;
  }

  std::uint32_t SolvePending() {
    if (!pending_ || !has_reference_) return kStatusOk;
    pending_ = false;
    return Solve(pending_x_, pending_t_, pending_reason_);
  }

  std::uint32_t Playback(double t, State* x, Control* u, bool with_state = true) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (!has_observation_ || !has_reference_ || !std::isfinite(t)) {
      u->fill(0.0);
      x->fill(nan);
      return kStatusNoPlan;
    }
    std::uint32_t status = SolvePending();
    if (!has_plan_) {
      u->fill(0.0);
      x->fill(nan);
      return status | kStatusNoPlan;
    }
    double s = t - plan_.start;
    if (s < 0.0) {
      s = 0.0;
      status |= kStatusTimeReversed;
    }
    // Past the horizon: re-solve from the predicted end, one horizon at a time, at most
    // kStaleHorizons times (each is a whole solve, and a gap of 1e30 s must not hang the loop);
    // beyond that the last move is held, flagged stale, as RecedingController does.
    const bool stale_gap = plan_.IsBeyond(s) && !(s <= kStaleHorizons * plan_.Horizon());
    if (stale_gap) status |= kStatusStale;
    for (int roll = 0; !stale_gap && roll < kStaleHorizons && plan_.IsBeyond(s) && !stale_; ++roll) {
      status |= kStatusBeyondHorizon;
      const State end = plan_.nodes.back();
      const std::uint32_t solved =
          Solve(end, plan_.start + plan_.Horizon(), SolveReason::kBeyondHorizon);
      status |= solved;
      if (solved & kStatusFallback) break;
      status |= kStatusReplanned;
      s = std::max(0.0, t - plan_.start);
    }
    if (plan_.IsBeyond(s)) status |= kStatusBeyondHorizon;  // stale plan: hold its last move
    *u = plan_.MoveAt(s);
    if (with_state) *x = plan_.StateAt(derived().model(), s);
    if (stale_) status |= kStatusFallback;
    return status;
  }

  Plan plan_;
  bool has_plan_ = false;
  bool stale_ = false;  // the last solve failed: plan_ is the previous one
  Reference x_r_{};
  bool has_reference_ = false;
  bool has_observation_ = false;
  bool pending_ = false;
  State pending_x_{};
  double pending_t_ = 0.0;
  SolveReason pending_reason_ = SolveReason::kObservation;
  SolveStats stats_;
};

}  // namespace internal

}  // namespace hion::baselines

#endif  // HION_BASELINES_RECEDING_BASELINE_H_
