// Tests of the paper's Table 1 baselines (baselines/include/hion/baselines/), each against an
// independent oracle:
//
//  * IdealNmpc: its plans against DirectTranscription solved cold from the same state (first
//    plan, warm-started plans, re-solves on a reference change and past the horizon); the
//    receding-horizon guards; the closed loop of the comparison scenario against the
//    calculus-of-variations limit of docs/method.md §3;
//  * Slmpc: the exact ZOH discretisation against a fine RK4 of the affine model and its cost;
//    the Jet linearisation against central differences; on the (linear) double integrator, the
//    plan against DirectTranscription restricted to the same five moves and against a
//    brute-force KKT check (terminal condition and cost by fine RK4, perturbations along the
//    constraint's null space); convergence of the successive linearisation on Van der Pol; the
//    guards; the closed loop of the comparison scenario.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "hion/baselines/ideal_nmpc.h"
#include "hion/baselines/slmpc.h"
#include "hion/control_box.h"
#include "hion/cost.h"
#include "hion/sim/closed_loop.h"
#include "hion/systems/double_integrator.h"
#include "hion/systems/van_der_pol.h"
#include "hion/ocp/direct_transcription.h"
#include "hion/model/formats.h"
#include "hion/model/setup.h"

#include "comparison_scenario.h"

