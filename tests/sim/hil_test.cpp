// Host hardware-in-the-loop: the shipped controllers in closed loop with the plant integrated
// finely (RK4, 0.1 ms), the controller ticking at 1 kHz with a zero-order-hold command and
// observations every Δ. Assertions are on the plant's own trajectory.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "hion/receding_controller.h"
#include "hion/sim/closed_loop.h"
#include "hion/model/formats.h"
#include "hion/model/setup.h"
#include "hion/tmano_planner.h"

#include "comparison_scenario.h"
#include "vdp_compare_controller.hpp"  // generated (float) from weights/vdp-compare.json
#include "vdp_compare_u20_controller.hpp"  // generated (float) from weights/vdp-compare-u20.json

namespace hion {
namespace {

using testing::ErrorJustBefore;
using testing::kComparisonSteps;
using testing::MaxErrorBetween;
using testing::TrackingLowerBound;

template <class System>
struct LoadedModel {
  using Setup = model::Setup<System>;
  Setup setup;
  std::vector<double> params;
  double horizon = 0.0;
};

template <class System>
LoadedModel<System> Load(const std::string& name) {
  LoadedModel<System> m;
  model::WeightsFile w;
  std::string error;
  EXPECT_TRUE(model::LoadWeightsFile(std::string(HION_WEIGHTS_DIR) + "/" + name + ".json", &w, &error))
      << error;
  EXPECT_EQ(w.problem.system, System::kName);
  EXPECT_TRUE(m.setup.Build(w.problem, w.state_network, w.costate_network, &error)) << error;
  m.params = model::FlatParams(w);
  m.horizon = w.problem.horizon;
  return m;
}

/// A shipped controller as firmware runs it: template double model, command held for a tick,
/// limited to the control bounds of its weights (none for an unbounded controller).
template <class System>
struct ShippedController {
  using Model = typename LoadedModel<System>::Setup::Model;
  using Planner = TManoPlanner<Model, double>;
  using Options = ControllerOptions<double, System::kStates, System::kControls>;
  LoadedModel<System> m;
  Planner planner;
  RecedingController<Planner> controller;
  explicit ShippedController(const std::string& name)
      : m(Load<System>(name)),
        planner(&*m.setup.model, m.params.data(), m.horizon),
        controller(planner, TickHold()) {}
  /// A tick's hold, the actuator limited to the weights' control box (±∞ where unbounded).
  Options TickHold() const {
    Options options(1e-3);
    options.u_min = m.setup.box.min;
    options.u_max = m.setup.box.max;
    return options;
  }
};

// Paper Fig. 5: the double integrator observed every t_f = 2 s; the reference drops to 0 at
// t = 15, between observations, and the controller re-plans from its prediction.
TEST(HilTest, DoubleIntegratorReferenceChangeBetweenObservations) {
  ShippedController<DoubleIntegrator> shipped("double-integrator");
  sim::LoopOptions<1> options;
  options.duration = 20.0;
  options.sample_ticks = 2000;  // Δ = 2 s
  options.references = {{0.0, {2.0}}, {15.0, {0.0}}};
  const auto r = sim::SimulateLoop(DoubleIntegrator{}, shipped.m.setup.cost, shipped.controller,
                                   {0.0, 0.0}, options);
  ASSERT_TRUE(r.finite);
  // Each plan reaches the reference at its end, t_f after the observation, with the speed left
  // free (q'(t_f) is not a terminal condition), so the plant overshoots between observations and
  // the overshoot decays: measured 0.42, 0.15, 0.055, 0.02, 0.007, 0.0025 at 2.7, 4.8, ..., 12.7 s.
  // Settled means over a window: the four seconds before the step; then at the plans' ends.
  EXPECT_LE(MaxErrorBetween(r, 11.0, 15.0), 0.01);
  EXPECT_LE(MaxErrorBetween(r, 2.0, 4.0), 0.6);
  EXPECT_LE(ErrorJustBefore(r, 18.0 + 1e-3), 0.02);
  EXPECT_LE(ErrorJustBefore(r, 20.0 + 1e-3), 0.02);
  bool replanned_at_15 = false;
  for (const auto& s : r.trace)
    if (std::abs(s.t - 15.0) < 1e-9) replanned_at_15 = s.replanned && !s.observed;
  EXPECT_TRUE(replanned_at_15);
}

// The paper's comparison scenario (Table 1): Van der Pol from (1, 0), x_r 0 -> -0.5 (5 s) ->
// 0.75 (10 s) -> 1.0 (15 s), with vdp-compare. After each step the plant must be within 0.02 of
// the reference before the next one.
class ComparisonScenarioTest : public ::testing::TestWithParam<int> {};

TEST_P(ComparisonScenarioTest, TracksEveryStep) {
  ShippedController<VanDerPol> shipped("vdp-compare");
  sim::LoopOptions<1> options;
  options.duration = 20.0;
  options.sample_ticks = GetParam();
  options.references = kComparisonSteps;
  const auto r = sim::SimulateLoop(VanDerPol{}, shipped.m.setup.cost, shipped.controller,
                                   {1.0, 0.0}, options);
  ASSERT_TRUE(r.finite);
  // Settled over the last second before each step, not only at its last tick.
  for (double next : {5.0, 10.0, 15.0, 20.0 + 1e-3})
    EXPECT_LE(MaxErrorBetween(r, next - 1.0, next), 0.02) << "before t = " << next;
  // J against what no controller can beat from the same errors at the steps, and near it
  // (Table 1: 1.014 × J_limit at both periods).
  const auto& cost = shipped.m.setup.cost;
  const double bound = TrackingLowerBound(r, options.references, options.duration,
                                          cost.state_weight[1], cost.error_weight[0]);
  EXPECT_GE(r.cost, bound);
  EXPECT_LE(r.cost, 1.03 * bound);
  RecordProperty("J", std::to_string(r.cost));
  RecordProperty("tracking", std::to_string(r.tracking));
  std::printf("Δ = %g s: J = %.4f (%.4f × its lower bound), ∫(x0 - x_r)² = %.4f, max|u| = %.3g\n",
              GetParam() * options.tick, r.cost, r.cost / bound, r.tracking, r.max_abs_u);
}

// Observed every tick ("real time"): the paper's tracker did not reach the reference this way.
// Only finiteness is asserted; the figures are printed for the record.
TEST(ComparisonScenarioRealTimeTest, ObservedEveryTick) {
  ShippedController<VanDerPol> shipped("vdp-compare");
  sim::LoopOptions<1> options;
  options.sample_ticks = 1;
  options.references = kComparisonSteps;
  const auto r = sim::SimulateLoop(VanDerPol{}, shipped.m.setup.cost, shipped.controller,
                                   {1.0, 0.0}, options);
  ASSERT_TRUE(r.finite);
  std::printf("Δ = 1 tick: J = %.4f, ∫(x0 - x_r)² = %.4f, max|u| = %.3g; error before steps:",
              r.cost, r.tracking, r.max_abs_u);
  for (double next : {5.0, 10.0, 15.0, 20.0 + 1e-3}) std::printf(" %.4f", ErrorJustBefore(r, next));
  std::printf("\n");
}

// The generated float header in the same closed loop as the template double model: the plant
// trajectories agree to float precision, and both track.
TEST(GeneratedControllerHilTest, MatchesTheTemplateModelInClosedLoop) {
  ShippedController<VanDerPol> shipped("vdp-compare");
  const ControllerOptions<float, 2, 1> float_options(1e-3f);
  RecedingController<vdp_compare::Model> generated_controller(vdp_compare::Model{}, float_options);
  sim::LoopOptions<1> options;
  options.sample_ticks = 500;
  options.references = kComparisonSteps;
  const auto& cost = shipped.m.setup.cost;
  const auto a = sim::SimulateLoop(VanDerPol{}, cost, shipped.controller, {1.0, 0.0}, options);
  const auto b = sim::SimulateLoop(VanDerPol{}, cost, generated_controller, {1.0, 0.0}, options);
  ASSERT_TRUE(a.finite && b.finite);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.trace.size(); ++i)
    for (int j = 0; j < 2; ++j) worst = std::max(worst, std::abs(a.trace[i].x[j] - b.trace[i].x[j]));
  // Float rounding (eps 6e-8) enters the plant through the command, so the bound scales with
  // the largest command (the impulse-like move at each step): measured 4e-7 · max|u| with the
  // previous vdp-compare (3.2e-5 at |u| ≤ 81), 5.4e-7 · max|u| with its Dec-14 fine-tune and
  // 5.5e-7 · max|u| with the lm_blas one shipped since Dec 22 (1.86e-4 at |u| ≤ 338).
  EXPECT_LT(worst, 1e-6 * a.max_abs_u);
  EXPECT_NEAR(b.cost, a.cost, 1e-4 * a.cost);
  for (double next : {5.0, 10.0, 15.0, 20.0 + 1e-3})
    EXPECT_LE(MaxErrorBetween(b, next - 1.0, next), 0.02) << "before t = " << next;
  std::printf("generated float vs template double: max |Δx| = %.2e, J %.6f vs %.6f\n", worst,
              b.cost, a.cost);
}

// Issue #16: the bounded comparison controller (weights/vdp-compare-u20.json: the comparison's L
// plus (u − u_eq)²/100, u_eq = x_r the input that holds Van der Pol on its reference, |u| ≤ 20),
// the actuator limited to the bound its weights carry, on the comparison scenario from one tick
// to t_f. Beside it, today's remedy on the same cost: the unbounded vdp-compare told the same
// limits, clamping and re-planning from its model.
struct BoundedRun {
  sim::LoopResult<2, 1, 1> bounded, remedy;
};

BoundedRun RunBounded(int sample_ticks) {
  ShippedController<VanDerPol> bounded("vdp-compare-u20");
  EXPECT_TRUE(bounded.m.setup.box.Bounded(0));
  ShippedController<VanDerPol> unbounded("vdp-compare");
  RecedingController<ShippedController<VanDerPol>::Planner, VanDerPol> remedy(
      unbounded.planner, VanDerPol{}, bounded.TickHold());
  const auto options = testing::ComparisonLoop(20.0, sample_ticks);
  const auto& cost = bounded.m.setup.cost;
  return {sim::SimulateLoop(VanDerPol{}, cost, bounded.controller, testing::kComparisonStart, options),
          sim::SimulateLoop(VanDerPol{}, cost, remedy, testing::kComparisonStart, options)};
}

class BoundedComparisonTest : public ::testing::TestWithParam<int> {};

TEST_P(BoundedComparisonTest, TracksWithinTheBoundAheadOfTheClampedController) {
  const BoundedRun r = RunBounded(GetParam());
  ASSERT_TRUE(r.bounded.finite && r.remedy.finite);
  EXPECT_LE(r.bounded.max_abs_u, 20.0);
  // Settled over the last second before each step, at every sampling period: a bounded plan's
  // opening move lasts long enough for re-planning every tick to converge, and with the control
  // measured from u_eq holding the reference costs nothing, so no plan keeps an offset (with
  // u²/100 the exact optimum itself stayed 0.010 off x_r = 1 at Δ = 0.5 s). Measured just
  // before the steps: up to 3.3e-3 every tick, 3.6e-3 at 0.5 s, 1.9e-4 at t_f.
  for (double next : {5.0, 10.0, 15.0, 20.0 + 1e-3})
    EXPECT_LE(MaxErrorBetween(r.bounded, next - 1.0, next), 0.01) << "before t = " << next;
  // The clamped unbounded controller tracks as fast as the bound lets it and pays for it in
  // u²/100: the bounded optimum is cheaper on the problem both run.
  EXPECT_LT(r.bounded.cost, r.remedy.cost);
  // Part 2 of issue #16: at an observation that keeps the reference the command moves by at most
  // 1 % of the bound, at every period (measured: 0.069 every tick, 0.111 at 0.5 s, 0.19 at t_f).
  double max_jump = 0.0;
  for (double j : r.bounded.observation_jumps) max_jump = std::max(max_jump, j);
  EXPECT_FALSE(r.bounded.observation_jumps.empty());
  EXPECT_LE(max_jump, 0.01 * 20.0);
  RecordProperty("J", std::to_string(r.bounded.cost));
  RecordProperty("max_observation_jump", std::to_string(max_jump));
  std::printf("Δ = %d ticks: bounded J = %.5f (clamped vdp-compare %.5f), max|u| = %.3g, "
              "max command jump at observations %.3g; error before steps:",
              GetParam(), r.bounded.cost, r.remedy.cost, r.bounded.max_abs_u, max_jump);
  for (double next : {5.0, 10.0, 15.0, 20.0 + 1e-3}) std::printf(" %.2e", ErrorJustBefore(r.bounded, next));
  std::printf("\n");
}

// Part 2 of issue #16 observed every tick: a new plan continues the last one,
// so the command moves by less than 1 % of the bound at every observation.
TEST(BoundedComparisonRealTimeTest, CommandsAreSmoothAcrossObservations) {
  const BoundedRun r = RunBounded(1);
  ASSERT_GT(r.bounded.observation_jumps.size(), 19000u);
  for (double j : r.bounded.observation_jumps) ASSERT_LE(j, 0.01 * 20.0);
}

// The generated float header of the bounded controller, its bound taken from the header's own
// kControlMin/kControlMax, in the same closed loop as the template double model.
TEST(GeneratedControllerHilTest, BoundedHeaderMatchesTheTemplateModelInClosedLoop) {
  const ControllerOptions<float, 2, 1> float_options(1e-3f);
  RecedingController<vdp_compare_u20::Model> generated(vdp_compare_u20::Model{}, float_options);
  ASSERT_EQ(vdp_compare_u20::Model{}.ControlMax()[0], 20.0f);
  ShippedController<VanDerPol> shipped("vdp-compare-u20");
  const auto options = testing::ComparisonLoop(20.0, 500);
  const auto& cost = shipped.m.setup.cost;
  const auto a = sim::SimulateLoop(VanDerPol{}, cost, shipped.controller, testing::kComparisonStart, options);
  const auto b = sim::SimulateLoop(VanDerPol{}, cost, generated, testing::kComparisonStart, options);
  ASSERT_TRUE(a.finite && b.finite);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.trace.size(); ++i)
    for (int j = 0; j < 2; ++j) worst = std::max(worst, std::abs(a.trace[i].x[j] - b.trace[i].x[j]));
  EXPECT_LE(b.max_abs_u, 20.0);
  // As for the unbounded header: float rounding enters through the command.
  EXPECT_LT(worst, 1e-6 * a.max_abs_u);
  EXPECT_NEAR(b.cost, a.cost, 1e-4 * a.cost);
  std::printf("bounded header, generated float vs template double: max |Δx| = %.2e, J %.6f vs %.6f\n",
              worst, b.cost, a.cost);
}

