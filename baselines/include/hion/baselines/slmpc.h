// Hion baselines — successive-linearisation MPC (SLMPC; Zhakatayev, Rakhim, Adiyatov, Baimyshev
// and Varol 2017, "Successive linearization based model predictive control of variable
// stiffness actuated robots", IEEE AIM), the paper's Table 1 baseline.
//
// Problem. At a sample x_o at time t_o, with reference x_r, P moves of length Δ (horizon
// T = P Δ; 5 × 0.5 s = 2.5 s by default) held constant, t̂ = t − t_o, t̂_k = k Δ:
//
//   minimise    J = ∫_0^T L(t̂, x(t̂), x_r, u(t̂)) dt̂       (continuous time, not at the nodes)
//   subject to  x' = f(t̂, x, u),  u(t̂) = u_k on [t̂_k, t̂_{k+1}),  x(0) = x_o,
//               x[referenced[j]](T) = x_r[j]                  (the same terminal condition as Hion)
//
// with f replaced, on each move, by its linearisation about a nominal trajectory (x̄, ū):
//
//   x' ≈ A_k x + B_k u + c_k,   A_k = ∂f/∂x, B_k = ∂f/∂u at (t̄_k, x̄_k, ū_k),
//                               c_k = f(t̄_k, x̄_k, ū_k) − A_k x̄_k − B_k ū_k,
//
// the Jacobians by ceres::Jet through System::Dynamics. The linearisation point is the start of
// the move (x̄_k = x̄(t̂_k), as in Zhakatayev et al.: the current state for move 0, the prediction
// for the others) or, optionally, its middle (SlmpcOptions::linearisation_point). L is modelled
// by the Gauss–Newton quadratic of its least-squares terms (train::LagrangianResiduals,
// L = Σ ℓ_i², ℓ_i linearised by Jets), exact for QuadraticCost: with z = [x; u; 1],
//
//   L ≈ zᵀ Q_k z,   Q_k = Σ_i C_iᵀ C_i,   C_i = [∂ℓ_i/∂x, ∂ℓ_i/∂u, ℓ̄_i − ∂ℓ_i/∂x x̄_k − ∂ℓ_i/∂u ū_k].
//
// Exact zero-order-hold discretisation (no further approximation of the affine model). With u
// and 1 constant over a move, z' = F_k z, F_k = [[A_k, B_k, c_k], [0, 0, 0]], so
//
//   e^{F_k Δ} = [[Φ_k, Γ_k, γ_k], [0, I, 0]],   x_{k+1} = Φ_k x_k + Γ_k u_k + γ_k,
//
// and the running cost of the move is exactly (Van Loan 1978)
//
//   ∫_0^Δ z(s)ᵀ Q_k z(s) ds = z_kᵀ W_k z_k,   W_k = ∫_0^Δ e^{F_kᵀ s} Q_k e^{F_k s} ds = E₂₂ᵀ E₁₂,
//   [[E₁₁, E₁₂], [0, E₂₂]] = exp([[−F_kᵀ, Q_k], [0, F_k]] Δ).
//
// Why the matrix exponential (Eigen's unsupported MatrixFunctions, scaling and squaring with
// Padé) rather than RK4 of the sensitivity equations: the affine model is time-invariant on each
// move, so the exponential is exact to round-off in one small (2(n+m+1))² evaluation that also
// yields the exact integrated cost; a fine RK4 would only approximate the same numbers, slower.
//
// QP. Condensing x_k = S_k U + s_k (U = [u_0; …; u_{P−1}], S_0 = 0, s_0 = x_o) gives
// J = Uᵀ H U + 2 gᵀ U + const and the terminal constraint D S_P U = x_r − D s_P (D picks the
// referenced states); its KKT system
//
//   [[2H, (D S_P)ᵀ], [D S_P, 0]] [U; ν] = [−2g; x_r − D s_P]
//
// is solved densely (Eigen::FullPivLU; (P m + R)² = 6² here). A rank-deficient KKT matrix or a
// non-finite or inaccurate solution is a failed QP. With control bounds (a ControlBox) the QP
// has u_min <= u_k <= u_max too and is solved by a dual active set (SolveBoxedQp, Goldfarb and
// Idnani): from the unbounded minimum, bounds are added one at a time until every move is in the
// box; a box that cannot meet the terminal condition is a failed QP.
//
// Successive linearisation. The first nominal trajectory is the previous plan's moves shifted by
// the elapsed time (held past its end; zero at the first sample), simulated on the non-linear
// model from the current state x_o. After each QP the nominal becomes the new moves simulated on
// the non-linear model (RK4, `simulation_steps` per move), and the plant is linearised again:
// up to `iterations` QPs, stopping when max|U^(i) − U^(i−1)| <= iteration_tolerance (1 + max|U^(i)|).
// A fixed point is a plan whose linearisations are taken on its own non-linear prediction; the
// terminal condition then holds for the linearised model, and the non-linear prediction's miss
// (SolveRecord::constraint_violation) is the method's linearisation error. iterations = 1 is
// the one-linearisation-per-sample SLMPC. Convergence measured on the comparison scenario: see
// SlmpcOptions::iterations. (A fixed point need not be unique in general; the iteration starts
// from the shifted previous plan.)
//
// Playback (move k over [t_o + kΔ, t_o + (k+1)Δ)), reference changes between samples (re-solve
// from the predicted state), the end of the horizon (re-solve from the predicted end state) and
// failures (if the first QP fails, keep the previous plan, flagged kStatusFallback; if a later
// one fails, keep the last successful iterate, recorded as not converged) are the shared loop of
// hion/baselines/receding_baseline.h. The predicted state is the non-linear model's.
//
// Host-side (Eigen dynamic matrices for the QP, std::vector). No exceptions in the control path.
#ifndef HION_BASELINES_SLMPC_H_
#define HION_BASELINES_SLMPC_H_

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>
#include <ceres/jet.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "hion/baselines/receding_baseline.h"
#include "hion/control_box.h"
#include "hion/scalar.h"
#include "hion/system.h"
#include "hion/ocp/direct_transcription.h"  // train::LagrangianResiduals, RK4