namespace hion::baselines {
namespace {

using testing::ErrorJustBefore;
using testing::kComparisonSteps;

using State = StateVector<double, 2>;
using Control = ControlVector<double, 1>;
using Nmpc = IdealNmpc<VanDerPol, SecondOrderCost>;
using VdpSlmpc = Slmpc<VanDerPol, SecondOrderCost>;

/// The comparison scenario's cost, built from weights/vdp-compare.json as the HIL tests do.
SecondOrderCost ComparisonCost() {
  model::WeightsFile w;
  std::string error;
  EXPECT_TRUE(model::LoadWeightsFile(std::string(HION_WEIGHTS_DIR) + "/vdp-compare.json", &w,
                                     &error))
      << error;
  model::Setup<VanDerPol> setup;
  EXPECT_TRUE(setup.Build(w.problem, w.state_network, w.costate_network, &error)) << error;
  EXPECT_DOUBLE_EQ(w.problem.horizon, 2.5);
  return setup.cost;
}

/// Plain RK4 of x' = f(x, u) with u held, `steps` steps over dt, and ∫ L dt by the same RK4
/// (written here independently of the library's integrator).
template <class System, class Cost>
State Rk4(const System& system, const Cost& cost, double x_r, State x, const Control& u, double dt,
          int steps, double* integral) {
  const double h = dt / steps;
  const auto rhs = [&](const State& y, double* l) {
    *l = cost(0.0, y, {x_r}, u);
    return system.Dynamics(0.0, y, u);
  };
  for (int s = 0; s < steps; ++s) {
    double l1, l2, l3, l4;
    const State k1 = rhs(x, &l1);
    const State k2 = rhs({x[0] + h / 2 * k1[0], x[1] + h / 2 * k1[1]}, &l2);
    const State k3 = rhs({x[0] + h / 2 * k2[0], x[1] + h / 2 * k2[1]}, &l3);
    const State k4 = rhs({x[0] + h * k3[0], x[1] + h * k3[1]}, &l4);
    for (int i = 0; i < 2; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    if (integral != nullptr) *integral += h / 6 * (l1 + 2 * l2 + 2 * l3 + l4);
  }
  return x;
}

/// x(T) and J of zero-order-hold moves of length dt from x_o, by fine RK4.
template <class System, class Cost>
State SimulateMoves(const System& system, const Cost& cost, double x_r, const State& x_o,
                    const std::vector<double>& moves, double dt, double* j) {
  State x = x_o;
  *j = 0.0;
  for (double u : moves) x = Rk4(system, cost, x_r, x, {u}, dt, 2000, j);
  return x;
}

ocp::TranscriptionResult<2, 1> ColdSolve(const VanDerPol& system, const SecondOrderCost& cost,
                                           const IdealNmpcOptions& o, const State& x_o,
                                           double x_r) {
  ocp::TranscriptionOptions t = o.transcription;
  t.intervals = o.intervals;
  t.substeps = o.substeps;
  return ocp::DirectTranscription<VanDerPol, SecondOrderCost>(system, cost, t)
      .Solve(x_o, {x_r}, o.horizon);
}

IdealNmpcOptions CoarseNmpc(int intervals) {
  IdealNmpcOptions o;
  o.intervals = intervals;
  return o;
}

double MaxAbsDifference(const std::vector<Control>& a, const std::vector<Control>& b) {
  double m = a.size() == b.size() ? 0.0 : INFINITY;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k)
    m = std::max(m, std::abs(a[k][0] - b[k][0]));
  return m;
}

/// Calculus-of-variations lower limit of ∫ (x_0 − x_r)² + x_1²/10 over reference segments when
/// the velocity may jump at each step (docs/method.md §3): Σ e_i² tanh(√10 τ_i)/√10, with e_i the
/// step and τ_i the segment's length (free end).
double CatenaryLimit(const std::vector<std::pair<double, double>>& steps_and_lengths) {
  const double w = std::sqrt(10.0);
  double j = 0.0;
  for (const auto& [e, tau] : steps_and_lengths) j += e * e * std::tanh(w * tau) / w;
  return j;
}

// ---------------------------------------------------------------------------------------------
// Shared pieces.

TEST(SolveStatsTest, Summaries) {
  SolveStats stats;
  EXPECT_EQ(stats.median_seconds(), 0.0);
  for (double s : {0.3, 0.1, 0.2}) {
    SolveRecord r;
    r.seconds = s;
    r.iterations = 2;
    r.accepted = r.converged = s != 0.1;
    stats.records.push_back(r);
  }
  EXPECT_EQ(stats.solves(), 3);
  EXPECT_EQ(stats.failures(), 1);
  EXPECT_EQ(stats.unconverged(), 1);
  EXPECT_EQ(stats.total_iterations(), 6);
  EXPECT_DOUBLE_EQ(stats.total_seconds(), 0.6);
  EXPECT_DOUBLE_EQ(stats.max_seconds(), 0.3);
  EXPECT_DOUBLE_EQ(stats.median_seconds(), 0.2);
  stats.records.push_back(stats.records[0]);  // 0.3, 0.1, 0.2, 0.3
  EXPECT_DOUBLE_EQ(stats.median_seconds(), 0.25);
}

// ---------------------------------------------------------------------------------------------
// IdealNmpc.

TEST(IdealNmpcTest, FirstPlanIsTheTranscriptionOptimum) {
  const SecondOrderCost cost = TrackingAndSpeedCost();
  const IdealNmpcOptions o = CoarseNmpc(50);  // h = 50 ms
  Nmpc nmpc(VanDerPol{}, cost, o);
  EXPECT_EQ(nmpc.SetReference({0.5}, 3.0), kStatusOk);
  EXPECT_EQ(nmpc.Observe({1.0, 0.0}, 3.0), kStatusOk);
  const auto oracle = ColdSolve(VanDerPol{}, cost, o, {1.0, 0.0}, 0.5);
  ASSERT_TRUE(oracle.converged) << oracle.message;
  const double h = o.horizon / o.intervals;
  for (int k = 0; k < o.intervals; ++k) {
    for (double within : {0.0, 0.3, 0.999}) {  // the move is held over the whole interval
      Control u;
      State x;
      ASSERT_EQ(nmpc.Command(3.0 + (k + within) * h, &u), kStatusOk);
      EXPECT_EQ(u[0], oracle.controls[k][0]) << "k = " << k;
      ASSERT_EQ(nmpc.Predict(3.0 + (k + within) * h, &x, &u), kStatusOk);
      if (within == 0.0) {
        EXPECT_NEAR(x[0], oracle.states[k][0], 1e-12);
        EXPECT_NEAR(x[1], oracle.states[k][1], 1e-12);
      }
    }
  }
  // Between nodes the prediction is the plant model under the held move (fine RK4 oracle).
  State x;
  Control u;
  nmpc.Predict(3.0 + 7.4 * h, &x, &u);
  const State expected = Rk4(VanDerPol{}, cost, 0.5, oracle.states[7], oracle.controls[7],
                             0.4 * h, 400, nullptr);
  EXPECT_NEAR(x[0], expected[0], 1e-9);
  EXPECT_NEAR(x[1], expected[1], 1e-9);

  ASSERT_EQ(nmpc.stats().solves(), 1);
  const SolveRecord& r = nmpc.stats().records[0];
  EXPECT_TRUE(r.converged && r.accepted);
  EXPECT_EQ(r.reason, SolveReason::kObservation);
  EXPECT_EQ(r.time, 3.0);
  EXPECT_EQ(r.iterations, oracle.iterations);
  EXPECT_GT(r.seconds, 0.0);
  EXPECT_NEAR(r.predicted_cost, oracle.cost, 1e-12);
}

// The default grid is the firmware tick: T/K = 1 ms, and the first plan is still the
// transcription's optimum (its impulsive first move included).
TEST(IdealNmpcTest, DefaultGridIsTheTick) {
  const SecondOrderCost cost = TrackingAndSpeedCost();
  const IdealNmpcOptions o;
  Nmpc nmpc(VanDerPol{}, cost, o);
  nmpc.SetReference({0.0}, 0.0);
  nmpc.Observe({1.0, 0.0}, 0.0);
  Control u;
  ASSERT_EQ(nmpc.Command(0.0, &u), kStatusOk);
  EXPECT_DOUBLE_EQ(nmpc.plan().step, 1e-3);
  ASSERT_EQ(nmpc.plan().moves.size(), 2500u);
  const auto oracle = ColdSolve(VanDerPol{}, cost, o, {1.0, 0.0}, 0.0);
  ASSERT_TRUE(oracle.converged);
  EXPECT_EQ(MaxAbsDifference(nmpc.plan().moves, oracle.controls), 0.0);
  EXPECT_LT(u[0], -1000.0);  // ≈ Δv/h: the velocity jump of the singular optimum in one tick
  // Within 0.2% of the calculus-of-variations limit e₀² coth(√10 T)/√10 of this horizon.
  const double limit = 1.0 / (std::tanh(std::sqrt(10.0) * 2.5) * std::sqrt(10.0));
  EXPECT_GT(oracle.cost, limit);
  EXPECT_LT(oracle.cost, 1.002 * limit);
  std::printf("ideal NMPC, 1 ms grid, cold solve: %.3f s, %d iterations, J %.6f (limit %.6f)\n",
              nmpc.stats().records[0].seconds, nmpc.stats().records[0].iterations, oracle.cost,
              limit);
}

TEST(IdealNmpcTest, WarmStartedSolvesReachTheColdOptimum) {
  const SecondOrderCost cost = TrackingAndSpeedCost();
  const IdealNmpcOptions o = CoarseNmpc(100);
  Nmpc nmpc(VanDerPol{}, cost, o);
  nmpc.SetReference({0.0}, 0.0);
  nmpc.Observe({1.0, 0.0}, 0.0);
  Control u;
  State x;
  nmpc.Predict(0.5, &x, &u);
  const State observed = {x[0] + 0.01, x[1] - 0.02};  // off the prediction, as a plant would be
  nmpc.Observe(observed, 0.5);
  ASSERT_EQ(nmpc.Command(0.5, &u), kStatusOk);
  const auto oracle = ColdSolve(VanDerPol{}, cost, o, observed, 0.0);
  ASSERT_TRUE(oracle.converged);
  ASSERT_EQ(nmpc.stats().solves(), 2);
  EXPECT_TRUE(nmpc.stats().records[1].converged);
  const auto& moves = nmpc.plan().moves;
  EXPECT_LT(MaxAbsDifference(moves, oracle.controls), 1e-6 * (1.0 + std::abs(oracle.controls[0][0])));
  EXPECT_EQ(nmpc.plan().start, 0.5);
}

TEST(IdealNmpcTest, ReferenceChangeBetweenObservationsResolvesFromThePrediction) {
  const SecondOrderCost cost = TrackingAndSpeedCost();
  const IdealNmpcOptions o = CoarseNmpc(100);  // h = 25 ms
  Nmpc nmpc(VanDerPol{}, cost, o);
  nmpc.SetReference({0.0}, 0.0);
  nmpc.Observe({1.0, 0.0}, 0.0);
  State predicted;
  Control u;
  ASSERT_EQ(nmpc.Predict(0.75, &predicted, &u), kStatusOk);
  EXPECT_EQ(nmpc.SetReference({0.0}, 0.75), kStatusOk);  // unchanged: nothing to do
  EXPECT_EQ(nmpc.SetReference({-0.5}, 0.75), kStatusReplanned);
  ASSERT_EQ(nmpc.Command(0.75, &u), kStatusOk);
  ASSERT_EQ(nmpc.stats().solves(), 2);
  const SolveRecord& r = nmpc.stats().records[1];
  EXPECT_EQ(r.reason, SolveReason::kReferenceChange);
  EXPECT_EQ(r.time, 0.75);
  const auto oracle = ColdSolve(VanDerPol{}, cost, o, predicted, -0.5);
  ASSERT_TRUE(oracle.converged);
  EXPECT_LT(MaxAbsDifference(nmpc.plan().moves, oracle.controls),
            1e-6 * (1.0 + std::abs(oracle.controls[0][0])));
  EXPECT_NEAR(u[0], oracle.controls[0][0], 1e-6 * (1.0 + std::abs(oracle.controls[0][0])));

  // A reference change and an observation in the same tick cost one solve, from the observation.
  EXPECT_EQ(nmpc.SetReference({0.25}, 1.0), kStatusReplanned);
  nmpc.Observe({-0.3, 0.1}, 1.0);
  nmpc.Command(1.0, &u);
  ASSERT_EQ(nmpc.stats().solves(), 3);
  EXPECT_EQ(nmpc.stats().records[2].reason, SolveReason::kObservation);
  EXPECT_EQ(nmpc.plan().nodes[0], (State{-0.3, 0.1}));
}

TEST(IdealNmpcTest, PastTheHorizonResolvesFromThePredictedEnd) {
  const SecondOrderCost cost = TrackingAndSpeedCost();
  const IdealNmpcOptions o = CoarseNmpc(50);
  Nmpc nmpc(VanDerPol{}, cost, o);
  nmpc.SetReference({0.5}, 0.0);
  nmpc.Observe({1.0, 0.0}, 0.0);
  Control u;
  nmpc.Command(0.0, &u);
  const State end = nmpc.plan().nodes.back();
  const std::uint32_t status = nmpc.Command(2.5, &u);  // no observation at t_o + T
  EXPECT_EQ(status, kStatusBeyondHorizon | kStatusReplanned);
  ASSERT_EQ(nmpc.stats().solves(), 2);
  EXPECT_EQ(nmpc.stats().records[1].reason, SolveReason::kBeyondHorizon);
  EXPECT_DOUBLE_EQ(nmpc.plan().start, 2.5);
  const auto oracle = ColdSolve(VanDerPol{}, cost, o, end, 0.5);
  EXPECT_NEAR(u[0], oracle.controls[0][0], 1e-6 * (1.0 + std::abs(oracle.controls[0][0])));
}

// At Δ = T an observation arrives exactly at the plan's end; a reference step on that tick
// (SetReference comes first) must not cost a beyond-horizon solve before the observation's.
TEST(IdealNmpcTest, StepOnAnObservationAtTheHorizonCostsOneSolve) {
  Nmpc nmpc(VanDerPol{}, TrackingAndSpeedCost(), CoarseNmpc(50));
  nmpc.SetReference({0.0}, 0.0);
  nmpc.Observe({1.0, 0.0}, 0.0);
  Control u;
  nmpc.Command(0.0, &u);
  EXPECT_EQ(nmpc.SetReference({0.5}, 2.5), kStatusReplanned);
  nmpc.Observe({0.01, 0.0}, 2.5);
  EXPECT_EQ(nmpc.Command(2.5, &u), kStatusOk);
  ASSERT_EQ(nmpc.stats().solves(), 2);
  EXPECT_EQ(nmpc.stats().records[1].reason, SolveReason::kObservation);
}

TEST(IdealNmpcTest, NoPlanUntilObservedAndReferenced) {
  Nmpc nmpc(VanDerPol{}, TrackingAndSpeedCost(), CoarseNmpc(25));
  Control u = {7.0};
  State x;
  EXPECT_EQ(nmpc.Command(0.0, &u), kStatusNoPlan);
  EXPECT_EQ(u[0], 0.0);
  EXPECT_EQ(nmpc.Observe({NAN, 0.0}, 0.0), kStatusRejectedObservation);
  EXPECT_EQ(nmpc.SetReference({INFINITY}, 0.0), kStatusRejectedReference);
  EXPECT_EQ(nmpc.Observe({1.0, 0.0}, 0.0), kStatusOk);
  EXPECT_EQ(nmpc.Predict(0.0, &x, &u), kStatusNoPlan);  // no reference yet
  EXPECT_TRUE(std::isnan(x[0]));
  EXPECT_EQ(nmpc.stats().solves(), 0);
  EXPECT_EQ(nmpc.SetReference({0.0}, 0.2), kStatusOk);  // the first reference: solve from t_o = 0
  EXPECT_EQ(nmpc.Command(0.2, &u), kStatusOk);
  EXPECT_EQ(nmpc.plan().start, 0.0);
  EXPECT_TRUE(std::isfinite(u[0]));
  EXPECT_EQ(nmpc.Command(-0.1, &u), kStatusTimeReversed);
  EXPECT_EQ(u[0], nmpc.plan().moves[0][0]);
}

TEST(IdealNmpcTest, FailedSolveKeepsThePreviousPlan) {
  const IdealNmpcOptions o = CoarseNmpc(50);
  Nmpc nmpc(VanDerPol{}, TrackingAndSpeedCost(), o);
  nmpc.SetReference({0.0}, 0.0);
  nmpc.Observe({1.0, 0.0}, 0.0);
  Control u;
  ASSERT_EQ(nmpc.Command(0.0, &u), kStatusOk);
  const auto plan = nmpc.plan().moves;
  nmpc.Observe({1e200, 0.0}, 0.5);  // finite, but the dynamics overflow: the solve fails
  EXPECT_EQ(nmpc.Command(0.5, &u), kStatusFallback);
  EXPECT_EQ(u[0], plan[10][0]);  // still the first plan, at t − t_o = 0.5
  EXPECT_EQ(nmpc.Command(0.6, &u), kStatusFallback);  // flagged while the stale plan plays
  EXPECT_EQ(u[0], plan[12][0]);
  ASSERT_EQ(nmpc.stats().solves(), 2);
  EXPECT_EQ(nmpc.stats().failures(), 1);
  EXPECT_FALSE(nmpc.stats().records[1].accepted);
  EXPECT_FALSE(nmpc.stats().records[1].converged);
  // Past the end of the stale plan its last move is held; no re-solve is attempted.
  EXPECT_EQ(nmpc.Command(3.0, &u), kStatusFallback | kStatusBeyondHorizon);
  EXPECT_EQ(u[0], plan.back()[0]);
  EXPECT_EQ(nmpc.stats().solves(), 2);
  nmpc.Observe({0.5, 0.0}, 3.0);  // a good observation recovers
  EXPECT_EQ(nmpc.Command(3.0, &u), kStatusOk);

  // A first solve that fails (iteration limits far too low) leaves no plan: zero, flagged.
  IdealNmpcOptions starved = o;
  starved.transcription.max_iterations = 1;
  starved.transcription.max_outer_iterations = 1;
  Nmpc failing(VanDerPol{}, TrackingAndSpeedCost(), starved);
  failing.SetReference({0.0}, 0.0);
  failing.Observe({1.0, 0.0}, 0.0);
  u = {3.0};
  EXPECT_EQ(failing.Command(0.0, &u), kStatusNoPlan | kStatusFallback);
  EXPECT_EQ(u[0], 0.0);
  EXPECT_EQ(failing.stats().failures(), 1);
}

// The comparison scenario, shortened to 6.5 s (one step at 5 s) on a 10 ms grid: finite, the
// reference reached before the step and 1.5 s after it, and J just above the
// calculus-of-variations limit (which a 10 ms ZOH grid approaches to O(h)).
TEST(IdealNmpcClosedLoopTest, ComparisonScenarioShort) {
  const SecondOrderCost cost = ComparisonCost();
  Nmpc nmpc(VanDerPol{}, cost, CoarseNmpc(250));
  sim::LoopOptions<1> options;
  options.duration = 6.5;
  options.sample_ticks = 500;
  options.references = kComparisonSteps;
  const auto r = sim::SimulateLoop(VanDerPol{}, cost, nmpc, {1.0, 0.0}, options);
  ASSERT_TRUE(r.finite);
  EXPECT_LE(ErrorJustBefore(r, 5.0), 1e-3);
  EXPECT_LE(ErrorJustBefore(r, 6.5 + 1e-3), 0.01);
  const double limit = CatenaryLimit({{1.0, 5.0}, {0.5, 1.5}});
  EXPECT_GT(r.cost, 0.99 * limit);
  EXPECT_LT(r.cost, 1.02 * limit);
  EXPECT_EQ(nmpc.stats().failures(), 0);
  EXPECT_EQ(nmpc.stats().solves(), 14);  // one per observation; the step coincides with one
  for (const auto& s : r.trace) EXPECT_EQ(s.status & ~kStatusReplanned, kStatusOk) << s.t;
  std::printf("ideal NMPC, 10 ms grid, 6.5 s: J = %.4f (limit %.4f), max|u| = %.1f, "
              "solve median %.3f s, max %.3f s\n",
              r.cost, limit, r.max_abs_u, nmpc.stats().median_seconds(),
              nmpc.stats().max_seconds());
}

// With a control box the plan is the bounded transcription's optimum (a different problem from
// the unbounded one: its first move is on the bound instead of ~ Δv/h), every move inside the box.
TEST(IdealNmpcTest, BoundedPlanIsTheBoundedTranscriptionOptimum) {
  const SecondOrderCost cost = TrackingAndSpeedCost();
  const IdealNmpcOptions o = CoarseNmpc(100);
  ControlBox<1> box;
  box.min = {-4.0};
  box.max = {4.0};
  Nmpc nmpc(VanDerPol{}, cost, o, box);
  nmpc.SetReference({0.0}, 0.0);
  nmpc.Observe({1.0, 0.0}, 0.0);
  Control u;
  ASSERT_EQ(nmpc.Command(0.0, &u), kStatusOk) << nmpc.last_solution().message;
  ocp::TranscriptionOptions t = o.transcription;
  t.intervals = o.intervals;
  t.substeps = o.substeps;
  const auto oracle = ocp::DirectTranscription<VanDerPol, SecondOrderCost>(VanDerPol{}, cost, t, box)
                          .Solve({1.0, 0.0}, {0.0}, o.horizon);
  ASSERT_TRUE(oracle.converged) << oracle.message;
  EXPECT_EQ(MaxAbsDifference(nmpc.plan().moves, oracle.controls), 0.0);
  int on_bound = 0;
  for (const Control& m : nmpc.plan().moves) {
    EXPECT_LE(std::abs(m[0]), 4.0);
    on_bound += std::abs(m[0]) == 4.0;
  }
  EXPECT_EQ(u[0], -4.0);  // the opening move pushes as hard as the box allows
  EXPECT_GT(on_bound, 1);
  // The box costs something: above the unbounded optimum of the same grid.
  const auto unbounded = ColdSolve(VanDerPol{}, cost, o, {1.0, 0.0}, 0.0);
  ASSERT_TRUE(unbounded.converged);
  EXPECT_GT(oracle.cost, unbounded.cost * 1.01);

  // Warm-started from the shifted bounded plan, off the prediction: the cold bounded optimum
  // (from a regularised plan, at the same regularisation first).
  State x;
  nmpc.Predict(0.5, &x, &u);
  const State observed = {x[0] + 0.01, x[1] - 0.02};
  nmpc.Observe(observed, 0.5);
  ASSERT_EQ(nmpc.Command(0.5, &u), kStatusOk);
  const auto cold = ocp::DirectTranscription<VanDerPol, SecondOrderCost>(VanDerPol{}, cost, t, box)
                        .Solve(observed, {0.0}, o.horizon);
  ASSERT_TRUE(cold.converged) << cold.message;
  // Both may be regularised solutions, each within its stated bound of the optimum: on the
  // singular arc the moves are ill-determined (J is flat there), the cost is not.
  const auto& warm = nmpc.last_solution();
  EXPECT_LE(std::abs(warm.cost - cold.cost),
            std::max(warm.suboptimality_bound, cold.suboptimality_bound) + 1e-9);
  EXPECT_LT(MaxAbsDifference(nmpc.plan().moves, cold.controls), 1e-3);
  std::printf("bounded ideal NMPC (|u| <= 4, 25 ms grid): J %.5f (unbounded %.5f), %d moves on "
              "the bound, regularisation %.0e (J within %.1e)\n", oracle.cost, unbounded.cost,
              on_bound, oracle.regularisation, oracle.suboptimality_bound);
}

// The same shortened comparison scenario with |u| <= 20: every solve succeeds (warm-started
// plans continue at the regularisation of the plan they come from), every command is in the
// box, the reference is reached, and J is above the unbounded loop's (measured alongside).
TEST(IdealNmpcClosedLoopTest, BoundedComparisonScenarioShort) {
  const SecondOrderCost cost = ComparisonCost();
  ControlBox<1> box;
  box.min = {-20.0};
  box.max = {20.0};
  Nmpc bounded(VanDerPol{}, cost, CoarseNmpc(250), box);
  Nmpc free(VanDerPol{}, cost, CoarseNmpc(250));
  sim::LoopOptions<1> options;
  options.duration = 6.5;
  options.sample_ticks = 500;
  options.references = kComparisonSteps;
  const auto r = sim::SimulateLoop(VanDerPol{}, cost, bounded, {1.0, 0.0}, options);
  const auto u = sim::SimulateLoop(VanDerPol{}, cost, free, {1.0, 0.0}, options);
  ASSERT_TRUE(r.finite && u.finite);
  EXPECT_EQ(bounded.stats().failures(), 0);
  EXPECT_EQ(bounded.stats().solves(), 14);
  EXPECT_LE(r.max_abs_u, 20.0);
  EXPECT_GT(u.max_abs_u, 20.0);
  EXPECT_LE(ErrorJustBefore(r, 5.0), 1e-3);
  EXPECT_LE(ErrorJustBefore(r, 6.5 + 1e-3), 0.01);
  EXPECT_GT(r.cost, u.cost);
  std::printf("bounded ideal NMPC (|u| <= 20), 10 ms grid, 6.5 s: J = %.4f (unbounded %.4f), "
              "solve median %.3f s, max %.3f s\n",
              r.cost, u.cost, bounded.stats().median_seconds(), bounded.stats().max_seconds());
}

// ---------------------------------------------------------------------------------------------
// Slmpc: the pieces.

TEST(ZeroOrderHoldTest, MatchesFineIntegrationOfTheAffineModel) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  AffineModel<2, 1> m;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) m.A(i, j) = normal(rng);
    m.B(i) = normal(rng);
    m.c(i) = normal(rng);
  }
  Eigen::Matrix4d root;
  for (int i = 0; i < 16; ++i) root(i) = normal(rng);
  m.Q = root.transpose() * root;
  const double dt = 0.5;
  const auto zoh = DiscretiseZeroOrderHold(m, dt);

  // Oracle: RK4 of z' = F z, with the cost zᵀQz as an extra state, from each basis vector of z
  // (x, u, 1) and from sums of pairs (for the off-diagonal entries of W).
  Eigen::Matrix4d F = Eigen::Matrix4d::Zero();
  F.block<2, 2>(0, 0) = m.A;
  F.block<2, 1>(0, 2) = m.B;
  F.block<2, 1>(0, 3) = m.c;
  const auto flow = [&](Eigen::Vector4d z, double* j) {
    const int steps = 4000;
    const double h = dt / steps;
    *j = 0.0;
    for (int s = 0; s < steps; ++s) {
      const Eigen::Vector4d k1 = F * z, k2 = F * (z + h / 2 * k1), k3 = F * (z + h / 2 * k2),
                            k4 = F * (z + h * k3);
      const auto l = [&](const Eigen::Vector4d& y) { return y.dot(m.Q * y); };
      *j += h / 6 * (l(z) + 2 * l(z + h / 2 * k1) + 2 * l(z + h / 2 * k2) + l(z + h * k3));
      z += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return z;
  };
  const Eigen::Matrix<double, 2, 4> G = zoh.Transition();
  for (int a = 0; a < 4; ++a) {
    double j;
    const Eigen::Vector4d end = flow(Eigen::Vector4d::Unit(a), &j);
    EXPECT_NEAR((G.col(a) - end.head<2>()).norm(), 0.0, 1e-10) << a;
    EXPECT_NEAR(zoh.W(a, a), j, 1e-9 * (1.0 + std::abs(j))) << a;
    for (int b = 0; b < a; ++b) {
      double jab;
      flow(Eigen::Vector4d::Unit(a) + Eigen::Vector4d::Unit(b), &jab);
      double jb;
      flow(Eigen::Vector4d::Unit(b), &jb);
      EXPECT_NEAR(zoh.W(a, b), 0.5 * (jab - j - jb), 1e-9 * (1.0 + std::abs(jab))) << a << b;
    }
  }
}

