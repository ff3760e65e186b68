// The PMP residuals (hion/train/pmp_residuals.h) at a known optimum: the double integrator with
// L = u^2/2 + q'^2, q(t_f) = r and q'(t_f) free, solved in closed form here. Fed with the exact
// optimal trajectory and co-state as Taylor series, every residual is zero to rounding; moving
// the co-state, the state or the terminal values off the optimum makes the group that should see
// it non-zero by the amount the necessary conditions give.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "hion/control_box.h"
#include "hion/cost.h"
#include "hion/systems/double_integrator.h"
#include "hion/train/pmp_residuals.h"
#include "saturated_optimum.h"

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


template <int K>
Prediction<double, 1, 2, 1, K> SaturatedPredictionAt(const testing::SaturatedOptimum& o, double t) {
  static_assert(K <= 3, "the closed form's table goes to the third derivative of q");
  Prediction<double, 1, 2, 1, K> p;
  const double factorial[4] = {1, 1, 2, 6};
  for (int n = 0; n <= K; ++n) p.primitive[0].c[n] = o.Q(n, t) / factorial[n];
  for (int n = 0; n <= K - 2; ++n) {
    p.control[0].c[n] = o.Q(n + 2, t) / factorial[n];
    p.costate[0].c[n] = n == 0 ? o.c : 0.0;
    p.costate[1].c[n] = n == 0 ? o.c * (o.horizon - t) : (n == 1 ? -o.c : 0.0);
  }
  return p;
}

Residuals EvaluateBounded(const Prediction<double, 1, 2, 1, 3>& at_t,
                          const Prediction<double, 1, 2, 1, 2>& at_final, double t, double r,
                          const ControlBox<1>& box, double control_weight = 0.5) {
  const PmpScales unit{1.0, 1.0, 1.0, 1.0};
  SecondOrderCost cost;  // L = w u^2 (u^2 / 2 by default)
  cost.referenced = {0};
  cost.control_weight = {control_weight};
  Residuals residuals;
  PmpResiduals<DoubleIntegratorModel, SecondOrderCost, double, 3, 2>(
      DoubleIntegratorModel{}, cost, unit, t, at_t, at_final, {r}, residuals.data(), box);
  return residuals;
}

class PmpResidualsAtABoundedOptimumTest : public ::testing::Test {
 protected:
  // From rest to 1.6 in 2 s with |u| <= 1: the unbounded optimum would open with u = 1.2.
  const testing::SaturatedOptimum optimum_{0.0, 0.0, 1.6, 2.0, 1.0};
  ControlBox<1> box_ = [] {
    ControlBox<1> b;
    b.min = {-1.0};
    b.max = {1.0};
    return b;
  }();
};

TEST_F(PmpResidualsAtABoundedOptimumTest, TheClosedFormSaturatesAndReachesTheReference) {
  const double ts = optimum_.SwitchTime(optimum_.c);
  ASSERT_GT(ts, 0.1) << "the case must have a saturated arc";
  EXPECT_NEAR(optimum_.Q(0, optimum_.horizon), optimum_.r, 1e-12);
  EXPECT_EQ(optimum_.Q(2, 0.5 * ts), 1.0);                   // u = U on the arc
  EXPECT_NEAR(optimum_.Q(2, optimum_.horizon), 0.0, 1e-12);  // u(t_f) = -l2(t_f) = 0
  EXPECT_NEAR(optimum_.Q(2, ts + 1e-9), 1.0, 1e-8);          // the ramp starts at the bound
}

TEST_F(PmpResidualsAtABoundedOptimumTest, VanishOnBothArcsWithTheBoxAndNotWithoutIt) {
  const double ts = optimum_.SwitchTime(optimum_.c);
  const auto at_final = SaturatedPredictionAt<2>(optimum_, optimum_.horizon);
  for (double t : {0.0, 0.5 * ts, ts + 0.1, 1.7, 2.0}) {
    const auto at_t = SaturatedPredictionAt<3>(optimum_, t);
    const Residuals r = EvaluateBounded(at_t, at_final, t, optimum_.r, box_);
    for (std::size_t i = 0; i < r.size(); ++i)
      EXPECT_NEAR(r[i], 0.0, 1e-12) << "residual " << i << " at t = " << t;
    // Without the box the stationarity residual is dH/du = u + l2, which is not 0 on the
    // saturated arc: there the bounded optimum is not a stationary point of H.
    const Residuals unbounded = EvaluateBounded(at_t, at_final, t, optimum_.r, ControlBox<1>{});
    if (t < ts)
      EXPECT_GT(std::abs(unbounded[kStationarity]), 0.05) << "t = " << t;
    else
      EXPECT_NEAR(unbounded[kStationarity], 0.0, 1e-12) << "t = " << t;
  }
}