namespace hion::baselines {

/// Where each move's linearisation is taken.
enum class LinearisationPoint {
  kIntervalStart,   ///< x̄(t̂_k), ū_k: the current state for move 0 (Zhakatayev et al.)
  kIntervalMidpoint ///< x̄(t̂_k + Δ/2), ū_k: second-order accurate over the move
};

/// At most this many moves P = round(T / Δ): each linearisation factors a dense P·M × P·M
/// matrix (O(P³); 1000 moves take about a second). More make the controller invalid.
inline constexpr int kSlmpcMaxMoves = 1000;

/// Settings of Slmpc.
struct SlmpcOptions {
  double horizon = 2.5;        ///< T; the number of moves is P = round(T / Δ) >= 1
  double sample_period = 0.5;  ///< Δ: the length of one move, seconds
  /// Maximum linearisations (QPs) per sample, >= 1. Measured on the comparison scenario (Van
  /// der Pol, Δ = 0.5 s): once near the fixed point each linearisation shrinks the update
  /// 30–100× (from x = (1, 0): 5.4, 5.4, 5e-2, 2e-4, 7e-6, 1e-7, 2e-9), so the tolerance below
  /// is met after 1–6 linearisations (2.8 on average) at every sample; 8 is a cap with margin.
  /// iterations = 1 is the classic one-QP-per-sample SLMPC (closed-loop J 1.546 instead of
  /// 1.543 on that scenario).
  int iterations = 8;
  /// Stop iterating when max|U^(i) − U^(i−1)| <= iteration_tolerance (1 + max|U^(i)|).
  double iteration_tolerance = 1e-6;
  /// RK4 steps per move for the non-linear prediction (the nominal trajectory, the predicted
  /// state, the predicted cost): Δ / 500 = 1 ms by default.
  int simulation_steps = 500;
  LinearisationPoint linearisation_point = LinearisationPoint::kIntervalStart;
};

/// The plant and the Lagrangian modelled about a point, in z = [x; u; 1] (size n + m + 1):
///   x' ≈ A x + B u + c,    L ≈ zᵀ Q z.
template <int N, int M>
struct AffineModel {
  static constexpr int kAugmented = N + M + 1;
  Eigen::Matrix<double, N, N> A;
  Eigen::Matrix<double, N, M> B;
  Eigen::Matrix<double, N, 1> c;
  Eigen::Matrix<double, kAugmented, kAugmented> Q;
};

/// The exact zero-order-hold discretisation of an AffineModel over one move of length Δ:
///   x(Δ) = Φ x(0) + Γ u + γ = Transition() z(0),   ∫_0^Δ L dt = z(0)ᵀ W z(0).
template <int N, int M>
struct ZeroOrderHoldModel {
  static constexpr int kAugmented = N + M + 1;
  Eigen::Matrix<double, N, N> Phi;
  Eigen::Matrix<double, N, M> Gamma;
  Eigen::Matrix<double, N, 1> gamma;
  Eigen::Matrix<double, kAugmented, kAugmented> W;