TEST(LineariseTest, JetsMatchCentralDifferencesAndTheCostIsExact) {
  const VanDerPol vdp{1.3};
  const SecondOrderCost cost = TrackingAndSpeedCost();
  const ocp::LagrangianResiduals<SecondOrderCost> terms(cost);
  const State x = {0.7, -0.4};
  const Control u = {0.9};
  const auto m = Linearise(vdp, terms, 0.0, x, u, {0.25});
  const double e = 1e-6;
  for (int j = 0; j < 3; ++j) {
    State xp = x, xm = x;
    Control up = u, um = u;
    if (j < 2) {
      xp[j] += e;
      xm[j] -= e;
    } else {
      up[0] += e;
      um[0] -= e;
    }
    const State fp = vdp.Dynamics(0.0, xp, up), fm = vdp.Dynamics(0.0, xm, um);
    for (int i = 0; i < 2; ++i) {
      const double derivative = (fp[i] - fm[i]) / (2 * e);
      EXPECT_NEAR(j < 2 ? m.A(i, j) : m.B(i), derivative, 1e-8) << i << j;
    }
  }
  const State f = vdp.Dynamics(0.0, x, u);
  const Eigen::Vector2d at_point =
      m.A * Eigen::Vector2d(x[0], x[1]) + m.B * u[0] + m.c;
  EXPECT_NEAR(at_point(0), f[0], 1e-14);
  EXPECT_NEAR(at_point(1), f[1], 1e-14);
  // The quadratic cost model is exact away from the linearisation point.
  const std::vector<std::pair<State, double>> samples = {{{0.1, 2.0}, -3.0}, {{-1.5, 0.3}, 0.4}};
  for (const auto& [y, v] : samples) {
    const Eigen::Vector4d z(y[0], y[1], v, 1.0);
    EXPECT_NEAR(z.dot(m.Q * z), cost(0.0, y, {0.25}, {v}), 1e-12);
  }
}

