// Tests of the direct-transcription oracle (ocp/include/hion/ocp/direct_transcription.h)
// against closed-form optima:
//
//  * double integrator, L = u²/2 + q'² — a regular LQ problem whose PMP solution is derived
//    below and checked on its own (ODEs, boundary conditions, envelope theorem, minimality);
//  * Van der Pol, three singular costs — the calculus-of-variations limits of docs/method.md §3,
//    approached as the control grid is refined;
//
// plus input validation, non-convergence reporting, warm starts and determinism.
#include "hion/ocp/direct_transcription.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "hion/control_box.h"
#include "hion/cost.h"
#include "hion/systems/damped_pendulum.h"
#include "hion/systems/double_integrator.h"
#include "hion/systems/van_der_pol.h"
#include "saturated_optimum.h"

namespace hion::ocp {
namespace {

using State = StateVector<double, 2>;
using Result = TranscriptionResult<2, 1>;

template <class System>
Result SolveWith(const System& system, const SecondOrderCost& cost, int intervals,
                 const State& x_o, double x_r, double horizon) {
  TranscriptionOptions options;
  options.intervals = intervals;
  return DirectTranscription<System, SecondOrderCost>(system, cost, options)
      .Solve(x_o, {x_r}, horizon);
}

/// Composite Simpson rule with `panels` (even) panels.
template <class F>
double Simpson(F&& f, double a, double b, int panels) {
  const double h = (b - a) / panels;
  double sum = f(a) + f(b);
  for (int i = 1; i < panels; ++i) sum += (i % 2 == 1 ? 4.0 : 2.0) * f(a + i * h);
  return sum * h / 3.0;
}

// ---------------------------------------------------------------------------------------------
// Double integrator q'' = u with L = u²/2 + q'², q(0) = q0, q'(0) = v0, q(T) = x_r, q'(T) free.
//
// PMP with H = u²/2 + v² + λ0 v + λ1 u: ∂H/∂u = 0 gives u = −λ1; λ0' = −∂H/∂q = 0, so λ0 = c;
// λ1' = −∂H/∂v = −(2v + c), and λ1(T) = 0 because v(T) is free. Then v' = u = −λ1 and
// v'' = −λ1' = 2v + c, so with w = √2 and u(T) = v'(T) = 0:
//   v(t) = −c/2 + α cosh(w(T − t)),   u(t) = −α w sinh(w(T − t)),   λ1(t) = α w sinh(w(T − t)),
//   q(t) = q0 − c t/2 + (α/w)(sinh(wT) − sinh(w(T − t))).
// v(0) = v0 and q(T) = x_r fix α = (D − T v0)/(sinh(wT)/w − T cosh(wT)), D = x_r − q0, and
// c = 2(α cosh(wT) − v0). With u²/2 + v² = α² cosh(2ws) − cα cosh(ws) + c²/4, s = T − t (w² = 2):
//   J* = α² sinh(2wT)/(2w) − cα sinh(wT)/w + c² T/4.
struct DoubleIntegratorOptimum {
  DoubleIntegratorOptimum(double q0_in, double v0_in, double x_r_in, double horizon)
      : q0(q0_in), v0(v0_in), x_r(x_r_in), T(horizon) {
    alpha = (x_r - q0 - T * v0) / (std::sinh(w * T) / w - T * std::cosh(w * T));
    c = 2.0 * (alpha * std::cosh(w * T) - v0);
  }
  double q(double t) const {
    return q0 - c * t / 2.0 + alpha / w * (std::sinh(w * T) - std::sinh(w * (T - t)));
  }
  double v(double t) const { return -c / 2.0 + alpha * std::cosh(w * (T - t)); }
  double u(double t) const { return -alpha * w * std::sinh(w * (T - t)); }
  double costate0() const { return c; }
  double costate1(double t) const { return alpha * w * std::sinh(w * (T - t)); }
  double cost() const {
    return alpha * alpha * std::sinh(2.0 * w * T) / (2.0 * w) -
           c * alpha * std::sinh(w * T) / w + c * c * T / 4.0;
  }

