// Hion OCP — the optimal-control oracle: direct transcription of the fixed-horizon
// two-point boundary-value problem, solved with Ceres.
//
// Problem. For a System (hion/system.h) and a Lagrangian L (hion/cost.h), horizon t_f > 0,
// initial state x_o and reference x_r:
//
//   minimise  J = ∫_0^{t_f} L(t, x, x_r, u) dt
//   subject to x' = f(t, x, u),  x(0) = x_o,  x[referenced[j]](t_f) = x_r[j]  (others free).
//
// t is the time since the start of the horizon (the paper's t̂). Controls are unbounded.
//
// Method, and why:
//
//  * Multiple shooting on the uniform grid t_k = k t_f / N with a piecewise-constant control u_k
//    on [t_k, t_{k+1}). Multiple shooting (node states are unknowns) keeps unstable dynamics such
//    as Van der Pol well conditioned where single shooting is not, and gives a banded Jacobian,
//    so sparse Cholesky makes one iteration O(N). A zero-order hold is what a sampled controller
//    plays, and it approximates the impulsive optima of singular problems (docs/method.md §3) by a
//    large first-interval control; a piecewise-linear control adds smoothness the optimum lacks.
//  * Each interval is integrated by `substeps` classic RK4 steps. Control switches fall on step
//    boundaries, so every step sees a smooth right-hand side and keeps fourth order.
//  * The objective is the same RK4 applied to the running cost as an extra state (Mayer form):
//    per step ΔJ = dt/6 (L_1 + 2 L_2 + 2 L_3 + L_4) at the four stage points. The discrete
//    problem is thus exactly the RK4 discretisation of the augmented system, and the weights are
//    positive, so with L = Σ_i ℓ_i² (LagrangianResiduals) every term is a Ceres residual
//    sqrt(2 w_stage) ℓ_i and ½ Σ r² = J.
//  * x(0) = x_o and the terminal reference are eliminated: node 0 is a constant parameter block
//    and the referenced components of node N are held at x_r by a ceres::SubsetManifold, so they
//    hold exactly. The shooting defects d_k = x_{k+1} − Φ_k(x_k, u_k) are enforced by an
//    augmented Lagrangian (method of multipliers), since Ceres has no equality constraints:
//    each outer round minimises J + Σ_k (ρ/2) |d_k + λ_k/ρ|² with Levenberg–Marquardt, then sets
//    λ_k ← λ_k + ρ d_k, and multiplies ρ by 10 when max|d| did not shrink by 10×. Moderate ρ
//    (1e4..1e7) reaches |d| ~ 1e-13; a pure penalty would need ρ so large that the normal
//    equations lose all precision. Early rounds are solved inexactly (function tolerance
//    ~ max|d|² of the previous round), the accepted round to a function tolerance of 1e-15.
//  * The multipliers are the discrete adjoint: λ_k → −λ(t_{k+1}), the PMP co-state with
//    H = L + λᵀf. They are returned as co-state estimates and carried in warm starts.
//  * Derivatives come from ceres::AutoDiffCostFunction (Jets through the system's own templated
//    Dynamics), one residual block per interval.
//  * The reported cost re-simulates the piecewise-constant control from x_o with a finer RK4
//    (`evaluation_substeps`) and integrates Cost::operator() directly, independently of the
//    residual form; `simulation_error` says how far that re-simulation lands from the nodes.
//
// For singular problems (u absent from L) the discrete optimum has a cost above the continuous
// infimum that converges to it as N grows (roughly like 1/N, the width of the first interval,
// which is where the impulsive part of the optimum lives); for regular problems the gap shrinks
// like 1/N². The solve is deterministic for num_threads = 1.
//
// Cost: one Levenberg–Marquardt iteration is O(N) (~0.3 ms at N = 100 for a 2-state system with
// SPARSE_NORMAL_CHOLESKY; DENSE_QR is ~600× slower at N = 200). A cold solve takes 15–300
// iterations (Gauss–Newton converges linearly here: it drops the multipliers' curvature term
// λᵀ∇²Φ); a warm start from the previous solution, shifted, a handful.
//
// Host-side (Ceres, heap, std::string). Nothing here is differentiated by hand: a new system or
// cost needs no code in this file (a non-quadratic cost needs a LagrangianResiduals).
#ifndef HION_OCP_DIRECT_TRANSCRIPTION_H_
#define HION_OCP_DIRECT_TRANSCRIPTION_H_

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <ceres/ceres.h>

#include "hion/control_box.h"
#include "hion/cost.h"
#include "hion/finite.h"
#include "hion/ocp/lagrangian_residuals.h"
#include "hion/ocp/shooting_interval.h"
#include "hion/scalar.h"
#include "hion/system.h"

namespace hion::ocp {

/// The linear solver the transcription uses by default: sparse Cholesky on the normal equations
/// when Ceres was built with a sparse library (Debian's has SuiteSparse), else dense QR.
inline ceres::LinearSolverType DefaultTranscriptionLinearSolver() {
  return ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE) ||
                 ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)
             ? ceres::SPARSE_NORMAL_CHOLESKY
             : ceres::DENSE_QR;
}

/// The sparse library that goes with DefaultTranscriptionLinearSolver().
inline ceres::SparseLinearAlgebraLibraryType DefaultTranscriptionSparseLibrary() {
  return ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)
             ? ceres::SUITE_SPARSE
             : ceres::EIGEN_SPARSE;
}

/// Discretisation and solver settings.
struct TranscriptionOptions {
  int intervals = 100;            ///< N: control intervals of the uniform grid, >= 1
  /// RK4 steps per interval in the transcription, >= 1. The error of an impulsive first interval
  /// scales like substeps^-4 independently of N (its time scale shrinks with the interval).
  int substeps = 8;
  int evaluation_substeps = 64;   ///< RK4 steps per interval when re-simulating the result
  /// Accept when every defect satisfies |d_k,i| <= constraint_tolerance (1 + max_k |x_k,i|):
  /// relative to the size of state i so that fast states (an impulsive velocity) are judged
  /// against their own round-off. J then has an error of about N |λ| times this.
  double constraint_tolerance = 1e-12;
  double initial_penalty = 1e4;   ///< ρ of the augmented Lagrangian when the guess has none
  double max_penalty = 1e9;       ///< ρ stops growing here (the normal equations lose precision)
  int max_outer_iterations = 30;  ///< multiplier updates (one Ceres solve each)
  int max_iterations = 500;       ///< Levenberg–Marquardt iterations per Ceres solve
  ceres::LinearSolverType linear_solver = DefaultTranscriptionLinearSolver();
  ceres::SparseLinearAlgebraLibraryType sparse_library = DefaultTranscriptionSparseLibrary();
  /// Threads for residual evaluation. With more than one, Ceres sums in a thread-dependent order,
  /// so results may differ in the last bits from run to run.
  int num_threads = 1;
  bool verbose = false;           ///< print Ceres' per-iteration log and one line per outer round
};