// ---------------------------------------------------------------------------------------------
// Slmpc on the double integrator: linear, so one linearisation is exact and the plan is the
// optimum over five ZOH moves.

TEST(SlmpcTest, DoubleIntegratorPlanIsTheZeroOrderHoldOptimum) {
  const DoubleIntegrator plant;
  const SecondOrderCost cost = ControlAndSpeedCost();  // L = u²/2 + q'², regular
  Slmpc<DoubleIntegrator, SecondOrderCost> slmpc(plant, cost, SlmpcOptions{});
  ASSERT_TRUE(slmpc.valid());
  ASSERT_EQ(slmpc.moves(), 5);
  const State x_o = {0.3, -0.2};
  const double x_r = 1.0, dt = 0.5, t_o = 1.0;
  slmpc.SetReference({x_r}, t_o);
  slmpc.Observe(x_o, t_o);
  Control u;
  ASSERT_EQ(slmpc.Command(t_o, &u), kStatusOk);
  std::vector<double> moves;
  for (const Control& m : slmpc.plan().moves) moves.push_back(m[0]);
  ASSERT_EQ(moves.size(), 5u);

  // Successive linearisation: the second QP reproduces the first.
  const SolveRecord& record = slmpc.stats().records.at(0);
  EXPECT_TRUE(record.converged);
  EXPECT_EQ(record.iterations, 2);
  EXPECT_LT(slmpc.last_updates().back(), 1e-12);
  EXPECT_LT(record.constraint_violation, 1e-12);

  // Move k is played over [t_o + kΔ, t_o + (k + 1)Δ).
  for (int k = 0; k < 5; ++k) {
    for (double within : {0.0, 0.5, 0.9999}) {
      slmpc.Command(t_o + (k + within) * dt, &u);
      EXPECT_EQ(u[0], moves[k]) << k;
    }
  }

  // Oracle 1: the direct transcription on the same five-move grid (exact for this plant: RK4
  // integrates its quadratic-in-time states and Simpson-like stages its quadratic cost).
  ocp::TranscriptionOptions t;
  t.intervals = 5;
  t.substeps = 4;
  const auto dt_solution =
      ocp::DirectTranscription<DoubleIntegrator, SecondOrderCost>(plant, cost, t)
          .Solve(x_o, {x_r}, 2.5);
  ASSERT_TRUE(dt_solution.converged);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(moves[k], dt_solution.controls[k][0], 1e-8) << k;

  // Oracle 2: brute-force KKT by fine RK4. The terminal condition holds; the cost rises along
  // every direction of the constraint's null space, both ways.
  double j0;
  const State end = SimulateMoves(plant, cost, x_r, x_o, moves, dt, &j0);
  EXPECT_NEAR(end[0], x_r, 1e-12);
  EXPECT_NEAR(record.predicted_cost, j0, 1e-9);
  std::vector<double> sensitivity(5);  // ∂q(T)/∂u_k, by simulating unit moves
  for (int k = 0; k < 5; ++k) {
    std::vector<double> unit(5, 0.0);
    unit[k] = 1.0;
    double unused;
    sensitivity[k] = SimulateMoves(plant, cost, 0.0, {0.0, 0.0}, unit, dt, &unused)[0];
  }
  for (int k = 1; k < 5; ++k) {
    for (double eps : {1e-3, -1e-3}) {
      std::vector<double> perturbed = moves;
      perturbed[k] += eps;
      perturbed[0] -= eps * sensitivity[k] / sensitivity[0];
      double j;
      const State e = SimulateMoves(plant, cost, x_r, x_o, perturbed, dt, &j);
      EXPECT_NEAR(e[0], x_r, 1e-12);
      EXPECT_GT(j, j0 + 1e-8) << "k = " << k << ", eps = " << eps;
    }
  }
}

