// The direct transcription (ocp/include/hion/ocp/direct_transcription.h) against oracles that
// share none of its code:
//
//  * asymmetric and one-sided control boxes against the double integrator's bounded optimum in
//    closed form (tests/support/saturated_optimum.h): the saturated arc on the upper bound, on
//    the lower bound, and a one-sided box whose free side is not clamped;
//  * the costs it reports of its own controls (`cost`, the plant's, and `transcription_cost`,
//    the discrete problem's) against a plain RK4 with Simpson's rule and an augmented-state RK4
//    written in tests/support/zoh_rollout.h, with the dynamics and L written out by hand, on Van
//    der Pol with every term of L (state, error, control from the equilibrium input) and a
//    coarse grid on which the two costs differ: `transcription_cost == cost` goes through the
//    same interval integration on both sides and is exact only where RK4 is.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "hion/control_box.h"
#include "hion/cost.h"
#include "hion/ocp/direct_transcription.h"
#include "hion/systems/double_integrator.h"
#include "hion/systems/van_der_pol.h"
#include "saturated_optimum.h"
#include "zoh_rollout.h"

namespace hion::ocp {
namespace {

using Result = TranscriptionResult<2, 1>;
constexpr double kInf = std::numeric_limits<double>::infinity();

ControlBox<1> Box(double lo, double hi) {
  ControlBox<1> b;
  b.min = {lo};
  b.max = {hi};
  return b;
}

struct BoxCase {
  const char* name;
  double lo, hi, r;
  bool saturates;
};

// From rest in 2 s with L = u²/2 (the unbounded optimum opens with u = 3 r / 4): the arc on the
// upper bound of an asymmetric box, on its lower bound, on the one bound of a one-sided box, and
// the side of a one-sided box that has no bound (the unbounded optimum, not clamped at −max).
TEST(BoxedTranscriptionTest, AsymmetricAndOneSidedBoxesMatchTheClosedForm) {
  const BoxCase cases[] = {
      {"asymmetric, up to its upper bound", -0.8, 1.0, 1.6, true},
      {"asymmetric, down to its lower bound", -0.8, 1.0, -1.2, true},
      {"upper bound only, up to it", -kInf, 1.0, 1.6, true},
      {"upper bound only, down: free", -kInf, 1.0, -1.9, false},
      {"lower bound only, down to it", -1.0, kInf, -1.6, true},
  };
  SecondOrderCost cost;
  cost.referenced = {0};
  cost.control_weight = {0.5};
  for (const BoxCase& c : cases) {
    SCOPED_TRACE(c.name);
    const testing::SaturatedOptimum opt(0.0, 0.0, c.r, 2.0, c.lo, c.hi);
    ASSERT_NEAR(opt.FinalPosition(opt.c), c.r, 1e-12);
    ASSERT_EQ(opt.SwitchTime(opt.c) > 0.05, c.saturates);
    const int n = 100;
    TranscriptionOptions options;
    options.intervals = n;
    const Result r = DirectTranscription<DoubleIntegrator, SecondOrderCost>({}, cost, options,
                                                                            Box(c.lo, c.hi))
                         .Solve({0.0, 0.0}, {c.r}, 2.0);
    ASSERT_TRUE(r.converged) << r.message;
    double control_error = 0.0, lowest = kInf, highest = -kInf;
    for (int k = 0; k < n; ++k) {
      const double u = r.controls[k][0];
      lowest = std::min(lowest, u);
      highest = std::max(highest, u);
      control_error = std::max(control_error, std::abs(u - opt.Q(2, (k + 0.5) * 2.0 / n)));
    }
    const double gap = r.cost - opt.Cost();
    std::printf("%-36s J* = %.9f  gap %.2e  u in [%.6f, %.6f]  max|u - u*(mid)| %.1e\n", c.name,
                opt.Cost(), gap, lowest, highest, control_error);
    EXPECT_GE(lowest, c.lo);
    EXPECT_LE(highest, c.hi);
    // As for the symmetric box (direct_transcription_test): second order, the control within
    // 0.01 / N of u* at the midpoints. Measured: gap N² 0.22–0.25 J*, control error N ≤ 0.004.
    EXPECT_GT(gap, -1e-9);
    EXPECT_LT(gap, 0.3 * opt.Cost() / (n * n));
    EXPECT_LT(control_error, 0.01 / n);
    if (c.saturates) {  // the plan uses its bound, and only its own
      EXPECT_EQ(opt.Q(2, 0.0) > 0 ? highest : lowest, opt.Q(2, 0.0) > 0 ? c.hi : c.lo);
    }
  }
}

/// Van der Pol (μ = 1) and the L of the test below, written out by hand.
std::array<double, 2> VanDerPolByHand(const std::array<double, 2>& x,
                                      const ControlVector<double, 1>& u) {
  return {x[1], (1.0 - x[0] * x[0]) * x[1] - x[0] + u[0]};
}

// A coarse grid (20 intervals of 2 RK4 steps) for a problem with every term of L: the plant's
// cost and the discrete problem's differ there by RK4's error, and each is what its oracle says.
TEST(TranscriptionCostTest, ReportedCostsAreTheIndependentQuadraturesOfItsOwnControls) {
  const double x_r = -1.0, horizon = 2.5;
  const double state_weight[2] = {0.2, 0.1}, error_weight = 1.0, control_weight = 0.05;
  SecondOrderCost cost;
  cost.referenced = {0};
  cost.state_weight = {state_weight[0], state_weight[1]};
  cost.error_weight = {error_weight};
  cost.control_weight = {control_weight};
  ASSERT_TRUE(cost.control_origin.Set(VanDerPol{}, cost.referenced));
  // Van der Pol rests at q = x_r under u = x_r: the control term is measured from there.
  const auto lagrangian = [&](const std::array<double, 2>& x, const ControlVector<double, 1>& u) {
    const double e = x[0] - x_r, d = u[0] - x_r;
    return state_weight[0] * x[0] * x[0] + state_weight[1] * x[1] * x[1] + error_weight * e * e +
           control_weight * d * d;
  };
  TranscriptionOptions options;
  options.intervals = 20;
  options.substeps = 2;
  options.evaluation_substeps = 64;
  const double h = horizon / options.intervals;
  const Result r = DirectTranscription<VanDerPol, SecondOrderCost>(VanDerPol{}, cost, options)
                       .Solve({1.5, -0.5}, {x_r}, horizon);
  ASSERT_TRUE(r.converged) << r.message;

  const auto plant = testing::RolloutZoh(VanDerPolByHand, lagrangian, std::array<double, 2>{1.5, -0.5},
                                         r.controls, h, 512);
  double discrete = 0.0;
  for (int k = 0; k < options.intervals; ++k)
    discrete += testing::AugmentedRk4Cost(VanDerPolByHand, lagrangian, r.states[k], r.controls[k],
                                          h, options.substeps);
  std::printf("J: reported %.12f, oracle %.12f; discrete: reported %.12f, oracle %.12f\n",
              r.cost, plant.cost, r.transcription_cost, discrete);
  // The oracle's own error (RK4 and Simpson at h/512) is far below the transcription's
  // re-simulation at h/64 (measured 2.5e-12 relative between them); the discrete cost is the
  // same RK4 of the augmented state, to rounding.
  EXPECT_NEAR(r.cost, plant.cost, 1e-10 * plant.cost);
  EXPECT_NEAR(r.transcription_cost, discrete, 1e-12 * discrete);
  // Two RK4 steps per interval are far from the plant's cost: the two figures are different
  // numbers, and a check of one against the other is a check of RK4's error, not of the costs.
  EXPECT_GT(std::abs(r.transcription_cost - r.cost), 1e-7 * r.cost);
  // The plant under the plan lands where the transcription's nodes say (to the re-simulation).
  EXPECT_NEAR(plant.nodes.back()[0], x_r, 1e-9 + r.simulation_error);
}

}  // namespace
}  // namespace hion::ocp