TEST_F(PmpResidualsAtABoundedOptimumTest, SeeAControlOffTheOptimum) {
  const double ts = optimum_.SwitchTime(optimum_.c), d = 1e-3;
  const auto at_final = SaturatedPredictionAt<2>(optimum_, optimum_.horizon);
  // On the saturated arc: u moved inside the box by d is off by d; moved outside it, too.
  auto p = SaturatedPredictionAt<3>(optimum_, 0.5 * ts);
  p.control[0].c[0] -= d;
  EXPECT_NEAR(EvaluateBounded(p, at_final, 0.5 * ts, optimum_.r, box_)[kStationarity], -d, 1e-12);
  p.control[0].c[0] += 2 * d;
  EXPECT_NEAR(EvaluateBounded(p, at_final, 0.5 * ts, optimum_.r, box_)[kStationarity], d, 1e-12);
  // On the ramp (inside the box) it is dH/du: u + d moves it by d.
  const double t = ts + 0.2;
  p = SaturatedPredictionAt<3>(optimum_, t);
  p.control[0].c[0] += d;
  EXPECT_NEAR(EvaluateBounded(p, at_final, t, optimum_.r, box_)[kStationarity], d, 1e-12);
}

// With a control weight w the residual's step is 1/∂²H/∂u² = 1/(2w): it is u minus the box's
// minimiser of H in u, Π(−λ_1/(2w)) for the double integrator (∂H/∂u = 2wu + λ_1), evaluated
// here from the prediction's co-state; for w = 1/2 (step 1) that is the plain natural residual.
TEST_F(PmpResidualsAtABoundedOptimumTest, StepIsTheInverseCurvatureOfTheControlCost) {
  const auto at_final = SaturatedPredictionAt<2>(optimum_, optimum_.horizon);
  for (double w : {0.5, 0.05, 0.01}) {
    for (double t : {0.1, 1.0, 1.9}) {
      auto p = SaturatedPredictionAt<3>(optimum_, t);
      for (double u : {-0.7, 0.2, 0.95}) {
        p.control[0].c[0] = u;
        const double lambda_1 = p.costate[1].c[0];
        const double minimiser = std::clamp(-lambda_1 / (2 * w), -1.0, 1.0);
        EXPECT_NEAR(EvaluateBounded(p, at_final, t, optimum_.r, box_, w)[kStationarity],
                    u - minimiser, 1e-12)
            << "w = " << w << ", t = " << t << ", u = " << u;
      }
    }
  }
}


// ---------------------------------------------------------------------------------------------
// Asymmetric and one-sided boxes: the closed form of saturated_optimum.h, checked on its own, and
// the residuals at it. A projection that assumed -min = max, or a bound on one side only that
// counted as none, would pass every symmetric case above.

ControlBox<1> Box(double lo, double hi) {
  ControlBox<1> b;
  b.min = {lo};
  b.max = {hi};
  return b;
}

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The cases: (box, reference) from rest in 2 s. The unbounded optimum opens with u = 3 r / 4.
struct BoxCase {
  const char* name;
  double lo, hi, r;
  int saturated_side;  // -1: an arc on lo, +1: on hi, 0: none (the bound on the other side)
};
const BoxCase kBoxCases[] = {
    {"asymmetric, up to its upper bound", -0.8, 1.0, 1.6, 1},
    {"asymmetric, down to its lower bound", -0.8, 1.0, -1.2, -1},
    {"upper bound only, up to it", -kInf, 1.0, 1.6, 1},
    {"upper bound only, down: free", -kInf, 1.0, -1.9, 0},
    {"lower bound only, down to it", -1.0, kInf, -1.6, -1},
};