// SolveBoxedQp against enumeration: a strictly convex QP's minimum over the box and the
// equality is the best of the equality-constrained minima over every assignment of entries to
// {free, at lo, at hi} whose free entries land inside the box (3^n solves, n = 6).
TEST(SolveBoxedQpTest, MatchesEnumerationOfActiveSets) {
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  const int n = 6;
  int bounded_cases = 0, infeasible_cases = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int r = 1 + trial % 2;
    Eigen::MatrixXd A(n, n), C(r, n);
    Eigen::VectorXd q(n), d(r), lo(n), hi(n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) A(i, j) = normal(rng);
      q(i) = 3.0 * normal(rng);
      lo(i) = -0.5 - std::abs(normal(rng));
      hi(i) = 0.5 + std::abs(normal(rng));
    }
    if (trial % 5 == 0) lo(0) = -std::numeric_limits<double>::infinity();
    for (int j = 0; j < r; ++j) {
      for (int i = 0; i < n; ++i) C(j, i) = normal(rng);
      d(j) = normal(rng);
    }
    const Eigen::MatrixXd K = A.transpose() * A + 0.1 * Eigen::MatrixXd::Identity(n, n);
    const auto objective = [&](const Eigen::VectorXd& u) { return 0.5 * u.dot(K * u) + q.dot(u); };

    double best = std::numeric_limits<double>::infinity();
    Eigen::VectorXd best_u;
    int codes = 1;
    for (int i = 0; i < n; ++i) codes *= 3;
    for (int code = 0; code < codes; ++code) {
      std::vector<int> state(n), free;
      Eigen::VectorXd u = Eigen::VectorXd::Zero(n);
      bool skip = false;
      for (int i = 0, c = code; i < n; ++i, c /= 3) {
        state[i] = c % 3;  // 0 free, 1 at lo, 2 at hi
        if (state[i] == 0) free.push_back(i);
        else u(i) = state[i] == 1 ? lo(i) : hi(i);
        skip = skip || !std::isfinite(u(i));
      }
      const int f = static_cast<int>(free.size());
      if (skip || f < r) continue;
      // min over the free entries of ½uᵀKu + qᵀu with C u = d: its KKT system.
      Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(f + r, f + r);
      Eigen::VectorXd rhs(f + r);
      const Eigen::VectorXd fixed_k = K * u, fixed_c = C * u;
      for (int a = 0; a < f; ++a) {
        for (int b = 0; b < f; ++b) kkt(a, b) = K(free[a], free[b]);
        for (int j = 0; j < r; ++j) kkt(a, f + j) = kkt(f + j, a) = C(j, free[a]);
        rhs(a) = -q(free[a]) - fixed_k(free[a]);
      }
      rhs.tail(r) = d - fixed_c;
      const Eigen::FullPivLU<Eigen::MatrixXd> lu(kkt);
      if (lu.rank() < f + r) continue;
      const Eigen::VectorXd x = lu.solve(rhs);
      bool inside = true;
      for (int a = 0; a < f; ++a) {
        u(free[a]) = x(a);
        inside = inside && x(a) >= lo(free[a]) - 1e-12 && x(a) <= hi(free[a]) + 1e-12;
      }
      if (inside && objective(u) < best) {
        best = objective(u);
        best_u = u;
      }
    }
    Eigen::VectorXd u;
    const bool solved = SolveBoxedQp(K, q, C, d, lo, hi, &u);
    if (!std::isfinite(best)) {
      EXPECT_FALSE(solved) << "trial " << trial << ": no feasible point, yet solved";
      ++infeasible_cases;
      continue;
    }
    ASSERT_TRUE(solved) << "trial " << trial;
    EXPECT_LT((u - best_u).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
    EXPECT_LT((C * u - d).cwiseAbs().maxCoeff(), 1e-10);
    for (int i = 0; i < n; ++i) EXPECT_TRUE(u(i) >= lo(i) && u(i) <= hi(i)) << trial << " " << i;
    bool any_on_bound = false;
    for (int i = 0; i < n; ++i) any_on_bound = any_on_bound || u(i) == lo(i) || u(i) == hi(i);
    bounded_cases += any_on_bound;
  }
  EXPECT_GE(bounded_cases, 20);  // the box binds in most trials: the test tests the active set
  std::printf("SolveBoxedQp: 40 random QPs, %d with bounds active, %d infeasible\n", bounded_cases,
              infeasible_cases);

  // Unbounded: the plain KKT solution.
  Eigen::MatrixXd K = Eigen::MatrixXd::Identity(2, 2), C(1, 2);
  C << 1.0, 1.0;
  Eigen::VectorXd q(2), d(1), u;
  q << 1.0, -1.0;
  d << 1.0;
  const Eigen::VectorXd inf = Eigen::VectorXd::Constant(2, std::numeric_limits<double>::infinity());
  ASSERT_TRUE(SolveBoxedQp(K, q, C, d, -inf, inf, &u));
  EXPECT_NEAR(u(0), -0.5, 1e-15);  // min ½|u|² + u₀ − u₁ on u₀ + u₁ = 1: u₁ − u₀ = 2
  EXPECT_NEAR(u(1), 1.5, 1e-15);
  // A box that cannot meet the equality: no solution.
  Eigen::VectorXd small(2);
  small << 0.25, 0.25;
  EXPECT_FALSE(SolveBoxedQp(K, q, C, d, -small, small, &u));
}