// Issue #16, part 3: the bounded tracker (weights/vdp-tracker-u20.json: L = (q − x_r)² +
// (u − u_eq)²/100 with u_eq = x_r the input that holds Van der Pol on its reference, |u| ≤ 20,
// t_f = 5 s) on Fig. 9's schedule, observed every tick: it settles on each reference, which
// the unbounded tracker of the paper does not (final error 0.127 there).
TEST(BoundedTrackerHilTest, SettlesWhenObservedEveryTick) {
  ShippedController<VanDerPol> tracker("vdp-tracker-u20");
  ASSERT_TRUE(tracker.m.setup.box.Bounded(0));
  ASSERT_FALSE(tracker.m.setup.cost.control_origin.empty());
  sim::LoopOptions<1> options;
  options.duration = 30.0;
  options.sample_ticks = 1;
  options.references = {{0.0, {1.0}}, {10.0, {-0.5}}, {20.0, {0.5}}};
  const auto r = sim::SimulateLoop(VanDerPol{}, tracker.m.setup.cost, tracker.controller,
                                   {0.0, 0.0}, options);
  ASSERT_TRUE(r.finite);
  EXPECT_LE(r.max_abs_u, 20.0);
  // The bar: final error <= 1e-3 at the end of the schedule (10 s after the last step).
  EXPECT_LE(ErrorJustBefore(r, 30.0 + 1e-3), 1e-3);
  // Settled to the same over the last second before each step: re-planning every tick, the loop
  // rests where the plan's opening control equals the plant's equilibrium input, which the
  // fine-tune on points near rest made the reference itself (measured: 2.6e-4, 4.6e-6, 2.9e-4
  // just before the steps; the base weights, trained without those points: 6e-3, 8e-4, 8e-3).
  for (double next : {10.0, 20.0, 30.0 + 1e-3})
    EXPECT_LE(MaxErrorBetween(r, next - 1.0, next), 1e-3) << "before t = " << next;
  std::printf("bounded tracker every tick: J = %.5f, max|u| = %.3g, error before steps:", r.cost,
              r.max_abs_u);
  for (double next : {10.0, 20.0, 30.0 + 1e-3}) std::printf(" %.2e", ErrorJustBefore(r, next));
  std::printf("\n");
}

INSTANTIATE_TEST_SUITE_P(SamplingPeriods, BoundedComparisonTest,
                         ::testing::Values(1 /* every tick */, 500 /* 0.5 s */, 2500 /* t_f */),
                         [](const auto& info) { return "ticks" + std::to_string(info.param); });

INSTANTIATE_TEST_SUITE_P(SamplingPeriods, ComparisonScenarioTest,
                         ::testing::Values(500 /* 0.5 s */, 2500 /* t_f */),
                         [](const auto& info) { return "ticks" + std::to_string(info.param); });

}  // namespace
}  // namespace hion