/// An initial guess on the grid t_k = k t_f / N (for example a previous solution, see
/// TranscriptionResult::AsGuess and ShiftedGuess).
template <int N, int M>
struct TranscriptionGuess {
  /// x(t_k), k = 0..N. Node 0 and the referenced components of node N are replaced by x_o, x_r.
  std::vector<StateVector<double, N>> states;
  /// u on [t_k, t_{k+1}), k = 0..N−1.
  std::vector<ControlVector<double, M>> controls;
  /// λ(t_k), k = 0..N (node 0 unused), or empty to start the multipliers at zero.
  std::vector<StateVector<double, N>> costates;
  /// ρ to start from; 0 for TranscriptionOptions::initial_penalty.
  double penalty = 0.0;
  /// The control weight ε of the regularised solution this guess comes from (0: none). A
  /// bounded problem warm-started from such a guess is solved at the same ε first (its own
  /// active set did not settle before, and trying again would cost ~50 active-set rounds).
  double regularisation = 0.0;
};

/// What DirectTranscription::Solve found. After invalid input only `message` is set; after a
/// Ceres failure also the last iterate (times, states, controls).
template <int N, int M>
struct TranscriptionResult {
  /// True when the defects meet constraint_tolerance and the last Ceres solve converged.
  bool converged = false;
  std::string message;  ///< why it stopped, or what was wrong with the input

  std::vector<double> times;                      ///< t_k = k t_f / N, k = 0..N
  std::vector<StateVector<double, N>> states;     ///< x(t_k) at the nodes
  std::vector<ControlVector<double, M>> controls; ///< u on [t_k, t_{k+1}), k = 0..N−1
  /// Estimates of the PMP co-state λ(t_k) (H = L + λᵀf), k = 0..N, from the multipliers.
  std::vector<StateVector<double, N>> costates;

  /// J of the piecewise-constant control applied from x_o, re-simulated with
  /// evaluation_substeps RK4 steps per interval: the cost a plant would incur.
  double cost = std::numeric_limits<double>::quiet_NaN();
  /// J of the discrete problem (the transcription's RK4 and quadrature at the nodes).
  double transcription_cost = std::numeric_limits<double>::quiet_NaN();
  /// Max |x_{k+1} − Φ_k(x_k, u_k)| and |x_N[referenced] − x_r| (infinity norm, state units).
  double constraint_violation = std::numeric_limits<double>::infinity();
  /// Max |x_k − x̃(t_k)| with x̃ the re-simulation behind `cost`, including the terminal
  /// reference: the transcription's integration error plus its defects, accumulated.
  double simulation_error = std::numeric_limits<double>::quiet_NaN();

  /// Bounded controls: false when the active set did not settle (the message says so).
  bool active_set_settled = true;
  /// Bounded controls on a singular problem whose own active set does not settle: the control
  /// weight ε the accepted solution was regularised with (0: the problem's own solution), and
  /// the rigorous bound ε·t_f·Σ_c max(u_min,c², u_max,c²) on how far its `cost` (under the
  /// problem's own L) can be above the optimum's: J(u_ε) ≤ J_ε(u_ε) ≤ J_ε(u*) ≤ J(u*) + ε∫|u*|².
  double regularisation = 0.0;
  double suboptimality_bound = 0.0;
  int iterations = 0;        ///< Levenberg–Marquardt iterations over all outer rounds
  int outer_iterations = 0;  ///< Ceres solves (multiplier updates)
  double penalty = 0.0;      ///< final ρ
  double solve_seconds = 0.0;

  /// This solution as the initial guess of a problem on the same grid.
  TranscriptionGuess<N, M> AsGuess() const {
    return {states, controls, costates, penalty, regularisation};
  }
};

/// A warm start for the problem that begins `shift` seconds later with a horizon of the same
/// length, discretised with `intervals` intervals (the receding-horizon use): states and
/// co-states interpolated linearly at t + shift, controls taken at the middle of each new
/// interval, and all three held at their last value beyond the old horizon.
template <int N, int M>
TranscriptionGuess<N, M> ShiftedGuess(const TranscriptionResult<N, M>& previous, double shift,
                                      int intervals);

/// Direct-transcription solver for one System and Cost; Solve may be called repeatedly (for
/// example at every sample of an NMPC loop, warm-started from the previous solution).
template <class System, class Cost>
class DirectTranscription {
 public:
  static constexpr int kStates = System::kStates;
  static constexpr int kControls = System::kControls;
  static constexpr int kReferenced = Cost::kReferenced;
  static_assert(Cost::kStates == kStates && Cost::kControls == kControls,
                "the cost's sizes must match the system's");

  using State = StateVector<double, kStates>;
  using Control = ControlVector<double, kControls>;
  using Reference = ReferenceVector<double, kReferenced>;
  using Result = TranscriptionResult<kStates, kControls>;
  using Guess = TranscriptionGuess<kStates, kControls>;

  /// `box` bounds the controls (solved by an active set: held at a bound where they would leave
  /// the box, released where the gradient points back inside); unbounded by default.
  DirectTranscription(System system, Cost cost, TranscriptionOptions options = {},
                      const ControlBox<kControls>& box = {})
      : system_(std::move(system)), cost_(std::move(cost)), terms_(cost_),
        options_(std::move(options)), box_(box) {}

  const TranscriptionOptions& options() const { return options_; }

  /// Solves the problem from x_o to x_r over [0, horizon]. Without a guess, the states start on
  /// the straight line from x_o to x_o with its referenced components replaced by x_r, and the
  /// controls at zero. Never throws for bad input: the result then has converged = false and
  /// says why in `message`. With bounds on a singular problem the answer may be a regularised
  /// solution within a stated bound of the optimum (Result::regularisation; SolveByContinuation).
  Result Solve(const State& x_o, const Reference& x_r, double horizon,
               const Guess* guess = nullptr) const;