// SLMPC with a box: on the (linear) double integrator its plan is the bounded optimum over the
// same five zero-order-hold moves, as the bounded direct transcription on that grid finds it.
TEST(SlmpcTest, BoundedDoubleIntegratorPlanIsTheBoundedZeroOrderHoldOptimum) {
  const DoubleIntegrator plant;
  const SecondOrderCost cost = ControlAndSpeedCost();
  ControlBox<1> box;
  box.min = {-0.5};
  box.max = {0.5};
  Slmpc<DoubleIntegrator, SecondOrderCost> slmpc(plant, cost, SlmpcOptions{}, box);
  const State x_o = {0.3, -0.2};
  const double x_r = 1.0;
  slmpc.SetReference({x_r}, 0.0);
  slmpc.Observe(x_o, 0.0);
  Control u;
  ASSERT_EQ(slmpc.Command(0.0, &u), kStatusOk);
  EXPECT_TRUE(slmpc.stats().records.at(0).converged);
  ocp::TranscriptionOptions t;
  t.intervals = 5;
  t.substeps = 4;
  const auto oracle = ocp::DirectTranscription<DoubleIntegrator, SecondOrderCost>(plant, cost, t, box)
                          .Solve(x_o, {x_r}, 2.5);
  ASSERT_TRUE(oracle.converged) << oracle.message;
  const auto unbounded = ocp::DirectTranscription<DoubleIntegrator, SecondOrderCost>(plant, cost, t)
                             .Solve(x_o, {x_r}, 2.5);
  ASSERT_TRUE(unbounded.converged);
  double unbounded_max = 0.0;
  for (const Control& m : unbounded.controls) unbounded_max = std::max(unbounded_max, std::abs(m[0]));
  ASSERT_GT(unbounded_max, 0.5);  // the box binds
  int on_bound = 0;
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(slmpc.plan().moves[k][0], oracle.controls[k][0], 1e-7) << k;
    EXPECT_LE(std::abs(slmpc.plan().moves[k][0]), 0.5);
    on_bound += std::abs(slmpc.plan().moves[k][0]) == 0.5;
  }
  EXPECT_GE(on_bound, 1);
  EXPECT_LT(slmpc.stats().records.at(0).constraint_violation, 1e-12);
}