// The closed form on its own: it reaches r, stays in the box, saturates where the case says,
// moves at the speed it says (q' and u by central differences of q and q'), minimises H over
// the box at every t (u = Π(−l2)), costs the Simpson integral of u²/2, and every feasible change
// of u that keeps q(t_f) = r costs more; for a symmetric box it is the formula it replaced.
TEST(SaturatedOptimumTest, AsymmetricAndOneSidedBoxes) {
  for (const BoxCase& b : kBoxCases) {
    const testing::SaturatedOptimum o(0.0, 0.0, b.r, 2.0, b.lo, b.hi);
    SCOPED_TRACE(b.name);
    EXPECT_NEAR(o.FinalPosition(o.c), b.r, 1e-12);
    const double ts = o.SwitchTime(o.c);
    if (b.saturated_side != 0) {
      EXPECT_GT(ts, 0.05);
      EXPECT_EQ(o.Q(2, 0.5 * ts), b.saturated_side > 0 ? b.hi : b.lo);
    } else {
      EXPECT_EQ(ts, 0.0);
      EXPECT_NEAR(o.Q(2, 0.0), 0.75 * b.r, 1e-9);  // the unbounded optimum, u = 3 r (t_f − t) / 4
    }
    const double fd = 1e-6;
    std::vector<double> us;
    for (double t = 0.013; t < 2.0; t += 0.05) {
      const double u = o.Q(2, t);
      us.push_back(u);
      EXPECT_GE(u, b.lo);
      EXPECT_LE(u, b.hi);
      EXPECT_NEAR(u, std::clamp(-o.Costate(1, t), b.lo, b.hi), 1e-12) << "t = " << t;
      EXPECT_NEAR((o.Q(0, t + fd) - o.Q(0, t - fd)) / (2 * fd), o.Q(1, t), 1e-7) << "t = " << t;
      EXPECT_NEAR((o.Q(1, t + fd) - o.Q(1, t - fd)) / (2 * fd), u, 1e-7) << "t = " << t;
    }
    // J by Simpson on u² / 2 (u is piecewise linear: exact to rounding at the kinks' O(h²)).
    const int n = 20000;
    double simpson = 0.0;
    for (int i = 0; i <= n; ++i) {
      const double u = o.Q(2, 2.0 * i / n);
      simpson += (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * u * u / 2;
    }
    simpson *= 2.0 / (3.0 * n);
    EXPECT_NEAR(o.Cost(), simpson, 1e-8);
    // δu = ε (φ1 − κ φ2) with bumps away from the saturated arc keeps q(t_f) (κ makes the
    // moment ∫ (t_f − t) δu vanish) and the box (ε small; u is inside there): J grows.
    const auto bump = [](double t, double a, double w) {
      return std::abs(t - a) < w ? std::cos(M_PI * (t - a) / (2 * w)) : 0.0;
    };
    const double a1 = std::max(ts, 0.0) + 0.3 * (2.0 - ts), a2 = std::max(ts, 0.0) + 0.7 * (2.0 - ts);
    const double w = 0.1 * (2.0 - ts);
    double m1 = 0.0, m2 = 0.0;
    for (int i = 0; i <= n; ++i) {
      const double t = 2.0 * i / n, k = (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0));
      m1 += k * (2.0 - t) * bump(t, a1, w);
      m2 += k * (2.0 - t) * bump(t, a2, w);
    }
    for (double eps : {1e-3, -1e-3}) {
      double j = 0.0;
      for (int i = 0; i <= n; ++i) {
        const double t = 2.0 * i / n, k = (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0));
        const double u = o.Q(2, t) + eps * (bump(t, a1, w) - m1 / m2 * bump(t, a2, w));
        ASSERT_GE(u, b.lo);
        ASSERT_LE(u, b.hi);
        j += k * u * u / 2;
      }
      EXPECT_GT(j * 2.0 / (3.0 * n), o.Cost()) << "eps = " << eps;
    }
  }
  // The symmetric case against the formula this closed form generalised: saturated at
  // −sign(c) U until t_s = t_f − U/|c|, J = U² t_s / 2 + c² (t_f − t_s)³ / 6.
  const testing::SaturatedOptimum sym(0.0, 0.0, 1.6, 2.0, 1.0);
  const double ts = 2.0 - 1.0 / std::abs(sym.c), l = 2.0 - ts;
  EXPECT_NEAR(sym.SwitchTime(sym.c), ts, 1e-15);
  EXPECT_NEAR(sym.Cost(), ts / 2 + sym.c * sym.c * l * l * l / 6, 1e-14);
}

// The residuals vanish at the closed form of each box, on the saturated arc and off it, and
// only with that box: the same box mirrored (−max, −min), and the symmetric boxes a projection
// assuming −min = max would use instead ([−max, max] or [min, −min]), all see the optimum off it.
TEST_F(PmpResidualsAtABoundedOptimumTest, VanishAtAsymmetricAndOneSidedOptima) {
  for (const BoxCase& b : kBoxCases) {
    SCOPED_TRACE(b.name);
    const testing::SaturatedOptimum o(0.0, 0.0, b.r, 2.0, b.lo, b.hi);
    const auto at_final = SaturatedPredictionAt<2>(o, o.horizon);
    const double ts = o.SwitchTime(o.c);
    double largest_elsewhere = 0.0;
    for (double t : {0.0, 0.5 * ts, ts + 0.1, 1.7, 2.0}) {
      const auto at_t = SaturatedPredictionAt<3>(o, t);
      const Residuals r = EvaluateBounded(at_t, at_final, t, b.r, Box(b.lo, b.hi));
      for (std::size_t i = 0; i < r.size(); ++i)
        EXPECT_NEAR(r[i], 0.0, 1e-12) << "residual " << i << " at t = " << t;
      if (t >= ts) continue;  // on the arc: only there does the box decide
      for (const ControlBox<1>& wrong :
           {Box(-b.hi, -b.lo), Box(-b.hi, b.hi), Box(b.lo, -b.lo), ControlBox<1>{}}) {
        const Residuals off = EvaluateBounded(at_t, at_final, t, b.r, wrong);
        largest_elsewhere = std::max(largest_elsewhere, std::abs(off[kStationarity]));
      }
    }
    // On a saturated arc at least one of the wrong boxes (the one a buggy projection would
    // use) leaves a residual; with no arc there is nothing to see.
    if (b.saturated_side != 0) {
      EXPECT_GT(largest_elsewhere, 0.05);
    }
  }
}

}  // namespace
}  // namespace hion::train