 private:
  /// Solve without the continuation: the problem itself, from the guess.
  /// `active_set_rounds`: the most rounds a bounded problem's active set may take.
  Result SolveOnce(const State& x_o, const Reference& x_r, double horizon, const Guess* guess,
                   int active_set_rounds = kMaxActiveSetRounds) const;
  static constexpr int kMaxActiveSetRounds = 50;
  /// From a regularised solution the set settles in a few rounds or not at all (measured: at
  /// N = 2500 on the comparison problem 50 failing rounds cost 11 s, 25× the regularised solve).
  static constexpr int kRoundsFromRegularisedStart = 10;
  class IntervalResidual;
  struct Transcription;
  struct MultiplierRounds;

  // The oracle must not stop early: the final round stops on (almost) no progress rather than
  // on Ceres' defaults. Earlier rounds, whose multipliers are still off, stop sooner.
  static constexpr double kFinalFunctionTolerance = 1e-15;
  // Raise ρ when a round shrinks max|d| by less than 10×.
  static constexpr double kMinDefectReduction = 0.1;

  // The steps of Solve, in order.
  bool Validate(const State& x_o, const Reference& x_r, double horizon, const Guess* guess,
                std::string* error) const;
  bool MakeSolverOptions(ceres::Solver::Options* options, std::string* error) const;
  void InitialIterate(const State& x_o, const Reference& x_r, double horizon, const Guess* guess,
                      Result* result, MultiplierRounds* rounds) const;
  void BuildProblem(const Reference& x_r, double h, Result* result,
                    Transcription* transcription) const;
  bool InitialGuessFinite(const Result& result, double h, const Reference& x_r,
                          MultiplierRounds* rounds) const;
  bool RunMultiplierRounds(const Reference& x_r, double h, ceres::Solver::Options* options,
                           Transcription* transcription, MultiplierRounds* rounds,
                           Result* result) const;
  void Summarize(const State& x_o, const Reference& x_r, double h, const MultiplierRounds& rounds,
                 Result* result) const;
  bool SolveWithActiveSet(const Reference& x_r, double h, int max_rounds,
                          ceres::Solver::Options* options, MultiplierRounds* rounds,
                          Result* result) const;
  /// The solution of the problem with every control weight raised to at least `weight`
  /// (from `start`, else cold), when that changes the problem and it converges.
  std::optional<Result> Regularised(const State& x_o, const Reference& x_r, double horizon,
                                    double weight, const Guess* start) const;
  /// For a bounded problem whose active set did not settle from a cold start (a singular arc
  /// against a bound): see Solve.
  Result SolveByContinuation(const State& x_o, const Reference& x_r, double horizon,
                             const Guess* guess, Result failed) const;
  /// `solution` (of the problem regularised with `weight`) as this problem's answer if its
  /// suboptimality bound is small enough (costs under this problem's L, the note in the message).
  bool AcceptRegularised(const State& x_o, const Reference& x_r, double horizon, double weight,
                         Result* solution) const;
  static constexpr double kRegularisingControlWeight = 1e-3;   // the first ε
  static constexpr double kContinuationFactor = 1e-2;          // ε shrinks by this per step
  static constexpr double kSmallestControlWeight = 1e-13;
  /// A regularised solution is accepted when its suboptimality bound is this small relative
  /// to 1 + J.
  static constexpr double kAcceptedSuboptimality = 1e-6;
  void EvaluateCosts(const State& x_o, const Reference& x_r, double h, Result* result) const;

  std::vector<State> MeasureDefects(const Result& result, double h, const Reference& x_r,
                                    double* absolute, double* relative) const;
  State CostateAtStart(const ceres::CostFunction& first_interval, const Result& result) const;
  State Propagate(double t0, double h, int substeps, const State& x, const Control& u,
                  const Reference& x_r, double* cost) const;

  System system_;
  Cost cost_;
  LagrangianResiduals<Cost> terms_;
  TranscriptionOptions options_;
  ControlBox<kControls> box_;
};

// ---------------------------------------------------------------------------------------------
// Implementation.

namespace internal {

using hion::internal::HasControlWeight;  // hion/cost.h

template <std::size_t N>
double MaxAbsDifference(const std::array<double, N>& a, const std::array<double, N>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < N; ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

}  // namespace internal

/// Residual block of interval k over (x_k, u_k, x_{k+1}): first the shifted, scaled defect
/// sqrt(ρ) d_k + λ_k / sqrt(ρ) (n entries), then the RK4-stage cost terms sqrt(2 w) ℓ_i.
template <class System, class Cost>
class DirectTranscription<System, Cost>::IntervalResidual {
 public:
  IntervalResidual(const DirectTranscription* owner, double t0, double h, const Reference& x_r)
      : owner_(owner), t0_(t0), h_(h), x_r_(x_r) {}

  int num_residuals() const {
    return kStates + 4 * owner_->options_.substeps * owner_->terms_.size();
  }

  /// Sets ρ and λ_k for the next Ceres solve.
  void SetMultiplier(double penalty, const State& multiplier) {
    sqrt_penalty_ = std::sqrt(penalty);
    for (int i = 0; i < kStates; ++i) shift_[i] = multiplier[i] / sqrt_penalty_;
  }

  template <class T>
  bool operator()(const T* x_k, const T* u_k, const T* x_next, T* residuals) const {
    StateVector<T, kStates> x;
    ControlVector<T, kControls> u;
    ReferenceVector<T, kReferenced> x_r;
    for (int i = 0; i < kStates; ++i) x[i] = x_k[i];
    for (int c = 0; c < kControls; ++c) u[c] = u_k[c];
    for (int j = 0; j < kReferenced; ++j) x_r[j] = Constant<T>(x_r_[j]);
    T* cost_terms = residuals + kStates;
    const int num_terms = owner_->terms_.size();
    const StateVector<T, kStates> end = IntegrateInterval(
        owner_->system_, t0_, h_, owner_->options_.substeps, x, u,
        [&](double weight, double t, const StateVector<T, kStates>& y) {
          owner_->terms_(Constant<T>(t), y, x_r, u, cost_terms);
          const T scale = Constant<T>(std::sqrt(2.0 * weight));
          for (int i = 0; i < num_terms; ++i) cost_terms[i] *= scale;
          cost_terms += num_terms;
        });
    for (int i = 0; i < kStates; ++i) {
      residuals[i] = Constant<T>(sqrt_penalty_) * (x_next[i] - end[i]) + Constant<T>(shift_[i]);
    }
    return true;
  }

