// The PMP residuals (hion/train/pmp_residuals.h) at a known optimum: the double integrator with
// L = u^2/2 + q'^2, q(t_f) = r and q'(t_f) free, solved in closed form here. Fed with the exact
// optimal trajectory and co-state as Taylor series, every residual is zero to rounding; moving
// the co-state, the state or the terminal values off the optimum makes the group that should see
// it non-zero by the amount the necessary conditions give.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "hion/cost.h"
#include "hion/systems/double_integrator.h"
#include "hion/train/pmp_residuals.h"

namespace hion::train {
namespace {

// The optimum, by Pontryagin: H = u^2/2 + v^2 + l1 v + l2 u gives u = -l2, l1' = 0,
// l2' = -2 v - l1, so v'' = 2 v + l1 and, with a = sqrt(2),
//   v = A cosh(a t) + B sinh(a t) - m,   l1 = 2 m,   l2 = -u = -v',
// where A - m = v0 (initial speed), v'(t_f) = 0 (l2(t_f) = 0) and ∫ v = r - q0 fix A, B, m.
struct ClosedFormOptimum {
  double q0, v0, r, horizon, a = std::sqrt(2.0), A = 0, B = 0, m = 0;

  ClosedFormOptimum(double q0_, double v0_, double r_, double horizon_)
      : q0(q0_), v0(v0_), r(r_), horizon(horizon_) {
    const double c = std::cosh(a * horizon), s = std::sinh(a * horizon);
    // B = -A s / c from v'(t_f) = 0; A (s + B/A (c - 1)) / a - (A - v0) t_f = r - q0.
    A = (r - q0 - v0 * horizon) / ((s - s * (c - 1.0) / c) / a - horizon);
    B = -A * s / c;
    m = A - v0;
  }
  /// d^n q / dt^n at t, n = 0..4.
  double Q(int n, double t) const {
    const double ch = std::cosh(a * t), sh = std::sinh(a * t);
    if (n == 0) return q0 + (A * sh + B * (ch - 1.0)) / a - m * t;
    if (n == 1) return A * ch + B * sh - m;
    const double p = std::pow(a, n - 1);  // the n-th derivative of q is the (n-1)-th of v
    return (n % 2 == 0) ? p * (A * sh + B * ch) : p * (A * ch + B * sh);
  }
  double Lambda1() const { return 2.0 * m; }
  /// d^n l2 / dt^n = -q^(n+2).
  double Lambda2(int n, double t) const { return -Q(n + 2, t); }
};

/// What PmpResiduals needs of a model: the system, its sizes and the referenced state.
struct DoubleIntegratorModel {
  static constexpr int kStates = 2, kControls = 1, kReferenced = 1, kOrder = 2;
  template <class T, int K>
  using PredictionType = Prediction<T, 1, 2, 1, K>;
  const DoubleIntegrator& system() const { return system_; }
  const ReferencedStates<1>& referenced() const { return referenced_; }
  DoubleIntegrator system_;
  ReferencedStates<1> referenced_{{0}};
};

/// The optimum as T-mano's prediction at t: q to degree K, u and the co-state to degree K - 2.
template <int K>
Prediction<double, 1, 2, 1, K> PredictionAt(const ClosedFormOptimum& o, double t) {
  Prediction<double, 1, 2, 1, K> p;
  double factorial = 1.0;
  for (int n = 0; n <= K; ++n) {
    if (n > 0) factorial *= n;
    p.primitive[0].c[n] = o.Q(n, t) / factorial;
  }
  factorial = 1.0;
  for (int n = 0; n <= K - 2; ++n) {
    if (n > 0) factorial *= n;
    p.control[0].c[n] = o.Q(n + 2, t) / factorial;
    p.costate[0].c[n] = n == 0 ? o.Lambda1() : 0.0;
    p.costate[1].c[n] = o.Lambda2(n, t) / factorial;
  }
  return p;
}

using Residuals = std::array<double, PmpLayout<DoubleIntegratorModel>::kResiduals>;
// Layout: costate (2), stationarity (1), terminal state (1), terminal costate (1).
enum { kCostateQ, kCostateV, kStationarity, kTerminalState, kTerminalCostate };

Residuals Evaluate(const Prediction<double, 1, 2, 1, 3>& at_t,
                   const Prediction<double, 1, 2, 1, 2>& at_final, double t, double r) {
  const PmpScales unit{1.0, 1.0, 1.0, 1.0};
  Residuals residuals;
  PmpResiduals<DoubleIntegratorModel, SecondOrderCost, double, 3, 2>(
      DoubleIntegratorModel{}, ControlAndSpeedCost(), unit, t, at_t, at_final, {r},
      residuals.data());
  return residuals;
}

class PmpResidualsAtTheOptimumTest : public ::testing::Test {
 protected:
  const ClosedFormOptimum optimum_{0.8, -0.4, -1.1, 2.0};
};

TEST_F(PmpResidualsAtTheOptimumTest, TheClosedFormItselfHoldsItsBoundaryConditions) {
  EXPECT_NEAR(optimum_.Q(0, 0.0), optimum_.q0, 1e-14);
  EXPECT_NEAR(optimum_.Q(1, 0.0), optimum_.v0, 1e-14);
  EXPECT_NEAR(optimum_.Q(0, optimum_.horizon), optimum_.r, 1e-12);
  EXPECT_NEAR(optimum_.Lambda2(0, optimum_.horizon), 0.0, 1e-12);
  // v'' = 2 v + l1 on the whole arc.
  for (double t : {0.0, 0.7, 1.9})
    EXPECT_NEAR(optimum_.Q(3, t), 2.0 * optimum_.Q(1, t) + optimum_.Lambda1(), 1e-12);
}

TEST_F(PmpResidualsAtTheOptimumTest, VanishAlongTheOptimalArc) {
  const auto at_final = PredictionAt<2>(optimum_, optimum_.horizon);
  for (double t : {0.0, 0.3, 1.0, 1.6, 2.0}) {
    const Residuals r = Evaluate(PredictionAt<3>(optimum_, t), at_final, t, optimum_.r);
    for (std::size_t i = 0; i < r.size(); ++i) EXPECT_NEAR(r[i], 0.0, 1e-12) << "residual " << i << " at t = " << t;
  }
}

TEST_F(PmpResidualsAtTheOptimumTest, SeeAPerturbedCostateStateOrEndPoint) {
  const double t = 0.9, d = 1e-3;
  const auto exact_t = PredictionAt<3>(optimum_, t);
  const auto exact_final = PredictionAt<2>(optimum_, optimum_.horizon);

  // l1 + d: l2' + dH/dv = l2' + 2 v + l1 moves by d; nothing else does.
  auto p = exact_t;
  p.costate[0].c[0] += d;
  Residuals r = Evaluate(p, exact_final, t, optimum_.r);
  EXPECT_NEAR(r[kCostateV], d, 1e-12);
  EXPECT_NEAR(r[kCostateQ], 0.0, 1e-12);
  EXPECT_NEAR(r[kStationarity], 0.0, 1e-12);

  // l2 + d: dH/du = u + l2 moves by d.
  p = exact_t;
  p.costate[1].c[0] += d;
  r = Evaluate(p, exact_final, t, optimum_.r);
  EXPECT_NEAR(r[kStationarity], d, 1e-12);
  EXPECT_NEAR(r[kCostateV], 0.0, 1e-12);

  // l2' + d: the co-state equation of v moves by d.
  p = exact_t;
  p.costate[1].c[1] += d;
  r = Evaluate(p, exact_final, t, optimum_.r);
  EXPECT_NEAR(r[kCostateV], d, 1e-12);

  // q' + d (the state, not the co-state): dH/dv = 2 v + l1 moves by 2 d.
  p = exact_t;
  p.primitive[0].c[1] += d;
  r = Evaluate(p, exact_final, t, optimum_.r);
  EXPECT_NEAR(r[kCostateV], 2.0 * d, 1e-12);
  EXPECT_NEAR(r[kCostateQ], 0.0, 1e-12) << "H does not depend on q";

  // u + d: dH/du moves by d (the control series is what the residual reads).
  p = exact_t;
  p.control[0].c[0] += d;
  r = Evaluate(p, exact_final, t, optimum_.r);
  EXPECT_NEAR(r[kStationarity], d, 1e-12);

  // The end point: q(t_f) + d and l2(t_f) + d.
  auto f = exact_final;
  f.primitive[0].c[0] += d;
  f.costate[1].c[0] += d;
  r = Evaluate(exact_t, f, t, optimum_.r);
  EXPECT_NEAR(r[kTerminalState], d, 1e-12);
  EXPECT_NEAR(r[kTerminalCostate], d, 1e-12);
  // l1(t_f) is not a terminal condition: q is referenced (its multiplier is free).
  f = exact_final;
  f.costate[0].c[0] += d;
  r = Evaluate(exact_t, f, t, optimum_.r);
  for (double v : r) EXPECT_NEAR(v, 0.0, 1e-12);
}

// A different reference is a different problem: the optimum of one is not that of the other.
TEST_F(PmpResidualsAtTheOptimumTest, TheOptimumOfOneReferenceIsNotThatOfAnother) {
  const Residuals r = Evaluate(PredictionAt<3>(optimum_, 1.0),
                               PredictionAt<2>(optimum_, optimum_.horizon), 1.0, optimum_.r + 0.5);
  EXPECT_NEAR(r[kTerminalState], -0.5, 1e-12);
}

}  // namespace
}  // namespace hion::train