  /// [Φ Γ γ]: x(Δ) as a linear map of z(0) = [x(0); u; 1].
  Eigen::Matrix<double, N, kAugmented> Transition() const {
    Eigen::Matrix<double, N, kAugmented> G;
    G << Phi, Gamma, gamma;
    return G;
  }
};

/// Linearises f and the terms of L (train::LagrangianResiduals<Cost>) about (t, x̄, ū) by
/// ceres::Jet (see the file comment for the formulas).
template <class System, class Cost>
AffineModel<System::kStates, System::kControls> Linearise(
    const System& model, const ocp::LagrangianResiduals<Cost>& terms, double t,
    const StateVector<double, System::kStates>& x, const ControlVector<double, System::kControls>& u,
    const ReferenceVector<double, Cost::kReferenced>& x_r) {
  constexpr int N = System::kStates, M = System::kControls, R = Cost::kReferenced;
  using Jet = ceres::Jet<double, N + M>;
  StateVector<Jet, N> xj;
  ControlVector<Jet, M> uj;
  ReferenceVector<Jet, R> rj;
  for (int i = 0; i < N; ++i) xj[i] = Jet(x[i], i);
  for (int c = 0; c < M; ++c) uj[c] = Jet(u[c], N + c);
  for (int j = 0; j < R; ++j) rj[j] = Jet(x_r[j]);
  const Jet tj(t);

  AffineModel<N, M> out;
  const StateVector<Jet, N> f = model.Dynamics(tj, xj, uj);
  for (int i = 0; i < N; ++i) {
    out.A.row(i) = f[i].v.template head<N>().transpose();
    out.B.row(i) = f[i].v.template tail<M>().transpose();
    out.c(i) = f[i].a;
  }
  Eigen::Map<const Eigen::Matrix<double, N, 1>> xv(x.data());
  Eigen::Map<const Eigen::Matrix<double, M, 1>> uv(u.data());
  out.c -= out.A * xv + out.B * uv;

  std::vector<Jet> l(static_cast<std::size_t>(terms.size()));
  terms(tj, xj, rj, uj, l.data());
  out.Q.setZero();
  for (const Jet& term : l) {
    Eigen::Matrix<double, N + M + 1, 1> row;
    row.template head<N + M>() = term.v;
    row(N + M) = term.a - term.v.template head<N>().dot(xv) - term.v.template tail<M>().dot(uv);
    out.Q += row * row.transpose();
  }
  return out;
}

/// The exact zero-order-hold discretisation over `dt` (matrix exponential and Van Loan's block
/// exponential; see the file comment).
template <int N, int M>
ZeroOrderHoldModel<N, M> DiscretiseZeroOrderHold(const AffineModel<N, M>& m, double dt) {
  constexpr int Z = N + M + 1;
  Eigen::Matrix<double, Z, Z> F = Eigen::Matrix<double, Z, Z>::Zero();
  F.template block<N, N>(0, 0) = m.A;
  F.template block<N, M>(0, N) = m.B;
  F.template block<N, 1>(0, N + M) = m.c;
  Eigen::Matrix<double, 2 * Z, 2 * Z> van_loan = Eigen::Matrix<double, 2 * Z, 2 * Z>::Zero();
  van_loan.template block<Z, Z>(0, 0) = -F.transpose();
  van_loan.template block<Z, Z>(0, Z) = m.Q;
  van_loan.template block<Z, Z>(Z, Z) = F;
  const Eigen::Matrix<double, 2 * Z, 2 * Z> E = (van_loan * dt).exp();
  const Eigen::Matrix<double, Z, Z> transition = E.template block<Z, Z>(Z, Z);  // e^{F dt}
  ZeroOrderHoldModel<N, M> out;
  out.Phi = transition.template block<N, N>(0, 0);
  out.Gamma = transition.template block<N, M>(0, N);
  out.gamma = transition.template block<N, 1>(0, N + M);
  const Eigen::Matrix<double, Z, Z> W = transition.transpose() * E.template block<Z, Z>(0, Z);
  out.W = 0.5 * (W + W.transpose());
  return out;
}

/// Minimises ½ uᵀ K u + qᵀ u subject to C u = d and lo <= u <= hi (±infinity for no bound),
/// for K positive definite, by Goldfarb and Idnani's dual active-set method (Math. Programming
/// 27, 1983): from the equality-constrained minimum, the most violated bound is added, stepping
/// along the primal–dual direction and dropping any held bound whose multiplier reaches zero on
/// the way, until no bound is violated. Every iterate is dual feasible, so it needs no feasible
/// start and ends, in finitely many steps, at the minimum or at a proof that there is no
/// feasible point. Dense, each step one KKT solve (Eigen::FullPivLU): for the small QPs of Slmpc.
/// On true `*u` is the minimum, entries on their bounds set exactly; false if the constraints
/// cannot all hold or a KKT system is singular.
inline bool SolveBoxedQp(const Eigen::MatrixXd& K, const Eigen::VectorXd& q, const Eigen::MatrixXd& C,
                         const Eigen::VectorXd& d, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                         Eigen::VectorXd* u) {
  using Eigen::MatrixXd;
  using Eigen::VectorXd;
  const int n = static_cast<int>(q.size()), r = static_cast<int>(d.size());
  const auto accurate = [](const MatrixXd& m, const VectorXd& x, const VectorXd& b) {
    return x.allFinite() && (m * x - b).norm() <= 1e-8 * (1.0 + b.norm() + m.norm() * x.norm());
  };
  // The equality-constrained minimum: K x + q + Cᵀ ν = 0, C x = d.
  MatrixXd kkt = MatrixXd::Zero(n + r, n + r);
  kkt.topLeftCorner(n, n) = K;
  kkt.topRightCorner(n, r) = C.transpose();
  kkt.bottomLeftCorner(r, n) = C;
  VectorXd rhs(n + r);
  rhs.head(n) = -q;
  rhs.tail(r) = d;
  const Eigen::FullPivLU<MatrixXd> lu(kkt);
  if (lu.rank() < n + r) return false;
  const VectorXd first = lu.solve(rhs);
  if (!accurate(kkt, first, rhs)) return false;
  VectorXd x = first.head(n);

  // The working set as constraints aᵀ x >= b (a bound) or aᵀ x = b (an equality, never
  // dropped), with multipliers λ: K x + q = Σ λ_i a_i, λ >= 0 on bounds.
  struct Held {
    int entry;   // -1 for an equality row; else the entry held at a bound
    double sign;  // +1: x(entry) >= lo, -1: −x(entry) >= −hi
    double lambda;
  };
  std::vector<Held> held;
  for (int j = 0; j < r; ++j) held.push_back({-1, 1.0, -first(n + j)});
  const auto normal = [&](const Held& h, int index) {
    VectorXd a = VectorXd::Zero(n);
    if (h.entry < 0) a = C.row(index).transpose();
    else a(h.entry) = h.sign;
    return a;
  };
  const int max_steps = 20 * (n + r) + 100;
  for (int step = 0; step < max_steps;) {
    // The most violated bound (none: x is the minimum).
    int entry = -1;
    double sign = 0.0, worst = 0.0;
    for (int i = 0; i < n; ++i) {
      const double below = lo(i) - x(i), above = x(i) - hi(i);
      const double tolerance = 1e-12 * (1.0 + std::abs(x(i)));
      if (below > tolerance && below > worst) { entry = i; sign = 1.0; worst = below; }
      if (above > tolerance && above > worst) { entry = i; sign = -1.0; worst = above; }
    }
    if (entry < 0) {
      for (const Held& h : held)
        if (h.entry >= 0) x(h.entry) = h.sign > 0 ? lo(h.entry) : hi(h.entry);
      *u = x;
      return true;
    }
    const double bound = sign > 0 ? lo(entry) : -hi(entry);
    VectorXd a_p = VectorXd::Zero(n);
    a_p(entry) = sign;
    double lambda_p = 0.0;
    // Raise λ_p until the bound holds, dropping held bounds whose multipliers reach zero.
    for (; step < max_steps; ++step) {
      const int a = static_cast<int>(held.size());
      MatrixXd m = MatrixXd::Zero(n + a, n + a);
      m.topLeftCorner(n, n) = K;
      for (int k = 0; k < a; ++k) {  // the equalities are held[0..r)
        const VectorXd normal_k = normal(held[k], k);
        m.block(0, n + k, n, 1) = -normal_k;
        m.block(n + k, 0, 1, n) = normal_k.transpose();
      }
      VectorXd b = VectorXd::Zero(n + a);
      b.head(n) = a_p;
      const Eigen::FullPivLU<MatrixXd> direction_lu(m);
      if (direction_lu.rank() < n + a) return false;
      const VectorXd direction = direction_lu.solve(b);  // [dx; dλ] per unit of λ_p
      if (!accurate(m, direction, b)) return false;
      const VectorXd z = direction.head(n);
      // Partial step: the first held bound whose multiplier falls to zero.
      double t_drop = std::numeric_limits<double>::infinity();
      int drop = -1;
      for (int k = 0; k < a; ++k) {
        const double rate = direction(n + k);
        if (held[k].entry >= 0 && rate < 0.0 && held[k].lambda / -rate < t_drop) {
          t_drop = held[k].lambda / -rate;
          drop = k;
        }
      }
      // Full step: the bound reached (a_p in the span of the held normals: z = 0, no step).
      const double curvature = z.dot(a_p);
      const double slack = a_p.dot(x) - bound;  // < 0
      const double t_full = curvature > 1e-14 * (1.0 + z.norm()) ? -slack / curvature
                                                                 : std::numeric_limits<double>::infinity();
      const double t = std::min(t_drop, t_full);
      if (!std::isfinite(t)) return false;  // the bound cannot hold together with the held ones
      if (std::isfinite(t_full)) x += t * z;
      for (int k = 0; k < a; ++k) held[k].lambda += t * direction(n + k);
      lambda_p += t;
      if (t_full <= t_drop) {
        held.push_back({entry, sign, lambda_p});
        ++step;
        break;
      }
      held.erase(held.begin() + drop);
    }
  }
  return false;
}

/// Successive-linearisation MPC with the interface of hion::RecedingController (see the file
/// comment).
///
///   Slmpc<VanDerPol, SecondOrderCost> slmpc(VanDerPol{}, TrackingAndSpeedCost(), {});
///   slmpc.SetReference({0.0}, 0.0);
///   slmpc.Observe({1.0, 0.0}, 0.0);
///   slmpc.Command(t, &u);            // solves at the first call after an observation
template <class System, class Cost>
class Slmpc : public internal::RecedingBaseline<Slmpc<System, Cost>, System::kStates,
                                                System::kControls, Cost::kReferenced> {
  using Base = internal::RecedingBaseline<Slmpc<System, Cost>, System::kStates,
                                          System::kControls, Cost::kReferenced>;
  friend Base;
  static constexpr int N = System::kStates, M = System::kControls, R = Cost::kReferenced;
  static_assert(Cost::kStates == N && Cost::kControls == M,
                "the cost's sizes must match the system's");

 public:
  using typename Base::Control;
  using typename Base::Plan;
  using typename Base::Reference;
  using typename Base::State;

  /// `box`: bounds on the moves (default none); each QP then has them as constraints.
  Slmpc(const System& model, const Cost& cost, const SlmpcOptions& options,
        const ControlBox<System::kControls>& box = {})
      : model_(model), cost_(cost), terms_(cost), options_(options), box_(box) {
    const double ratio = options.horizon / options.sample_period;
    // Range-checked before the conversion: an absurd ratio makes the controller invalid.
    moves_ = ratio >= 0.5 && ratio < kSlmpcMaxMoves + 0.5 ? static_cast<int>(std::lround(ratio)) : 0;
    valid_ = moves_ >= 1 && options.sample_period > 0.0 && options.iterations >= 1 &&
             options.simulation_steps >= 2 && options.iteration_tolerance >= 0.0 &&
             terms_.Valid(nullptr);
  }

  const SlmpcOptions& options() const { return options_; }
  const System& model() const { return model_; }
  /// P: moves per horizon (the horizon is P Δ).
  int moves() const { return moves_; }
  /// False when the options or the cost are invalid: every solve then fails (zero command,
  /// flagged kStatusNoPlan | kStatusFallback).
  bool valid() const { return valid_; }
  /// max|U^(i) − U^(i−1)| of each linearisation of the last solve (its convergence history).
  const std::vector<double>& last_updates() const { return updates_; }

 private:
  using Vector = Eigen::VectorXd;
  using Matrix = Eigen::MatrixXd;

  /// The non-linear model from x_o under the moves: node states (P + 1), the state in the
  /// middle of each move (P), and J of the trajectory (RK4 quadrature of L).
  struct Trajectory {
    std::vector<State> nodes, middles;
    double cost = 0.0;
  };

  Trajectory Simulate(const State& x_o, const Reference& x_r, const std::vector<Control>& u) const {
    const double dt = options_.sample_period;
    const int half_steps = (options_.simulation_steps + 1) / 2;
    Trajectory out;
    out.nodes.reserve(moves_ + 1);
    out.middles.reserve(moves_);
    out.nodes.push_back(x_o);
    State x = x_o;
    for (int k = 0; k < moves_; ++k) {
      const auto stage = [&](double weight, double t, const State& y) {
        out.cost += weight * cost_(t, y, x_r, u[k]);
      };
      x = ocp::IntegrateInterval(model_, k * dt, dt / 2, half_steps, x, u[k], stage);
      out.middles.push_back(x);
      x = ocp::IntegrateInterval(model_, (k + 0.5) * dt, dt / 2, half_steps, x, u[k],
                                             stage);
      out.nodes.push_back(x);
    }
    return out;
  }

  /// One QP about the nominal (trajectory, moves); false if it is singular or not finite.
  bool SolveQp(const State& x_o, const Reference& x_r, const Trajectory& nominal,
               const std::vector<Control>& nominal_u, std::vector<Control>* u) const {
    constexpr int Z = N + M + 1;
    const int P = moves_, U = P * M;
    const double dt = options_.sample_period;
    const bool middle = options_.linearisation_point == LinearisationPoint::kIntervalMidpoint;
    Matrix S = Matrix::Zero(N, U);  // x_k = S U + s
    Vector s = Eigen::Map<const Eigen::Matrix<double, N, 1>>(x_o.data());
    Matrix H = Matrix::Zero(U, U);
    Vector g = Vector::Zero(U);
    for (int k = 0; k < P; ++k) {
      const double t_lin = middle ? (k + 0.5) * dt : k * dt;
      const State& x_lin = middle ? nominal.middles[k] : nominal.nodes[k];
      const AffineModel<N, M> affine = Linearise(model_, terms_, t_lin, x_lin, nominal_u[k], x_r);
      // Non-finite entries would make the exponential's scaling and squaring meaningless.
      if (!affine.A.allFinite() || !affine.B.allFinite() || !affine.c.allFinite() ||
          !affine.Q.allFinite()) {
        return false;
      }
      const auto zoh = DiscretiseZeroOrderHold(affine, dt);
      if (!zoh.Transition().allFinite() || !zoh.W.allFinite()) return false;
      Matrix Zk = Matrix::Zero(Z, U);  // z_k = Zk U + zeta
      Zk.topRows(N) = S;
      Zk.block(N, k * M, M, M).setIdentity();
      Vector zeta = Vector::Zero(Z);
      zeta.head(N) = s;
      zeta(Z - 1) = 1.0;
      const Matrix WZ = zoh.W * Zk;
      H += Zk.transpose() * WZ;
      g += WZ.transpose() * zeta;
      const Matrix G = zoh.Transition();
      S = G * Zk;
      s = G * zeta;
    }
    Matrix C(R, U);
    Vector d(R);
    for (int j = 0; j < R; ++j) {
      C.row(j) = S.row(cost_.referenced[j]);
      d(j) = x_r[j] - s(cost_.referenced[j]);
    }
    Vector lo(U), hi(U);
    for (int k = 0; k < P; ++k)
      for (int c = 0; c < M; ++c) {
        lo(k * M + c) = box_.min[c];
        hi(k * M + c) = box_.max[c];
      }
    // Unbounded, the active set is empty and this is the one KKT solve of the file comment.
    Vector solution;
    if (!SolveBoxedQp(H + H.transpose(), 2.0 * g, C, d, lo, hi, &solution)) return false;
    u->resize(P);
    for (int k = 0; k < P; ++k)
      for (int c = 0; c < M; ++c) (*u)[k][c] = solution(k * M + c);
    return true;
  }

  /// One sample: successive linearisation from the shifted previous plan.
  bool SolvePlan(const State& x_o, double t_o, const Reference& x_r, const Plan* previous,
                 Plan* plan, SolveRecord* record) {
    updates_.clear();
    if (!valid_) return false;
    const double dt = options_.sample_period;
    std::vector<Control> u(moves_, Control{});
    if (previous != nullptr) {
      const double elapsed = t_o - previous->start;
      for (int k = 0; k < moves_; ++k) u[k] = previous->MoveAt(std::max(0.0, elapsed + (k + 0.5) * dt));
    }
    Trajectory nominal = Simulate(x_o, x_r, u);
    if (!std::isfinite(nominal.cost)) return false;  // covers non-finite states too (L >= 0)
    bool solved = false;
    for (int i = 0; i < options_.iterations; ++i) {
      std::vector<Control> next;
      if (!SolveQp(x_o, x_r, nominal, u, &next)) break;
      double update = 0.0, size = 0.0;
      for (int k = 0; k < moves_; ++k) {
        for (int c = 0; c < M; ++c) {
          update = std::max(update, std::abs(next[k][c] - u[k][c]));
          size = std::max(size, std::abs(next[k][c]));
        }
      }
      Trajectory simulated = Simulate(x_o, x_r, next);
      if (!std::isfinite(simulated.cost)) break;
      u = std::move(next);
      nominal = std::move(simulated);
      solved = true;
      updates_.push_back(update);
      record->iterations = i + 1;
      record->last_update = update;
      if (update <= options_.iteration_tolerance * (1.0 + size)) {
        record->converged = true;
        break;
      }
    }
    if (!solved) return false;
    double miss = 0.0;
    for (int j = 0; j < R; ++j)
      miss = std::max(miss, std::abs(nominal.nodes.back()[cost_.referenced[j]] - x_r[j]));
    record->predicted_cost = nominal.cost;
    record->constraint_violation = miss;
    plan->start = t_o;
    plan->step = dt;
    plan->steps_per_interval = options_.simulation_steps;
    plan->nodes = std::move(nominal.nodes);
    plan->moves = std::move(u);
    return plan->AllFinite();
  }

  System model_;
  Cost cost_;
  ocp::LagrangianResiduals<Cost> terms_;
  SlmpcOptions options_;
  ControlBox<System::kControls> box_;
  int moves_ = 0;
  bool valid_ = false;
  std::vector<double> updates_;
};

}  // namespace hion::baselines

#endif  // HION_BASELINES_SLMPC_H_