 private:
  const DirectTranscription* owner_;
  double t0_, h_;
  Reference x_r_;
  double sqrt_penalty_ = 1.0;
  State shift_{};
};

template <class System, class Cost>
bool DirectTranscription<System, Cost>::Validate(const State& x_o, const Reference& x_r,
                                                 double horizon, const Guess* guess,
                                                 std::string* error) const {
  const TranscriptionOptions& o = options_;
  const auto fail = [&](std::string what) {
    *error = "invalid input: " + std::move(what);
    return false;
  };
  if (!(std::isfinite(horizon) && horizon > 0.0)) return fail("horizon must be finite and > 0");
  if (!AllFinite(x_o)) return fail("initial state x_o must be finite");
  if (!AllFinite(x_r)) return fail("reference x_r must be finite");
  if (o.intervals < 1) return fail("intervals must be >= 1");
  if (o.substeps < 1 || o.evaluation_substeps < 1) return fail("substeps must be >= 1");
  if (!(o.constraint_tolerance > 0.0)) return fail("constraint_tolerance must be > 0");
  if (!(o.initial_penalty > 0.0 && std::isfinite(o.max_penalty) &&
        o.max_penalty >= o.initial_penalty)) {
    return fail("penalties must satisfy 0 < initial_penalty <= max_penalty < inf");
  }
  if (o.max_outer_iterations < 1 || o.max_iterations < 1) {
    return fail("iteration limits must be >= 1");
  }
  if (o.num_threads < 1) return fail("num_threads must be >= 1");
  std::string why;
  if (!terms_.Valid(&why)) return fail(why);
  for (int a = 0; a < kReferenced; ++a) {
    for (int b = 0; b < a; ++b) {
      if (cost_.referenced[a] == cost_.referenced[b]) {
        return fail("cost: referenced states must be distinct");
      }
    }
  }
  if (guess != nullptr) {
    const std::size_t n = static_cast<std::size_t>(o.intervals);
    if (guess->states.size() != n + 1 || guess->controls.size() != n ||
        !(guess->costates.empty() || guess->costates.size() == n + 1)) {
      return fail("guess must have intervals + 1 states, intervals controls and intervals + 1 "
                  "co-states (or none)");
    }
    for (const State& x : guess->states) {
      if (!AllFinite(x)) return fail("guess states must be finite");
    }
    for (const Control& u : guess->controls) {
      if (!AllFinite(u)) return fail("guess controls must be finite");
    }
    for (const State& l : guess->costates) {
      if (!AllFinite(l)) return fail("guess co-states must be finite");
    }
    if (!(guess->penalty >= 0.0 && std::isfinite(guess->penalty))) {
      return fail("guess penalty must be finite and >= 0");
    }
  }
  return true;
}

template <class System, class Cost>
typename DirectTranscription<System, Cost>::State DirectTranscription<System, Cost>::Propagate(
    double t0, double h, int substeps, const State& x, const Control& u, const Reference& x_r,
    double* cost) const {
  double sum = 0.0;
  const State end = IntegrateInterval(
      system_, t0, h, substeps, x, u, [&](double weight, double t, const State& y) {
        if (cost != nullptr) sum += weight * cost_(t, y, x_r, u);
      });
  if (cost != nullptr) *cost = sum;
  return end;
}

/// The Ceres problem of one solve over the unknowns of a Result (states, controls): one
/// residual block per interval over (x_k, u_k, x_{k+1}), owned by `problem`.
template <class System, class Cost>
struct DirectTranscription<System, Cost>::Transcription {
  ceres::Problem problem;
  std::vector<IntervalResidual*> blocks;             ///< interval k's functor, for its multiplier
  std::vector<ceres::CostFunction*> cost_functions;  ///< interval k's cost function
};

/// The method of multipliers' state from one Ceres solve to the next.
template <class System, class Cost>
struct DirectTranscription<System, Cost>::MultiplierRounds {
  std::vector<State> multipliers;  ///< λ_k of interval k's defect
  double penalty = 0.0;            ///< ρ
  /// Max |d_k,i| of the last measurement, and relative to the size of each state.
  double violation = 0.0, scaled_violation = 0.0;
  State costate_0{};               ///< λ(t_0) after the last round
  bool inner_converged = false;    ///< the last Ceres solve converged
  std::string ceres_message;       ///< the last Ceres solve's message
};

template <class System, class Cost>
typename DirectTranscription<System, Cost>::Result DirectTranscription<System, Cost>::Solve(
    const State& x_o, const Reference& x_r, double horizon, const Guess* guess) const {
  const auto start_time = std::chrono::steady_clock::now();
  Result result;
  if (box_.AnyBounded() && guess != nullptr && guess->regularisation > 0.0) {
    // Continue where the guess's own solve ended: at its regularisation.
    std::optional<Result> regularised =
        Regularised(x_o, x_r, horizon, guess->regularisation, guess);
    if (regularised && AcceptRegularised(x_o, x_r, horizon, guess->regularisation, &*regularised)) {
      result = std::move(*regularised);
    } else {
      Guess exact = *guess;
      exact.regularisation = 0.0;
      result = Solve(x_o, x_r, horizon, &exact);
    }
  } else {
    result = SolveOnce(x_o, x_r, horizon, guess);
    if (!result.converged && box_.AnyBounded() && !result.active_set_settled)
      result = SolveByContinuation(x_o, x_r, horizon, guess, std::move(result));
  }
  result.solve_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return result;
}

template <class System, class Cost>
typename DirectTranscription<System, Cost>::Result DirectTranscription<System, Cost>::SolveOnce(
    const State& x_o, const Reference& x_r, double horizon, const Guess* guess,
    int active_set_rounds) const {
  const auto start_time = std::chrono::steady_clock::now();
  const auto seconds_so_far = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  };
  Result result;
  if (!Validate(x_o, x_r, horizon, guess, &result.message)) return result;
  ceres::Solver::Options solver_options;
  if (!MakeSolverOptions(&solver_options, &result.message)) return result;