  double q0, v0, x_r, T;
  double w = std::sqrt(2.0);
  double alpha, c;
};

constexpr double kQ0 = 1.5, kV0 = -0.5, kReference = -1.0, kHorizon = 2.5;

// The closed form, checked without the solver: it satisfies the state and co-state ODEs and all
// boundary conditions, J* is its integrated cost, λ(0) = ∂J*/∂x_o (envelope theorem), and
// feasible perturbations raise J at second order only.
TEST(DoubleIntegratorOptimum, SatisfiesPontryaginAndIsMinimal) {
  const DoubleIntegratorOptimum opt(kQ0, kV0, kReference, kHorizon);
  const double fd = 1e-5;
  for (double t = 0.1; t < kHorizon; t += 0.3) {
    const auto d = [&](auto f) { return (f(t + fd) - f(t - fd)) / (2.0 * fd); };
    EXPECT_NEAR(d([&](double s) { return opt.q(s); }), opt.v(t), 1e-8);
    EXPECT_NEAR(d([&](double s) { return opt.v(s); }), opt.u(t), 1e-8);
    EXPECT_NEAR(d([&](double s) { return opt.costate1(s); }),
                -(2.0 * opt.v(t) + opt.costate0()), 1e-8);
    EXPECT_NEAR(opt.u(t) + opt.costate1(t), 0.0, 1e-15);  // ∂H/∂u = 0
  }
  EXPECT_NEAR(opt.q(0.0), kQ0, 1e-15);
  EXPECT_NEAR(opt.v(0.0), kV0, 1e-15);
  EXPECT_NEAR(opt.q(kHorizon), kReference, 1e-14);
  EXPECT_NEAR(opt.costate1(kHorizon), 0.0, 1e-15);

  const double integrated = Simpson(
      [&](double t) { return 0.5 * opt.u(t) * opt.u(t) + opt.v(t) * opt.v(t); }, 0.0, kHorizon,
      20000);
  EXPECT_NEAR(opt.cost(), integrated, 1e-12 * integrated);

  const double dq = 1e-6;
  EXPECT_NEAR((DoubleIntegratorOptimum(kQ0 + dq, kV0, kReference, kHorizon).cost() -
               DoubleIntegratorOptimum(kQ0 - dq, kV0, kReference, kHorizon).cost()) / (2 * dq),
              opt.costate0(), 1e-7);
  EXPECT_NEAR((DoubleIntegratorOptimum(kQ0, kV0 + dq, kReference, kHorizon).cost() -
               DoubleIntegratorOptimum(kQ0, kV0 - dq, kReference, kHorizon).cost()) / (2 * dq),
              opt.costate1(0.0), 1e-7);

  // δq = ε t² (T − t) keeps q(0), q'(0) and q(T): the cost is stationary and grows like ε².
  const auto perturbed_cost = [&](double eps) {
    return Simpson(
        [&](double t) {
          const double v = opt.v(t) + eps * (2.0 * t * kHorizon - 3.0 * t * t);
          const double u = opt.u(t) + eps * (2.0 * kHorizon - 6.0 * t);
          return 0.5 * u * u + v * v;
        },
        0.0, kHorizon, 20000);
  };
  const double eps = 1e-2;
  EXPECT_NEAR((perturbed_cost(eps) - perturbed_cost(-eps)) / (2 * eps), 0.0, 1e-9);
  EXPECT_GT(perturbed_cost(eps) - opt.cost(), 0.0);
  EXPECT_GT(perturbed_cost(-eps) - opt.cost(), 0.0);
}

// The discrete optimum approaches J* from above like 1/N²: the problem is regular, so restricting
// a smooth u to a zero-order hold (error O(h)) costs O(h²). RK4 is exact for the double
// integrator under constant u, so the gap is the control parameterisation alone. States at the
// nodes and the co-state estimates (multipliers) converge too.
TEST(DirectTranscription, DoubleIntegratorMatchesClosedForm) {
  const DoubleIntegratorOptimum opt(kQ0, kV0, kReference, kHorizon);
  std::printf("double integrator, J* = %.12f\n", opt.cost());
  std::printf("   N   J_N - J*    rel. gap    max|x-x*|   max|λ-λ*|   violation   s\n");
  double previous_gap = 0.0;
  for (int n : {25, 50, 100, 200}) {
    const Result r = SolveWith(DoubleIntegrator{}, ControlAndSpeedCost(), n, {kQ0, kV0},
                               kReference, kHorizon);
    ASSERT_TRUE(r.converged) << r.message;
    double state_error = 0.0, costate_error = 0.0;
    for (int k = 0; k <= n; ++k) {
      const double t = r.times[k];
      state_error = std::max({state_error, std::abs(r.states[k][0] - opt.q(t)),
                              std::abs(r.states[k][1] - opt.v(t))});
      costate_error = std::max({costate_error, std::abs(r.costates[k][0] - opt.costate0()),
                                std::abs(r.costates[k][1] - opt.costate1(t))});
    }
    const double gap = r.cost - opt.cost();
    std::printf("%4d   %.3e   %.3e   %.3e   %.3e   %.1e   %.3f\n", n, gap, gap / opt.cost(),
                state_error, costate_error, r.constraint_violation, r.solve_seconds);
    EXPECT_GT(gap, 0.0);
    // Measured: gap N² = 0.180 for every N here (rel. gap 6.5e-2 / N²).
    EXPECT_LT(gap, 0.2 / (n * n));
    if (previous_gap > 0.0) {
      EXPECT_NEAR(previous_gap / gap, 4.0, 0.1);
    }
    previous_gap = gap;
    // Measured: state error 0.24 / N², co-state error 0.72 / N² at every N here.
    EXPECT_LT(state_error, 0.3 / (n * n));
    EXPECT_LT(costate_error, 0.9 / (n * n));
    // Only the defects (~1e-12 each, accumulated over N intervals) separate the transcription
    // from the re-simulation: RK4 is exact here.
    EXPECT_NEAR(r.transcription_cost, r.cost, 1e-9);
    EXPECT_LT(r.simulation_error, 1e-9);
  }
}

// ---------------------------------------------------------------------------------------------
// Van der Pol (μ = 1): costs without u are singular; the infimum needs a velocity jump at t = 0,
// which a zero-order hold can only approximate over its first interval, so the gap shrinks
// like 1/N (the jump happens over one interval of length t_f/N).

struct SingularCase {
  const char* name;
  SecondOrderCost cost;
  double optimum;          // the continuous infimum
  double max_relative_gap; // bound on (J_400 − J*)/J* (or on J_400 itself when J* = 0)
};

void ExpectFirstOrderConvergence(const SingularCase& c) {
  std::printf("Van der Pol, %s, J* = %.12f\n", c.name, c.optimum);
  std::printf("   N   J_N           J_N - J*    rel. gap    violation   sim. err.   iters  s\n");
  double previous_gap = 0.0;
  double relative_gap = 0.0;
  for (int n : {50, 100, 200, 400}) {
    const Result r = SolveWith(VanDerPol{}, c.cost, n, {kQ0, kV0}, kReference, kHorizon);
    ASSERT_TRUE(r.converged) << c.name << ", N = " << n << ": " << r.message;
    const double gap = r.cost - c.optimum;
    relative_gap = c.optimum > 0.0 ? gap / c.optimum : gap;
    std::printf("%4d   %.9f   %.3e   %.3e   %.1e   %.1e   %4d  %.3f\n", n, r.cost, gap,
                relative_gap, r.constraint_violation, r.simulation_error, r.iterations,
                r.solve_seconds);
    EXPECT_GT(gap, 0.0) << c.name << ", N = " << n;
    if (previous_gap > 0.0) {
      // Halving h at least roughly halves the gap (measured ratios 1.99–2.02).
      EXPECT_GT(previous_gap / gap, 1.8) << c.name << ", N = " << n;
    }
    previous_gap = gap;
    EXPECT_LT(r.constraint_violation, 1e-9) << c.name << ", N = " << n;
  }
  EXPECT_LT(relative_gap, c.max_relative_gap) << c.name;
}

const double kError0 = kQ0 - kReference;

// L = q'²: the straight line from q0 to x_r after the jump, J* = (x_r − q0)²/t_f.
// Measured relative gap at N = 400: 1.8e-4 (0.072/N).
TEST(DirectTranscription, VanDerPolSpeedCostApproachesStraightLine) {
  ExpectFirstOrderConvergence(
      {"L = q'^2", SpeedCost(1.0), kError0 * kError0 / kHorizon, 2.2e-4});
}

// L = (q − x_r)² + q'²/10: e'' = 10 e after the jump, J* = e0² coth(√10 t_f)/√10.
// Measured relative gap at N = 400: 5.0e-3 (2.0/N).
TEST(DirectTranscription, VanDerPolTrackingAndSpeedApproachesCatenary) {
  const double s10 = std::sqrt(10.0);
  ExpectFirstOrderConvergence({"L = (q-x_r)^2 + q'^2/10", TrackingAndSpeedCost(),
                               kError0 * kError0 / std::tanh(s10 * kHorizon) / s10, 6e-3});
}

// L = (q − x_r)²: the infimum 0 needs q to jump; J_N measured 10.3/N (0.0257 at N = 400).
TEST(DirectTranscription, VanDerPolTrackingCostApproachesZero) {
  ExpectFirstOrderConvergence({"L = (q-x_r)^2", TrackingCost(1.0), 0.0, 0.03});
}

// On the singular arc ∂H/∂u = λ1 = 0, so λ1' = −∂H/∂v = 0 gives λ0 = −∂L/∂v, i.e. λ0 = −2κ q'
// for L = κ q'² (q' = (x_r − q0)/t_f) and λ0 = −q'/5 for the tracking-and-speed cost. The
// multipliers reproduce these co-states away from the jump, and λ1(t_f) = 0 (v(t_f) free).
TEST(DirectTranscription, VanDerPolCostatesFollowTheSingularArc) {
  const int n = 200;
  const Result speed =
      SolveWith(VanDerPol{}, SpeedCost(1.0), n, {kQ0, kV0}, kReference, kHorizon);
  ASSERT_TRUE(speed.converged) << speed.message;
  const double slope = (kReference - kQ0) / kHorizon;
  double speed_error = 0.0, speed_arc = 0.0;
  for (int k = n / 10; k <= n; ++k) {
    speed_error = std::max(speed_error, std::abs(speed.costates[k][0] + 2.0 * slope));
    speed_arc = std::max(speed_arc, std::abs(speed.costates[k][1]));
  }
  const Result track = SolveWith(VanDerPol{}, TrackingAndSpeedCost(), n, {kQ0, kV0}, kReference,
                                 kHorizon);
  ASSERT_TRUE(track.converged) << track.message;
  double track_error = 0.0, track_arc = 0.0;
  for (int k = n / 10; k <= n; ++k) {
    track_error = std::max(track_error, std::abs(track.costates[k][0] + track.states[k][1] / 5.0));
    track_arc = std::max(track_arc, std::abs(track.costates[k][1]));
  }
  std::printf("N = %d, t >= t_f/10: speed cost max|λ0 + 2q'| = %.2e, max|λ1| = %.2e; "
              "tracking+speed max|λ0 + q'/5| = %.2e, max|λ1| = %.2e\n",
              n, speed_error, speed_arc, track_error, track_arc);
  // Measured at N = 200: 1.4e-3, 6.9e-10, 1.2e-4, 2.9e-9.
  EXPECT_LT(speed_error, 2e-3);
  EXPECT_LT(speed_arc, 1e-8);
  EXPECT_LT(track_error, 2e-4);
  EXPECT_LT(track_arc, 1e-8);
  EXPECT_NEAR(speed.costates[n][1], 0.0, 1e-8);
  EXPECT_NEAR(track.costates[n][1], 0.0, 1e-8);
}

// ---------------------------------------------------------------------------------------------
// A non-linear regular problem: the damped pendulum with L = u²/2 + q'². Stationarity
// ∂H/∂u = u + λ1/(m l²) = 0 must hold along the solution (u at mid-interval against the mean of
// the co-state estimates at the interval's ends), and the terminal reference exactly.
TEST(DirectTranscription, PendulumSatisfiesStationarity) {
  const DampedPendulum pendulum;
  const int n = 100;
  const Result r = SolveWith(pendulum, ControlAndSpeedCost(), n, {0.5, 0.0}, 2.0, 3.0);
  ASSERT_TRUE(r.converged) << r.message;
  const double inertia = pendulum.mass * pendulum.length * pendulum.length;
  double stationarity = 0.0, control_scale = 0.0;
  for (int k = 0; k < n; ++k) {
    const double lambda1 = 0.5 * (r.costates[k][1] + r.costates[k + 1][1]);
    stationarity = std::max(stationarity, std::abs(r.controls[k][0] + lambda1 / inertia));
    control_scale = std::max(control_scale, std::abs(r.controls[k][0]));
  }
  std::printf("pendulum, N = %d: J = %.9f, max|∂H/∂u| = %.2e (max|u| = %.2f), %d iterations\n",
              n, r.cost, stationarity, control_scale, r.iterations);
  EXPECT_LT(stationarity, 2e-3 * control_scale);  // O(h²) from the midpoint comparison
  EXPECT_EQ(r.states[n][0], 2.0);
  EXPECT_LT(r.constraint_violation, 1e-9);
}

// The turnpike: over a long horizon the optimum rests, mid-horizon, at the point of least L
// among the system's equilibria. On Van der Pol those are (q, 0) held by u = q, so with
// L = (q − x_r)² + w u² that point is q = x_r / (1 + w) (d/dq of (q − x_r)² + w q² = 0), and
// with the control term measured from the equilibrium input, w (u − x_r)², it is x_r itself:
// the offset that keeps a receding loop off its reference is gone.
TEST(DirectTranscription, EquilibriumOriginMovesTheTurnpikeOntoTheReference) {
  const double w = 0.01, x_r = 1.0, horizon = 12.0;
  const int n = 600;
  SecondOrderCost from_zero = TrackingCost(1.0);
  from_zero.control_weight = {w};
  SecondOrderCost from_equilibrium = from_zero;
  ASSERT_TRUE(from_equilibrium.control_origin.Set(VanDerPol{}, from_equilibrium.referenced));
  const Result plain = SolveWith(VanDerPol{}, from_zero, n, {0.0, 0.0}, x_r, horizon);
  const Result settled = SolveWith(VanDerPol{}, from_equilibrium, n, {0.0, 0.0}, x_r, horizon);
  ASSERT_TRUE(plain.converged) << plain.message;
  ASSERT_TRUE(settled.converged) << settled.message;
  const int mid = n / 2;
  std::printf("turnpike at t = %.1f: q = %.6f from 0 (x_r/(1+w) = %.6f), %.6f from u_eq\n",
              horizon / 2, plain.states[mid][0], x_r / (1 + w), settled.states[mid][0]);
  // The approach is a lightly damped oscillation (Van der Pol's damping vanishes at |q| = 1):
  // 12 s leave it within 3e-6 of the turnpike at mid-horizon.
  EXPECT_NEAR(plain.states[mid][0], x_r / (1 + w), 3e-5);
  EXPECT_NEAR(settled.states[mid][0], x_r, 3e-5);
  EXPECT_NEAR(settled.controls[mid][0], x_r, 3e-4);
  // From rest on the reference the optimum stays there at no cost.
  const Result at_rest = SolveWith(VanDerPol{}, from_equilibrium, 100, {x_r, 0.0}, x_r, 2.0);
  ASSERT_TRUE(at_rest.converged) << at_rest.message;
  EXPECT_LT(at_rest.cost, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// The residual form of QuadraticCost is the cost itself.
TEST(LagrangianResiduals, SumOfSquaresIsTheCost) {
  const State x{0.7, -1.3};
  const ControlVector<double, 1> u{2.1};
  const ReferenceVector<double, 1> x_r{-0.4};
  SecondOrderCost from_equilibrium = ControlAndSpeedCost();  // (u − u_eq)²/2 + q'²
  ASSERT_TRUE(from_equilibrium.control_origin.Set(DampedPendulum{}, from_equilibrium.referenced));
  for (const SecondOrderCost& cost : {ControlAndSpeedCost(), SpeedCost(3.0), TrackingCost(2.0),
                                      TrackingAndSpeedCost(), from_equilibrium}) {
    const LagrangianResiduals<SecondOrderCost> terms(cost);
    std::vector<double> r(terms.size());
    terms(0.3, x, x_r, u, r.data());
    double sum = 0.0;
    for (double v : r) sum += v * v;
    EXPECT_NEAR(sum, cost(0.3, x, x_r, u), 1e-14);
  }
  EXPECT_EQ(LagrangianResiduals<SecondOrderCost>(SpeedCost(1.0)).size(), 1);  // zeros skipped
}

// ---------------------------------------------------------------------------------------------
// Errors are reported, not thrown or crashed on.

// ---------------------------------------------------------------------------------------------
// Bounded controls: the double integrator with L = u^2/2 and |u| <= 1 from rest to 1.6 in 2 s,
// whose optimum saturates and then ramps to 0 (tests/support/saturated_optimum.h, derived by
// Pontryagin there). The unbounded optimum would open with u = 1.2.

TEST(DirectTranscription, BoundedControlsMatchTheSaturatedClosedForm) {
  const testing::SaturatedOptimum opt(0.0, 0.0, 1.6, 2.0, 1.0);
  SecondOrderCost cost;
  cost.referenced = {0};
  cost.control_weight = {0.5};
  ControlBox<1> box;
  box.min = {-1.0};
  box.max = {1.0};
  std::printf("bounded double integrator, J* = %.12f (switch at %.6f s)\n", opt.Cost(),
              opt.SwitchTime(opt.c));
  double previous_gap = 0.0;
  for (int n : {50, 100, 200}) {
    TranscriptionOptions options;
    options.intervals = n;
    const Result r = DirectTranscription<DoubleIntegrator, SecondOrderCost>({}, cost, options, box)
                         .Solve({0.0, 0.0}, {1.6}, 2.0);
    ASSERT_TRUE(r.converged) << r.message;
    double max_u = 0.0, control_error = 0.0;
    for (int k = 0; k < n; ++k) {
      max_u = std::max(max_u, std::abs(r.controls[k][0]));
      const double mid = (k + 0.5) * 2.0 / n;
      control_error = std::max(control_error, std::abs(r.controls[k][0] - opt.Q(2, mid)));
    }
    const double gap = r.cost - opt.Cost();
    std::printf("%4d   gap %.3e   max|u| %.15f   max|u - u*(mid)| %.3e\n", n, gap, max_u,
                control_error);
    EXPECT_LE(max_u, 1.0) << "the bound holds on every interval";
    EXPECT_GT(gap, -1e-9) << "no discretisation beats the continuous optimum";
    // Measured: gap N² = 0.108 at every N here (second order, as unbounded), and the control
    // within 0.005 / N of u* at the interval midpoints (the worst at the switch).
    EXPECT_LT(gap, 0.15 / (n * n));
    EXPECT_LT(control_error, 0.01 / n);
    if (previous_gap > 0.0) EXPECT_NEAR(previous_gap / gap, 4.0, 0.2);
    previous_gap = gap;
  }
  // Without the box the same problem opens above the bound and costs less.
  TranscriptionOptions options;
  options.intervals = 100;
  const Result free = DirectTranscription<DoubleIntegrator, SecondOrderCost>({}, cost, options)
                          .Solve({0.0, 0.0}, {1.6}, 2.0);
  ASSERT_TRUE(free.converged) << free.message;
  EXPECT_GT(std::abs(free.controls[0][0]), 1.1);
  EXPECT_LT(free.cost, opt.Cost());
}

// The comparison problem (Van der Pol, L = (q - x_r)^2 + q'^2/10, no control cost) with
// |u| <= 20: a singular arc runs against the bound, and from a cold start the active set of
// this sample does not settle (measured); the solver then starts from the problem with a small
// control cost. The result is feasible, no dearer than that problem's optimum (feasible for this
// one, and its cost includes the control term) and no cheaper than the unbounded optimum.
TEST(DirectTranscription, BoundedSingularProblemSettlesFromARegularisedStart) {
  SecondOrderCost cost;
  cost.referenced = {0};
  cost.state_weight = {0.0, 0.1};
  cost.error_weight = {1.0};
  ControlBox<1> box;
  box.min = {-20.0};
  box.max = {20.0};
  TranscriptionOptions options;
  options.intervals = 400;
  const State x_o{2.64, 0.67};
  const double x_r = 3.80;
  const Result r =
      DirectTranscription<VanDerPol, SecondOrderCost>({}, cost, options, box).Solve(x_o, {x_r}, 2.5);
  ASSERT_TRUE(r.converged) << r.message;
  for (const auto& u : r.controls) EXPECT_LE(std::abs(u[0]), 20.0);
  SecondOrderCost regularised = cost;
  regularised.control_weight = {1e-3};
  const Result start = DirectTranscription<VanDerPol, SecondOrderCost>({}, regularised, options, box)
                           .Solve(x_o, {x_r}, 2.5);
  const Result free = DirectTranscription<VanDerPol, SecondOrderCost>({}, cost, options)
                          .Solve(x_o, {x_r}, 2.5);
  ASSERT_TRUE(start.converged && free.converged);
  EXPECT_LE(r.cost, start.cost);
  EXPECT_GE(r.cost, free.cost);
  std::printf("bounded %.6f, regularised %.6f, unbounded %.6f\n", r.cost, start.cost, free.cost);
}

// Van der Pol from (1, 0) to 0 with L = (q − x_r)² + q'², |u| <= 4, N = 100: the problem's own
// active set does not settle even from the regularised start (measured), so the solver continues
// the control weight down and returns the regularised solution whose stated bound
// ε·t_f·max u² is below 1e-6 (1 + J). Checked: the bound as stated, the box, feasibility, and
// J between the unbounded optimum and the first (ε = 1e-3) regularised problem's optimum.
TEST(DirectTranscription, BoundedSingularProblemContinuesTheRegularisation) {
  const SecondOrderCost cost = TrackingAndSpeedCost();
  ControlBox<1> box;
  box.min = {-4.0};
  box.max = {4.0};
  TranscriptionOptions options;
  options.intervals = 100;
  const State x_o{1.0, 0.0};
  const Result r =
      DirectTranscription<VanDerPol, SecondOrderCost>({}, cost, options, box).Solve(x_o, {0.0}, 2.5);
  ASSERT_TRUE(r.converged) << r.message;
  ASSERT_GT(r.regularisation, 0.0) << "the case must need the continuation";
  EXPECT_LE(r.regularisation, 1e-7);
  EXPECT_DOUBLE_EQ(r.suboptimality_bound, r.regularisation * 2.5 * 16.0);
  EXPECT_LE(r.suboptimality_bound, 1e-6 * (1.0 + r.cost));
  EXPECT_NE(r.message.find("regularised by a control weight"), std::string::npos) << r.message;
  EXPECT_LE(r.constraint_violation, 1e-8);
  for (const auto& u : r.controls) EXPECT_LE(std::abs(u[0]), 4.0);
  SecondOrderCost regularised = cost;
  regularised.control_weight = {1e-3};
  const Result start = DirectTranscription<VanDerPol, SecondOrderCost>({}, regularised, options, box)
                           .Solve(x_o, {0.0}, 2.5);
  const Result free = DirectTranscription<VanDerPol, SecondOrderCost>({}, cost, options)
                          .Solve(x_o, {0.0}, 2.5);
  ASSERT_TRUE(start.converged && free.converged);
  EXPECT_LT(r.cost, start.cost);
  EXPECT_GT(r.cost, free.cost);
  std::printf("continued to ε = %.0e: J %.6f (within %.1e), ε = 1e-3: %.6f, unbounded %.6f\n",
              r.regularisation, r.cost, r.suboptimality_bound, start.cost, free.cost);
}

TEST(DirectTranscription, RejectsBadInput) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const DirectTranscription<VanDerPol, SecondOrderCost> solver({}, SpeedCost(1.0));
  const auto expect_invalid = [](const Result& r, const char* what) {
    EXPECT_FALSE(r.converged);
    EXPECT_NE(r.message.find("invalid input"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find(what), std::string::npos) << r.message;
  };
  expect_invalid(solver.Solve({nan, 0.0}, {0.0}, 1.0), "x_o");
  expect_invalid(solver.Solve({0.0, inf}, {0.0}, 1.0), "x_o");
  expect_invalid(solver.Solve({0.0, 0.0}, {nan}, 1.0), "x_r");
  expect_invalid(solver.Solve({0.0, 0.0}, {0.0}, 0.0), "horizon");
  expect_invalid(solver.Solve({0.0, 0.0}, {0.0}, -1.0), "horizon");
  expect_invalid(solver.Solve({0.0, 0.0}, {0.0}, nan), "horizon");

  for (int intervals : {0, -3}) {
    TranscriptionOptions options;
    options.intervals = intervals;
    expect_invalid(DirectTranscription<VanDerPol, SecondOrderCost>({}, SpeedCost(1.0), options)
                       .Solve({0.0, 0.0}, {1.0}, 1.0),
                   "intervals");
  }
  TranscriptionOptions no_substeps;
  no_substeps.substeps = 0;
  expect_invalid(DirectTranscription<VanDerPol, SecondOrderCost>({}, SpeedCost(1.0), no_substeps)
                     .Solve({0.0, 0.0}, {1.0}, 1.0),
                 "substeps");

  expect_invalid(DirectTranscription<VanDerPol, SecondOrderCost>({}, SpeedCost(-1.0))
                     .Solve({0.0, 0.0}, {1.0}, 1.0),
                 "weight");
  SecondOrderCost bad_reference = SpeedCost(1.0);
  bad_reference.referenced = {2};
  expect_invalid(DirectTranscription<VanDerPol, SecondOrderCost>({}, bad_reference)
                     .Solve({0.0, 0.0}, {1.0}, 1.0),
                 "referenced");

  TranscriptionGuess<2, 1> short_guess;
  short_guess.states.resize(5);
  short_guess.controls.resize(4);
  expect_invalid(solver.Solve({0.0, 0.0}, {1.0}, 1.0, &short_guess), "guess");
}

TEST(DirectTranscription, ReportsNonConvergence) {
  TranscriptionOptions options;
  options.intervals = 50;
  options.max_outer_iterations = 1;
  options.max_iterations = 2;
  const Result r = DirectTranscription<VanDerPol, SecondOrderCost>({}, TrackingCost(1.0), options)
                       .Solve({kQ0, kV0}, {kReference}, kHorizon);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("did not converge"), std::string::npos) << r.message;
  EXPECT_EQ(r.outer_iterations, 1);
  EXPECT_EQ(r.states.size(), 51u);  // the last iterate is still returned
}

// Dynamics that overflow at the initial guess: Ceres rejects the evaluation, and so do we.
TEST(DirectTranscription, ReportsNonFiniteDynamics) {
  const Result r = SolveWith(VanDerPol{}, SpeedCost(1.0), 20, {1e200, 0.0}, 0.0, 1.0);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("not finite"), std::string::npos) << r.message;
}

// ---------------------------------------------------------------------------------------------
// Warm starts.

// Re-solving from the solution itself takes one round, and the receding-horizon step (the plant
// advanced by one interval, the guess shifted by it) converges in far fewer iterations than a
// cold start, to the same optimum. The tracking cost is the hard case: from the straight-line
// guess Gauss–Newton needs ~190 iterations to build the doublet of controls near t = 0.
TEST(DirectTranscription, WarmStartsConvergeFaster) {
  TranscriptionOptions options;
  options.intervals = 100;
  const DirectTranscription<VanDerPol, SecondOrderCost> solver({}, TrackingCost(1.0), options);
  const Result first = solver.Solve({kQ0, kV0}, {kReference}, kHorizon);
  ASSERT_TRUE(first.converged) << first.message;

  const TranscriptionGuess<2, 1> same = first.AsGuess();
  const Result again = solver.Solve({kQ0, kV0}, {kReference}, kHorizon, &same);
  ASSERT_TRUE(again.converged) << again.message;
  EXPECT_EQ(again.outer_iterations, 1);
  EXPECT_NEAR(again.cost, first.cost, 1e-10 * first.cost);

  const double shift = kHorizon / options.intervals;
  const State next = first.states[1];
  const TranscriptionGuess<2, 1> shifted = ShiftedGuess(first, shift, options.intervals);
  const Result warm = solver.Solve(next, {kReference}, kHorizon, &shifted);
  const Result cold = solver.Solve(next, {kReference}, kHorizon);
  ASSERT_TRUE(warm.converged) << warm.message;
  ASSERT_TRUE(cold.converged) << cold.message;
  std::printf("iterations: cold %d (%.3f s), same problem warm %d, shifted warm %d (%.3f s)\n",
              first.iterations, first.solve_seconds, again.iterations, warm.iterations,
              warm.solve_seconds);
  // Measured: cold 186, same problem 1, shifted 2 (cold from the shifted start: 193).
  EXPECT_LT(warm.iterations, cold.iterations / 10);
  EXPECT_LE(again.iterations, 3);
  EXPECT_NEAR(warm.cost, cold.cost, 1e-9 * cold.cost);
}

TEST(DirectTranscription, ShiftedGuessInterpolatesAndHolds) {
  Result previous;
  previous.times = {0.0, 1.0, 2.0};
  previous.states = {State{0.0, 10.0}, State{1.0, 20.0}, State{2.0, 30.0}};
  previous.controls = {ControlVector<double, 1>{5.0}, ControlVector<double, 1>{6.0}};
  previous.costates = previous.states;
  previous.penalty = 1e5;
  const TranscriptionGuess<2, 1> g = ShiftedGuess(previous, 0.5, 4);  // new grid 0, 0.5, .., 2
  ASSERT_EQ(g.states.size(), 5u);
  ASSERT_EQ(g.controls.size(), 4u);
  EXPECT_DOUBLE_EQ(g.states[0][0], 0.5);   // t = 0.5
  EXPECT_DOUBLE_EQ(g.states[1][1], 20.0);  // t = 1.0
  EXPECT_DOUBLE_EQ(g.states[4][0], 2.0);   // t = 2.5: held
  EXPECT_DOUBLE_EQ(g.costates[2][1], 25.0);
  EXPECT_EQ(g.controls[0][0], 5.0);  // mid-interval t = 0.75
  EXPECT_EQ(g.controls[1][0], 6.0);  // t = 1.25
  EXPECT_EQ(g.controls[3][0], 6.0);  // t = 2.25: held
  EXPECT_EQ(g.penalty, 1e5);
}

// ---------------------------------------------------------------------------------------------
// Same inputs, same bits.
TEST(DirectTranscription, IsDeterministic) {
  TranscriptionOptions options;
  options.intervals = 60;
  const auto solve = [&] {
    return DirectTranscription<VanDerPol, SecondOrderCost>({}, TrackingAndSpeedCost(), options)
        .Solve({kQ0, kV0}, {kReference}, kHorizon);
  };
  const Result a = solve(), b = solve();
  ASSERT_TRUE(a.converged) << a.message;
  EXPECT_EQ(a.states, b.states);
  EXPECT_EQ(a.controls, b.controls);
  EXPECT_EQ(a.costates, b.costates);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.transcription_cost, b.transcription_cost);
  EXPECT_EQ(a.constraint_violation, b.constraint_violation);
  EXPECT_EQ(a.iterations, b.iterations);
}

}  // namespace
}  // namespace hion::ocp