// Van der Pol from (1, 0) to 0: the successive linearisation contracts and converges; its
// fixed point's terminal miss on the non-linear model is the linearisation error, reported.
TEST(SlmpcTest, VanDerPolSuccessiveLinearisationConverges) {
  for (LinearisationPoint point :
       {LinearisationPoint::kIntervalStart, LinearisationPoint::kIntervalMidpoint}) {
    SlmpcOptions o;
    o.linearisation_point = point;
    o.iterations = 20;
    o.iteration_tolerance = 1e-10;
    VdpSlmpc slmpc(VanDerPol{}, TrackingAndSpeedCost(), o);
    slmpc.SetReference({0.0}, 0.0);
    slmpc.Observe({1.0, 0.0}, 0.0);
    Control u;
    ASSERT_EQ(slmpc.Command(0.0, &u), kStatusOk);
    const SolveRecord& r = slmpc.stats().records.at(0);
    EXPECT_TRUE(r.converged);
    const auto& updates = slmpc.last_updates();
    ASSERT_GE(updates.size(), 3u);
    for (std::size_t i = 2; i < updates.size(); ++i) EXPECT_LT(updates[i], 0.5 * updates[i - 1]);
    std::printf("SLMPC (%s) from (1, 0): %zu linearisations, updates",
                point == LinearisationPoint::kIntervalStart ? "start" : "midpoint",
                updates.size());
    for (double d : updates) std::printf(" %.1e", d);
    std::printf("; non-linear terminal miss %.3f, predicted J %.4f\n", r.constraint_violation,
                r.predicted_cost);
  }
}