  const double h = horizon / options_.intervals;
  MultiplierRounds rounds;
  InitialIterate(x_o, x_r, horizon, guess, &result, &rounds);
  for (Control& u : result.controls)
    for (int c = 0; c < kControls; ++c) u[c] = box_.Project(c, u[c]);  // identity if unbounded
  if (!InitialGuessFinite(result, h, x_r, &rounds)) {
    result.message = "the dynamics or the cost are not finite along the initial guess";
    result.solve_seconds = seconds_so_far();
    return result;
  }
  bool solved = false;
  if (box_.AnyBounded()) {
    solved = SolveWithActiveSet(x_r, h, active_set_rounds, &solver_options, &rounds, &result);
  } else {
    Transcription transcription;
    BuildProblem(x_r, h, &result, &transcription);
    solved = RunMultiplierRounds(x_r, h, &solver_options, &transcription, &rounds, &result);
  }
  if (solved) Summarize(x_o, x_r, h, rounds, &result);
  result.solve_seconds = seconds_so_far();
  return result;
}

/// A singular arc against a bound (no control cost) can keep the active set from settling. The
/// same problem with a small control cost ε = kRegularisingControlWeight settles, and its
/// solution is usually a start from which the problem itself does (measured: 60 of 60 samples of
/// the comparison problem with |u| <= 20 at N = 400). Where it is not, ε continues down by
/// kContinuationFactor, each solve warm-started from the last, until the suboptimality bound
/// ε·t_f·Σ max(u_min², u_max²) is below kAcceptedSuboptimality (1 + J): that regularised
/// solution is the result (AcceptRegularised). Otherwise `failed` is returned.
template <class System, class Cost>
typename DirectTranscription<System, Cost>::Result
DirectTranscription<System, Cost>::SolveByContinuation(const State& x_o, const Reference& x_r,
                                                       double horizon, const Guess* guess,
                                                       Result failed) const {
  std::optional<Result> regularised =
      Regularised(x_o, x_r, horizon, kRegularisingControlWeight, guess);
  if (!regularised) return failed;
  Guess warm = regularised->AsGuess();
  Result exact = SolveOnce(x_o, x_r, horizon, &warm, kRoundsFromRegularisedStart);
  if (exact.converged) return exact;
  for (double weight = kRegularisingControlWeight; weight >= kSmallestControlWeight;
       weight *= kContinuationFactor) {
    if (weight < kRegularisingControlWeight) {
      regularised = Regularised(x_o, x_r, horizon, weight, &warm);
      if (!regularised) return failed;
      warm = regularised->AsGuess();
    }
    if (AcceptRegularised(x_o, x_r, horizon, weight, &*regularised)) return std::move(*regularised);
  }
  return failed;
}

template <class System, class Cost>
bool DirectTranscription<System, Cost>::AcceptRegularised(const State& x_o, const Reference& x_r,
                                                          double horizon, double weight,
                                                          Result* solution) const {
  // Σ_c max((u_min − o)², (u_max − o)²), o the control term's origin: the largest
  // ∫|u − o|²/t_f in the box, so the regulariser adds at most weight·t_f times it to J.
  const ControlVector<double, kControls> origin = ControlOriginOf(cost_, x_r);
  double squared_box = 0.0;
  for (int c = 0; c < kControls; ++c) {
    const double low = box_.min[c] - origin[c], high = box_.max[c] - origin[c];
    squared_box += std::max(low * low, high * high);
  }
  const double bound = weight * horizon * squared_box;  // infinite if a side is unbounded
  EvaluateCosts(x_o, x_r, horizon / options_.intervals, solution);
  if (!(bound <= kAcceptedSuboptimality * (1.0 + std::abs(solution->cost)))) return false;
  solution->regularisation = weight;
  solution->suboptimality_bound = bound;
  char note[160];
  std::snprintf(note, sizeof note,
                "; regularised by a control weight %.0e (the active set of the problem itself "
                "does not settle): J within %.1e of the optimum",
                weight, bound);
  solution->message += note;
  return true;
}

template <class System, class Cost>
std::optional<typename DirectTranscription<System, Cost>::Result>
DirectTranscription<System, Cost>::Regularised(const State& x_o, const Reference& x_r,
                                               double horizon, double weight,
                                               const Guess* start) const {
  if constexpr (internal::HasControlWeight<Cost>::value) {
    Cost regularised = cost_;
    bool changed = false;
    for (int c = 0; c < kControls; ++c) {
      if (regularised.control_weight[c] < weight) {
        regularised.control_weight[c] = weight;
        changed = true;
      }
    }
    if (!changed) return std::nullopt;
    // The regularised problem itself (a start from a regularised solution is used as a start).
    Guess plain;
    if (start != nullptr) {
      plain = *start;
      plain.regularisation = 0.0;
    }
    Result solution = DirectTranscription(system_, regularised, options_, box_)
                          .SolveOnce(x_o, x_r, horizon, start != nullptr ? &plain : nullptr);
    if (solution.converged) return solution;
  }
  return std::nullopt;
}

/// Levenberg–Marquardt with the configured linear solver; fails when Ceres rejects the options.
template <class System, class Cost>
bool DirectTranscription<System, Cost>::MakeSolverOptions(ceres::Solver::Options* options,
                                                          std::string* error) const {
  const TranscriptionOptions& o = options_;
  options->minimizer_type = ceres::TRUST_REGION;
  options->trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options->linear_solver_type = o.linear_solver;
  options->sparse_linear_algebra_library_type = o.sparse_library;
  options->num_threads = o.num_threads;
  options->max_num_iterations = o.max_iterations;
  options->function_tolerance = kFinalFunctionTolerance;  // lowered per round (RunMultiplierRounds)
  options->gradient_tolerance = 1e-15;
  options->parameter_tolerance = 1e-13;
  options->logging_type = o.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  options->minimizer_progress_to_stdout = o.verbose;
  std::string why;
  if (!options->IsValid(&why)) {
    *error = "invalid input: Ceres options: " + why;
    return false;
  }
  return true;
}

/// The grid, and the unknowns' start: the guess, or the straight line from x_o to x_o with its
/// referenced components replaced by x_r and zero controls; x(0) = x_o and x_N[referenced] = x_r.
template <class System, class Cost>
void DirectTranscription<System, Cost>::InitialIterate(const State& x_o, const Reference& x_r,
                                                       double horizon, const Guess* guess,
                                                       Result* result,
                                                       MultiplierRounds* rounds) const {
  const TranscriptionOptions& o = options_;
  const int n_int = o.intervals;
  // Unknowns, contiguous so that each node and control is one parameter block.
  result->times.resize(n_int + 1);
  for (int k = 0; k <= n_int; ++k) result->times[k] = horizon * k / n_int;
  result->times[n_int] = horizon;
  std::vector<State>& x = result->states;
  std::vector<Control>& u = result->controls;
  rounds->multipliers.assign(n_int, State{});
  rounds->penalty = o.initial_penalty;
  State x_end = x_o;
  for (int j = 0; j < kReferenced; ++j) x_end[cost_.referenced[j]] = x_r[j];
  if (guess != nullptr) {
    x = guess->states;
    u = guess->controls;
    if (!guess->costates.empty()) {
      for (int k = 0; k < n_int; ++k) {
        for (int i = 0; i < kStates; ++i) rounds->multipliers[k][i] = -guess->costates[k + 1][i];
      }
    }
    if (guess->penalty > 0.0) rounds->penalty = std::min(guess->penalty, o.max_penalty);
  } else {
    x.resize(n_int + 1);
    u.assign(n_int, Control{});
    for (int k = 0; k <= n_int; ++k) {
      const double s = static_cast<double>(k) / n_int;
      for (int i = 0; i < kStates; ++i) x[k][i] = (1.0 - s) * x_o[i] + s * x_end[i];
    }
  }
  x[0] = x_o;
  for (int j = 0; j < kReferenced; ++j) x[n_int][cost_.referenced[j]] = x_r[j];
}

/// One residual block per interval on `result`'s states and controls; node 0 constant, the
/// referenced components of node N held by a SubsetManifold.
template <class System, class Cost>
void DirectTranscription<System, Cost>::BuildProblem(const Reference& x_r, double h,
                                                     Result* result,
                                                     Transcription* transcription) const {
  const int n_int = options_.intervals;
  std::vector<State>& x = result->states;
  std::vector<Control>& u = result->controls;
  ceres::Problem& problem = transcription->problem;
  transcription->blocks.assign(n_int, nullptr);
  transcription->cost_functions.assign(n_int, nullptr);
  for (int k = 0; k < n_int; ++k) {
    auto functor = std::make_unique<IntervalResidual>(this, result->times[k], h, x_r);
    transcription->blocks[k] = functor.get();
    const int num_residuals = functor->num_residuals();
    transcription->cost_functions[k] =
        new ceres::AutoDiffCostFunction<IntervalResidual, ceres::DYNAMIC, kStates, kControls,
                                        kStates>(functor.release(), num_residuals);
    problem.AddResidualBlock(transcription->cost_functions[k], nullptr, x[k].data(), u[k].data(),
                             x[k + 1].data());
  }
  problem.SetParameterBlockConstant(x[0].data());
  if (kReferenced == kStates) {
    problem.SetParameterBlockConstant(x[n_int].data());
  } else if (kReferenced > 0) {
    const std::vector<int> held(cost_.referenced.begin(), cost_.referenced.end());
    problem.SetManifold(x[n_int].data(), new ceres::SubsetManifold(kStates, held));
  }
}

/// The defects d_k = x_{k+1} − Φ_k(x_k, u_k); `absolute` gets max |d_k,i|, `relative` max
/// |d_k,i| / (1 + max_k |x_k,i|), both infinity when not finite.
template <class System, class Cost>
std::vector<typename DirectTranscription<System, Cost>::State>
DirectTranscription<System, Cost>::MeasureDefects(const Result& result, double h,
                                                  const Reference& x_r, double* absolute,
                                                  double* relative) const {
  const int n_int = options_.intervals;
  const std::vector<State>& x = result.states;
  State scale;
  for (int i = 0; i < kStates; ++i) scale[i] = 1.0;
  for (const State& node : x) {
    for (int i = 0; i < kStates; ++i) scale[i] = std::max(scale[i], 1.0 + std::abs(node[i]));
  }
  *absolute = *relative = 0.0;
  std::vector<State> defects(n_int);
  for (int k = 0; k < n_int; ++k) {
    const State end =
        Propagate(result.times[k], h, options_.substeps, x[k], result.controls[k], x_r, nullptr);
    for (int i = 0; i < kStates; ++i) {
      defects[k][i] = x[k + 1][i] - end[i];
      *absolute = std::max(*absolute, std::abs(defects[k][i]));
      *relative = std::max(*relative, std::abs(defects[k][i]) / scale[i]);
    }
  }
  if (!std::isfinite(*relative)) *absolute = *relative = std::numeric_limits<double>::infinity();
  return defects;
}

/// Measures the initial defects into `rounds`; false when the dynamics or the cost are not
/// finite along the initial guess (said here rather than through Ceres' log).
template <class System, class Cost>
bool DirectTranscription<System, Cost>::InitialGuessFinite(const Result& result, double h,
                                                           const Reference& x_r,
                                                           MultiplierRounds* rounds) const {
  MeasureDefects(result, h, x_r, &rounds->violation, &rounds->scaled_violation);
  bool finite = std::isfinite(rounds->scaled_violation);
  for (int k = 0; k < options_.intervals && finite; ++k) {
    double interval_cost = 0.0;
    Propagate(result.times[k], h, options_.substeps, result.states[k], result.controls[k], x_r,
              &interval_cost);
    finite = std::isfinite(interval_cost);
  }
  return finite;
}

/// λ(t_0) = ∂J/∂x_0: the gradient of interval 0's block with the multipliers of this round.
template <class System, class Cost>
typename DirectTranscription<System, Cost>::State DirectTranscription<System, Cost>::CostateAtStart(
    const ceres::CostFunction& first_interval, const Result& result) const {
  const int num_residuals = first_interval.num_residuals();
  std::vector<double> r(num_residuals), jac(num_residuals * kStates);
  const double* params[] = {result.states[0].data(), result.controls[0].data(),
                            result.states[1].data()};
  double* jacobians[] = {jac.data(), nullptr, nullptr};
  first_interval.Evaluate(params, r.data(), jacobians);
  State costate_0{};
  for (int i = 0; i < kStates; ++i) {
    double g = 0.0;
    for (int row = 0; row < num_residuals; ++row) g += jac[row * kStates + i] * r[row];
    costate_0[i] = g;
  }
  return costate_0;
}