TEST(SlmpcTest, ReferenceChangeAndGuards) {
  VdpSlmpc slmpc(VanDerPol{}, TrackingAndSpeedCost(), SlmpcOptions{});
  Control u = {5.0};
  State x;
  EXPECT_EQ(slmpc.Command(0.0, &u), kStatusNoPlan);
  EXPECT_EQ(u[0], 0.0);
  slmpc.SetReference({0.0}, 0.0);
  slmpc.Observe({1.0, 0.0}, 0.0);
  ASSERT_EQ(slmpc.Command(0.0, &u), kStatusOk);

  // Between samples: re-solve from the non-linear prediction at the change.
  ASSERT_EQ(slmpc.Predict(0.7, &x, &u), kStatusOk);
  const double expected_x0 = x[0];
  EXPECT_EQ(slmpc.SetReference({0.5}, 0.7), kStatusReplanned);
  ASSERT_EQ(slmpc.Command(0.7, &u), kStatusOk);
  ASSERT_EQ(slmpc.stats().solves(), 2);
  EXPECT_EQ(slmpc.stats().records[1].reason, SolveReason::kReferenceChange);
  EXPECT_EQ(slmpc.plan().start, 0.7);
  EXPECT_NEAR(slmpc.plan().nodes[0][0], expected_x0, 1e-15);

  // A failed solve keeps the previous plan, flagged.
  const auto moves = slmpc.plan().moves;
  slmpc.Observe({1e200, 0.0}, 1.2);
  EXPECT_EQ(slmpc.Command(1.2, &u), kStatusFallback);
  EXPECT_EQ(u[0], moves[1][0]);
  EXPECT_EQ(slmpc.stats().failures(), 1);

  // Past the horizon of a good plan: re-solve from its predicted end.
  slmpc.Observe({0.2, 0.0}, 2.0);
  ASSERT_EQ(slmpc.Command(2.0, &u), kStatusOk);
  EXPECT_EQ(slmpc.Command(4.6, &u), kStatusBeyondHorizon | kStatusReplanned);
  EXPECT_EQ(slmpc.stats().records.back().reason, SolveReason::kBeyondHorizon);
  EXPECT_DOUBLE_EQ(slmpc.plan().start, 4.5);

  // Invalid options: never a plan, never a non-finite command.
  SlmpcOptions bad;
  bad.sample_period = 0.0;
  VdpSlmpc invalid(VanDerPol{}, TrackingAndSpeedCost(), bad);
  EXPECT_FALSE(invalid.valid());
  invalid.SetReference({0.0}, 0.0);
  invalid.Observe({1.0, 0.0}, 0.0);
  u = {5.0};
  EXPECT_EQ(invalid.Command(0.0, &u), kStatusNoPlan | kStatusFallback);
  EXPECT_EQ(u[0], 0.0);
}

// Time far beyond the horizon costs a bounded number of solves (each a whole SLMPC solve): up to
// kStaleHorizons horizons the plan is re-solved one horizon at a time, beyond that it is stale —
// its last move held and flagged — however large the gap (1e30 s rolled one horizon at a time
// would never end).
TEST(SlmpcTest, GapsBeyondTheStaleLimitCostNoSolve) {
  VdpSlmpc slmpc(VanDerPol{}, TrackingAndSpeedCost(), SlmpcOptions{});
  slmpc.SetReference({0.0}, 0.0);
  slmpc.Observe({1.0, 0.0}, 0.0);
  Control u;
  ASSERT_EQ(slmpc.Command(0.0, &u), kStatusOk);
  const double horizon = slmpc.plan().Horizon();
  const auto last_move = slmpc.plan().moves.back();
  for (const double gap : {kStaleHorizons * horizon * 1.001, 1e6, 1e30,
                           std::numeric_limits<double>::max()}) {
    const int solves = slmpc.stats().solves();
    EXPECT_EQ(slmpc.Command(gap, &u), kStatusBeyondHorizon | kStatusStale) << gap;
    EXPECT_EQ(slmpc.stats().solves(), solves) << gap;
    EXPECT_EQ(u[0], last_move[0]) << gap;
  }
  // Within the limit: one solve per horizon rolled over.
  const int solves = slmpc.stats().solves();
  EXPECT_EQ(slmpc.Command(2.5 * horizon, &u), kStatusBeyondHorizon | kStatusReplanned);
  EXPECT_EQ(slmpc.stats().solves(), solves + 2);
  EXPECT_TRUE(std::isfinite(u[0]));
}

// The comparison scenario, shortened to 7.5 s (one step at 5 s, plus the horizon): finite, the
// reference reached before the step and within a horizon after it; J above the limit and above
// ideal NMPC's (5 ZOH moves of 0.5 s cannot play the near-impulsive optimum).
TEST(SlmpcClosedLoopTest, ComparisonScenarioShort) {
  const SecondOrderCost cost = ComparisonCost();
  VdpSlmpc slmpc(VanDerPol{}, cost, SlmpcOptions{});
  sim::LoopOptions<1> options;
  options.duration = 7.5;
  options.sample_ticks = 500;
  options.references = kComparisonSteps;
  const auto r = sim::SimulateLoop(VanDerPol{}, cost, slmpc, {1.0, 0.0}, options);
  ASSERT_TRUE(r.finite);
  EXPECT_LE(ErrorJustBefore(r, 5.0), 0.02);
  EXPECT_LE(ErrorJustBefore(r, 7.5 + 1e-3), 0.02);
  const double limit = CatenaryLimit({{1.0, 5.0}, {0.5, 2.5}});
  EXPECT_GT(r.cost, limit);
  EXPECT_EQ(slmpc.stats().failures(), 0);
  EXPECT_EQ(slmpc.stats().unconverged(), 0);
  EXPECT_EQ(slmpc.stats().solves(), 16);
  std::printf("SLMPC, 7.5 s: J = %.4f (limit %.4f), max|u| = %.2f, solve median %.2e s, "
              "max %.2e s\n",
              r.cost, limit, r.max_abs_u, slmpc.stats().median_seconds(),
              slmpc.stats().max_seconds());
}

}  // namespace
}  // namespace hion::baselines