/// Bounded controls, by a primal-dual active set around the method of multipliers: a control
/// that the last solve put beyond a bound is held at that bound; a held one whose gradient
/// ∂J/∂u (of its interval's block, multipliers included) points back into the box is released;
/// until no control changes. (Ceres' own bounds project the trust-region step onto the box,
/// which stalls the method of multipliers here: the defects stop shrinking.) A held control
/// whose gradient is zero to rounding (1e-6 of the largest) stays held. False, with converged =
/// false and a message, when Ceres fails or the set does not settle in `max_rounds` rounds.
template <class System, class Cost>
bool DirectTranscription<System, Cost>::SolveWithActiveSet(const Reference& x_r, double h,
                                                           int max_rounds,
                                                           ceres::Solver::Options* options,
                                                           MultiplierRounds* rounds,
                                                           Result* result) const {
  constexpr double kReleaseTolerance = 1e-6;  // of the largest held gradient
  const int n_int = options_.intervals;
  // -1 at min, +1 at max, 0 free; a start (a guess) on a bound is held from the first round.
  std::vector<std::array<int, kControls>> held(n_int);
  for (int k = 0; k < n_int; ++k)
    for (int c = 0; c < kControls; ++c)
      held[k][c] = result->controls[k][c] == box_.min[c]   ? -1
                   : result->controls[k][c] == box_.max[c] ? 1
                                                           : 0;
  std::vector<std::vector<std::array<int, kControls>>> seen{held};
  for (int round = 0; round < max_rounds; ++round) {
    Transcription transcription;
    BuildProblem(x_r, h, result, &transcription);
    for (int k = 0; k < n_int; ++k) {
      std::vector<int> fixed;
      for (int c = 0; c < kControls; ++c) {
        if (held[k][c] == 0) continue;
        result->controls[k][c] = held[k][c] < 0 ? box_.min[c] : box_.max[c];
        fixed.push_back(c);
      }
      if (static_cast<int>(fixed.size()) == kControls) {
        transcription.problem.SetParameterBlockConstant(result->controls[k].data());
      } else if (!fixed.empty()) {
        transcription.problem.SetManifold(result->controls[k].data(),
                                          new ceres::SubsetManifold(kControls, fixed));
      }
    }
    result->converged = false;
    if (!RunMultiplierRounds(x_r, h, options, &transcription, rounds, result)) return false;
    // ∂J/∂u of every held control (interval k's block holds u_k alone).
    std::vector<std::array<double, kControls>> gradient(n_int);
    double largest = 0.0;
    for (int k = 0; k < n_int; ++k) {
      gradient[k].fill(0.0);
      bool any_held = false;
      for (int c = 0; c < kControls; ++c) any_held = any_held || held[k][c] != 0;
      if (!any_held) continue;
      const ceres::CostFunction& block = *transcription.cost_functions[k];
      std::vector<double> r(block.num_residuals()), jac(block.num_residuals() * kControls);
      const double* params[] = {result->states[k].data(), result->controls[k].data(),
                                result->states[k + 1].data()};
      double* jacobians[] = {nullptr, jac.data(), nullptr};
      block.Evaluate(params, r.data(), jacobians);
      for (int c = 0; c < kControls; ++c) {
        for (std::size_t row = 0; row < r.size(); ++row) gradient[k][c] += jac[row * kControls + c] * r[row];
        if (held[k][c] != 0) largest = std::max(largest, std::abs(gradient[k][c]));
      }
    }
    bool changed = false;
    for (int k = 0; k < n_int; ++k) {
      for (int c = 0; c < kControls; ++c) {
        const double u = result->controls[k][c];
        if (held[k][c] == 0) {
          if (u > box_.max[c] || u < box_.min[c]) {
            held[k][c] = u > box_.max[c] ? 1 : -1;
            changed = true;
          }
        } else if (held[k][c] * gradient[k][c] > kReleaseTolerance * largest) {
          // At u_min the optimum has ∂J/∂u >= 0 (raising u costs), at u_max <= 0; a gradient
          // that is zero to rounding (a singular arc against the bound) keeps the control held,
          // or the set would cycle.
          held[k][c] = 0;
          changed = true;
        }
      }
    }
    if (!changed) return true;
    // A set seen before: the rounds would cycle through the same sets (a singular arc against a
    // bound); stop now rather than after max_rounds full solves.
    if (std::find(seen.begin(), seen.end(), held) != seen.end()) break;
    seen.push_back(held);
  }
  // Not settled (measured: 2 of 20 samples of the comparison problem with |u| <= 20 at N = 400,
  // where a singular arc runs against the bound): no optimum to report.
  result->converged = false;
  result->active_set_settled = false;
  result->message = "the bounded controls' active set did not settle (it cycled, or took more "
                    "than " + std::to_string(max_rounds) + " rounds)";
  return false;
}

/// The method of multipliers around Levenberg–Marquardt, until the defects meet the tolerance
/// or max_outer_iterations. False, with result->message, penalty and the last iterate, when
/// Ceres fails.
template <class System, class Cost>
bool DirectTranscription<System, Cost>::RunMultiplierRounds(const Reference& x_r, double h,
                                                            ceres::Solver::Options* options,
                                                            Transcription* transcription,
                                                            MultiplierRounds* rounds,
                                                            Result* result) const {
  const TranscriptionOptions& o = options_;
  const int n_int = o.intervals;
  double& penalty = rounds->penalty;
  double previous_violation = rounds->scaled_violation;
  for (int outer = 0; outer < o.max_outer_iterations; ++outer) {
    for (int k = 0; k < n_int; ++k) {
      transcription->blocks[k]->SetMultiplier(penalty, rounds->multipliers[k]);
    }
    // Inexact inner solves: resolving the round's optimum much beyond the defects it leaves is
    // wasted, since the multiplier update moves it. Gauss–Newton converges only linearly here (it
    // drops the multipliers' curvature term λᵀ∇²Φ), so this saves most of the iterations.
    options->function_tolerance =
        std::clamp(previous_violation * previous_violation, kFinalFunctionTolerance, 1e-6);
    ceres::Solver::Summary summary;
    ceres::Solve(*options, &transcription->problem, &summary);
    // Levenberg–Marquardt restarts from the default radius at every Solve(); the next round starts
    // next to this round's solution, so continue with the radius it ended with.
    if (!summary.iterations.empty()) {
      options->initial_trust_region_radius =
          std::clamp(summary.iterations.back().trust_region_radius, 1e4, 1e12);
    }
    ++result->outer_iterations;
    result->iterations += std::max(0, summary.num_successful_steps) +
                          std::max(0, summary.num_unsuccessful_steps);
    rounds->ceres_message = summary.message;
    if (summary.termination_type == ceres::FAILURE ||
        summary.termination_type == ceres::USER_FAILURE) {
      result->message = "Ceres failed: " + summary.message;
      result->penalty = penalty;
      return false;
    }
    rounds->inner_converged = summary.termination_type == ceres::CONVERGENCE;
    rounds->costate_0 = CostateAtStart(*transcription->cost_functions[0], *result);

    const std::vector<State> defects =
        MeasureDefects(*result, h, x_r, &rounds->violation, &rounds->scaled_violation);
    for (int k = 0; k < n_int; ++k) {
      for (int i = 0; i < kStates; ++i) rounds->multipliers[k][i] += penalty * defects[k][i];
    }
    if (o.verbose) {
      std::printf("outer %d: penalty %.1e, max defect %.3e (scaled %.3e), %s\n", outer, penalty,
                  rounds->violation, rounds->scaled_violation, summary.BriefReport().c_str());
    }
    if (rounds->scaled_violation <= o.constraint_tolerance && rounds->inner_converged &&
        options->function_tolerance <= kFinalFunctionTolerance) {
      result->converged = true;
      break;
    }
    // A stalled round also raises ρ: near round-off the objective's decrease is too small for
    // Ceres to see, and a larger ρ makes the remaining defect visible again.
    if (rounds->scaled_violation > kMinDefectReduction * previous_violation) {
      penalty = std::min(10.0 * penalty, o.max_penalty);
    }
    previous_violation = rounds->scaled_violation;
  }
  return true;
}

/// After the rounds: the final penalty, the constraint violation with the terminal reference,
/// the co-states from the multipliers, the costs (discrete, and re-simulated finely from x_o),
/// the simulation error and the message.
template <class System, class Cost>
void DirectTranscription<System, Cost>::Summarize(const State& x_o, const Reference& x_r,
                                                  double h, const MultiplierRounds& rounds,
                                                  Result* result) const {
  const TranscriptionOptions& o = options_;
  const int n_int = o.intervals;
  const std::vector<State>& x = result->states;
  result->penalty = rounds.penalty;

  // Terminal reference (held by the manifold, so exact unless the guess was overwritten).
  double violation = rounds.violation;
  for (int j = 0; j < kReferenced; ++j) {
    violation = std::max(violation, std::abs(x[n_int][cost_.referenced[j]] - x_r[j]));
  }
  result->constraint_violation = violation;

  result->costates.assign(n_int + 1, State{});
  result->costates[0] = rounds.costate_0;
  for (int k = 0; k < n_int; ++k) {
    for (int i = 0; i < kStates; ++i) result->costates[k + 1][i] = -rounds.multipliers[k][i];
  }

  EvaluateCosts(x_o, x_r, h, result);

  char summary_line[200];
  std::snprintf(summary_line, sizeof summary_line,
                "%s: max defect %.2e (%.2e relative, tolerance %.1e) after %d Ceres solves, "
                "%d iterations, penalty %.1e",
                result->converged ? "converged" : "did not converge", violation,
                rounds.scaled_violation, o.constraint_tolerance, result->outer_iterations,
                result->iterations, rounds.penalty);
  result->message = summary_line;
  if (!result->converged) {
    result->message += rounds.inner_converged ? "; the defects did not reach the tolerance"
                                              : "; last Ceres solve: " + rounds.ceres_message;
  }
}

/// The costs of a solution under this problem's L: discrete, and re-simulated finely from x_o
/// (with the simulation error).
template <class System, class Cost>
void DirectTranscription<System, Cost>::EvaluateCosts(const State& x_o, const Reference& x_r,
                                                      double h, Result* result) const {
  const TranscriptionOptions& o = options_;
  const std::vector<State>& x = result->states;
  const std::vector<Control>& u = result->controls;
  double transcription_cost = 0.0, cost = 0.0, simulation_error = 0.0;
  State simulated = x_o;
  for (int k = 0; k < o.intervals; ++k) {
    double interval_cost = 0.0;
    Propagate(result->times[k], h, o.substeps, x[k], u[k], x_r, &interval_cost);
    transcription_cost += interval_cost;
    simulated = Propagate(result->times[k], h, o.evaluation_substeps, simulated, u[k], x_r,
                          &interval_cost);
    cost += interval_cost;
    // Node N holds x_r in its referenced components, so the plant's miss of x_r counts too.
    simulation_error = std::max(simulation_error, internal::MaxAbsDifference(simulated, x[k + 1]));
  }
  result->transcription_cost = transcription_cost;
  result->cost = cost;
  result->simulation_error = simulation_error;
}

template <int N, int M>
TranscriptionGuess<N, M> ShiftedGuess(const TranscriptionResult<N, M>& previous, double shift,
                                      int intervals) {
  TranscriptionGuess<N, M> guess;
  const std::size_t nodes = previous.times.size();
  if (nodes < 2 || previous.states.size() != nodes || previous.controls.size() + 1 != nodes ||
      !(previous.costates.empty() || previous.costates.size() == nodes) || intervals < 1 ||
      !std::isfinite(shift)) {
    return guess;  // empty: Solve reports the size mismatch
  }
  const double horizon = previous.times.back();
  const double h = horizon / intervals;
  guess.penalty = previous.penalty;
  guess.regularisation = previous.regularisation;
  guess.states.resize(intervals + 1);
  if (!previous.costates.empty()) guess.costates.resize(intervals + 1);
  for (int k = 0; k <= intervals; ++k) {
    const double t = horizon * k / intervals + shift;
    guess.states[k] = InterpolateNodes(previous.times, previous.states, t);
    if (!previous.costates.empty()) {
      guess.costates[k] = InterpolateNodes(previous.times, previous.costates, t);
    }
  }
  guess.controls.resize(intervals);
  for (int k = 0; k < intervals; ++k) {
    const double t = (k + 0.5) * h + shift;
    const auto upper = std::upper_bound(previous.times.begin(), previous.times.end(), t);
    const std::ptrdiff_t j = std::clamp<std::ptrdiff_t>(
        (upper - previous.times.begin()) - 1, 0,
        static_cast<std::ptrdiff_t>(previous.controls.size()) - 1);
    guess.controls[k] = previous.controls[static_cast<std::size_t>(j)];
  }
  return guess;
}

}  // namespace hion::ocp

#endif  // HION_OCP_DIRECT_TRANSCRIPTION_H_
