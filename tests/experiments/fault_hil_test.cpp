// Fault-injection HIL (issue #6): the shipped comparison controller (vdp-compare, as hion-sim's
// "hion" kind builds it) in the paper's comparison scenario — Van der Pol μ = 1 from (1, 0),
// x_r 0 → −0.5 (5 s) → 0.75 (10 s) → 1.0 (15 s), Δ = 0.5 s, 1 kHz tick, plant RK4 at 0.1 ms — under
// the sensor and actuator faults of hion/sim/faults.h, one at a time and combined.
//
// Every case asserts: a finite command at every tick, the loop runs to t = 20 s, tracking before
// the reference steps after the fault (recovery), and bounded degradation of J and ∫(x₀ − x_r)²
// against the fault-free run of the same code, computed here. The degradation bounds are the
// ratios measured with this code (printed by the test; the table is examples/experiments/FAULTS.md)
// times a margin, written next to each case: 1.25 for the cases where the controller copes (the
// realisation is seeded, the margin absorbs libm and compiler differences in the noise and the
// plant), 1.5 for the cases that knock the loop far off the reference (there the excursion is
// large and sensitive to small differences). Two fault families break the loop while they last
// unless the runtime's remedies are used — an observation delay stamped with its measurement time
// and actuator limits the controller is not told (the plans start with a velocity jump, |u| up to
// ~330 for a few ms, that the plant then never gets); those cases apply the fault in a window
// [0, 7.5 s) and assert recovery after it, and that from the first step after the window the
// loop is within 3 % of the calculus-of-variations infimum from its own state there (a bound
// from the problem; the degradation ratios of the whole run, 30–120× for these cases, are
// regression guards on measured values). The remedies (rebasing late observations, re-planning
// from the plant model after a clamped command) have their own tests below, over the whole run.
//
// The sensor model itself is checked against an oracle plant (double integrator coasting at unit
// speed, so that the position is the time): delay and stamps, jitter, dropout rate, noise
// statistics, NaN bursts; and the scenario reader's "faults" block, the training box of the "hion"
// kind (kStatusOutOfDistribution) and the metrics hion-sim writes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hion/cost.h"
#include "hion/experiments/controller_kinds.h"
#include "hion/experiments/experiment.h"
#include "hion/sim/faults.h"
#include "hion/experiments/scenario.h"
#include "hion/systems/double_integrator.h"
#include "hion/systems/van_der_pol.h"

#include "comparison_scenario.h"

namespace hion::experiments {
namespace {

using testing::ErrorJustBefore;
using testing::kComparisonSteps;

using Json = nlohmann::json;

/// The comparison scenario as a scenario document (hion kind, Δ = 0.5 s, 20 s).
Json ComparisonScenario() {
  return Json::parse(R"({
    "format": "hion-scenario", "version": 1, "name": "fault-hil", "mode": "closed-loop",
    "plant": {"system": "van_der_pol", "constants": {"mu": 1.0}},
    "initial_state": [1.0, 0.0], "duration": 20.0,
    "references": [[0.0, 0.0], [5.0, -0.5], [10.0, 0.75], [15.0, 1.0]],
    "cost": {"referenced": [0], "state_weight": [0.0, 0.1], "error_weight": [1.0], "control_weight": [0.0]},
    "controller": {"kind": "hion", "weights": "weights/vdp-compare.json"},
    "timing": {"tick": 0.001, "plant_substeps": 10, "sampling_period": 0.5}
  })");
}

const RunSpec& ComparisonRun() {
  static const RunSpec run = [] {
    Scenario scenario;
    std::string error;
    EXPECT_TRUE(ParseScenario(ComparisonScenario(), "fault-hil", ".", &scenario, &error)) << error;
    return scenario.runs.at(0);
  }();
  return run;
}

/// The "hion" kind of hion-sim, built from the shipped weights as hion-sim builds it.
ControllerBuild<VanDerPol> BuildHion(const RunSpec& run = ComparisonRun()) {
  const ControllerContext<VanDerPol> context{run, VanDerPol{}, ".", HION_SOURCE_DIR, ""};
  return MakeHion<VanDerPol>(context);
}

sim::LoopOptions<1> ComparisonOptions() { return testing::ComparisonLoop(); }

using ComparisonResult = sim::FaultyLoopResult<2, 1, 1>;

/// The comparison scenario with a fresh controller under `faults`.
ComparisonResult RunComparison(const sim::FaultSpec& faults) {
  ControllerBuild<VanDerPol> build = BuildHion();
  return sim::SimulateWithFaults(VanDerPol{}, *build.cost, *build.controller, {1.0, 0.0},
                            ComparisonOptions(), faults);
}

/// The fault-free run, once.
const ComparisonResult& Baseline() {
  static const ComparisonResult baseline = RunComparison(sim::FaultSpec());
  return baseline;
}

TEST(FaultHilTest, FaultFreeBaselineTracks) {
  const auto& r = Baseline().loop;
  ASSERT_TRUE(r.finite);
  for (double next : {5.0, 10.0, 15.0, 20.0 + 1e-3}) EXPECT_LE(ErrorJustBefore(r, next), 0.02);
  std::printf("fault-free: J = %.6f, ∫e² = %.6f, max|u| = %.4g\n", r.cost, r.tracking, r.max_abs_u);
}

// The sensor path (loop schedule off, the sensor keeping it) with a fault that cannot act — an
// actuator limit no command reaches — is the plain loop, command for command: the faults add
// nothing of their own.
TEST(FaultHilTest, InertFaultsReproduceThePlainLoopExactly) {
  ControllerBuild<VanDerPol> build = BuildHion();
  const auto plain = sim::SimulateLoop(VanDerPol{}, *build.cost, *build.controller, {1.0, 0.0}, ComparisonOptions());
  sim::FaultSpec inert;
  inert.saturation = 1e9;
  ASSERT_TRUE(inert.Any());
  const auto faulty = RunComparison(inert);
  ASSERT_EQ(plain.trace.size(), faulty.loop.trace.size());
  for (std::size_t k = 0; k < plain.trace.size(); ++k) {
    ASSERT_EQ(plain.trace[k].u[0], faulty.loop.trace[k].u[0]) << "tick " << k;
    ASSERT_EQ(plain.trace[k].observed, faulty.loop.trace[k].observed) << "tick " << k;
  }
  EXPECT_EQ(plain.cost, faulty.loop.cost);
  EXPECT_EQ(Baseline().loop.cost, plain.cost);
  EXPECT_EQ(faulty.counts.scheduled, 41);
  EXPECT_EQ(faulty.counts.saturated_ticks, 0);
}

/// One fault case of the comparison scenario and its measured bounds.
struct FaultCase {
  std::string name;
  sim::FaultSpec faults;
  /// Reference steps (and the end, 20 s) before which |x₀ − x_r| must be ≤ recovery_bound.
  std::vector<double> recovered_before;
  double recovery_bound;
  double max_cost_ratio;      ///< J / J_fault-free
  double max_tracking_ratio;  ///< ∫e² / ∫e²_fault-free
};

std::ostream& operator<<(std::ostream& os, const FaultCase& c) { return os << c.name; }

sim::FaultSpec Spec(double noise, double delay, double dropout, double jitter, double saturation,
               double nan_from = 0.0, double nan_until = 0.0) {
  sim::FaultSpec s;
  s.noise_sigma = noise;
  s.delay = delay;
  s.dropout = dropout;
  s.jitter = jitter;
  s.saturation = saturation;
  s.nan_from = nan_from;
  s.nan_until = nan_until;
  return s;
}

sim::FaultSpec Arrival(sim::FaultSpec s) {
  s.delay_stamp = sim::DelayStamp::kArrival;
  return s;
}

sim::FaultSpec Window(sim::FaultSpec s, double from, double until) {
  s.active_from = from;
  s.active_until = until;
  return s;
}

constexpr double kInf = std::numeric_limits<double>::infinity();
const std::vector<double> kEverySettledStep = {5.0, 10.0, 15.0, 20.0 + 1e-3};
const std::vector<double> kAfterTheWindow = {10.0, 15.0, 20.0 + 1e-3};

// Measured ratios (J, ∫e²) and the worst error before a step are in the comments, for the
// shipped vdp-compare of commit 3f5bec6 ("a"), its retrain of Dec 14 ("b", fault-free J 0.932,
// max |u| 184.5), b's fine-tune ("c", fault-free J 0.922, max |u| 333.5) and the lm_blas
// controller trained from scratch on Dec 22 ("d", fault-free J 0.922, max |u| 338.4); the bounds
// are the largest times the margin of the file comment. Recovery
// bounds: 0.02 (hil_test's bar) without noise; with noise σ the plan starts from a state that is
// off by the noise, so the error just before a step is of the order of the last observation's
// error: 0.02 + 3σ.
const FaultCase kCases[] = {
    // σ = 0.05: J a 1.074 / b 1.083 / c 1.084 / d 1.084, ∫e² 0.983 / 0.972 / 0.970 / 0.969, worst
    // error 0.070 / 0.071 / 0.071 / 0.071.
    {"noise_0_05", Spec(0.05, 0, 0, 0, kInf), kEverySettledStep, 0.02 + 3 * 0.05, 1.084 * 1.25, 1.25},
    // 20 %: 8 of 41 observations lost; J and ∫e² 1.000 (a, b, c and d).
    {"dropout_20", Spec(0, 0, 0.2, 0, kInf), kEverySettledStep, 0.02, 1.25, 1.25},
    // ±100 ms: J 1.066 / 1.069 / 1.070 / 1.070, ∫e² 1.124 / 1.134 / 1.135 / 1.137.
    {"jitter_100ms", Spec(0, 0, 0, 0.1, kInf), kEverySettledStep, 0.02, 1.070 * 1.25, 1.137 * 1.25},
    // 4 s of NaN readings after the step at 5 s (8 observations rejected): J 1.000 — the plan
    // recedes on its own prediction, which is exact for a perfect model.
    {"nan_burst_4s", Spec(0, 0, 0, 0, kInf, 5.2, 9.2), kEverySettledStep, 0.02, 1.25, 1.25},
    // 50 ms stamped with the arrival time: the plan starts from a 50 ms old state at t̂ = 0:
    // J 1.006 / 1.005 / 1.005 / 1.004, ∫e² 1.019 / 1.018 / 1.017 / 1.016.
    {"delay_50ms_arrival_stamp", Arrival(Spec(0, 0.05, 0, 0, kInf)), kEverySettledStep, 0.02, 1.25, 1.25},
    // The sensor faults at once (σ 0.02, 50 ms stamped on arrival, 20 %, ±50 ms, NaN [5.2, 6.2)),
    // no actuator limit: J b 5.38 / c 6.37 / d 6.32, ∫e² 5.18 / 6.13 / 6.01, worst error 0.030 (b,
    // c and d; each alone costs ≤ 8 %; together
    // a noisy, late and jittered observation now and then lands where the plan's opening jump
    // matters, hence the larger margin).
    {"combined_sensor_faults", Arrival(Spec(0.02, 0.05, 0.2, 0.05, kInf, 5.2, 6.2)), kEverySettledStep,
     0.02 + 3 * 0.02, 6.37 * 1.5, 6.13 * 1.5},
    // The loop-breaking faults, applied over [0, 7.5 s) only: recovery by 10 s is asserted. Their
    // degradation depends on the size of the plans' opening jump, so on the weights.
    // |u| ≤ 40: a applies it for the whole run with J 1.179; b (opening |u| 184) breaks: J 147
    // over the whole run; windowed: J b 83.5 / c 88.3 / d 88.6, ∫e² 153 / 166 / 166.9.
    {"saturation_40", Window(Spec(0, 0, 0, 0, 40), 0, 7.5), kAfterTheWindow, 0.02, 88.6 * 1.5, 166.9 * 1.5},
    // 10 ms stamped with the measurement time: J a 1.175 / b 13.39 / c 30.0 / d 31.7, ∫e² 1.322 /
    // 22.27 / 53.2 / 56.5.
    {"delay_10ms_measurement_stamp", Window(Spec(0, 0.01, 0, 0, kInf), 0, 7.5), kAfterTheWindow, 0.02,
     31.7 * 1.5, 56.5 * 1.5},
    // 50 ms stamped with the measurement time: J 51.0 / 76.9 / 60.4 / 70.6, ∫e² 69.3 / 138.3 /
    // 109.3 / 129.6 (over the whole
    // run the plant diverges).
    {"delay_50ms_measurement_stamp", Window(Spec(0, 0.05, 0, 0, kInf), 0, 7.5), kAfterTheWindow, 0.02,
     76.9 * 1.5, 138.3 * 1.5},
    // |u| ≤ 10: J 76.2 / 98.0 / 96.7 / 99.7, ∫e² 127 / 182 / 183.1 / 188.8.
    {"saturation_10", Window(Spec(0, 0, 0, 0, 10), 0, 7.5), kAfterTheWindow, 0.02, 99.7 * 1.5, 188.8 * 1.5},
    // Everything at its issue level: σ 0.05, 50 ms (measurement stamp), 20 %, ±50 ms, |u| ≤ 20,
    // NaN [5.2, 6.2): J 98.8 / 123.8 / 113.7 / 115.0, ∫e² 166 / 230 / 215 / 217.9.
    {"combined_severe", Window(Spec(0.05, 0.05, 0.2, 0.05, 20, 5.2, 6.2), 0, 7.5), kAfterTheWindow, 0.02,
     123.8 * 1.5, 230.0 * 1.5},
};

// The remedy for a delay stamped with its measurement time: the "hion" kind with
// late_observations = "rebase" (ControllerOptions::rebase_late_observations) moves each late
// observation to the first command after it by the running plan, so the new plan's opening move
// reaches the actuator. Measured over the whole run: J / J_fault-free 1.0000 at 10, 20 and 50 ms
// (without it ×24, ×72, ×175; examples/experiments/FAULTS.md). Bound: 1 % on J.
TEST(FaultHilTest, RebasedLateObservationsRemoveTheDelayPenalty) {
  RunSpec run = ComparisonRun();
  run.controller["late_observations"] = "rebase";
  for (const double delay : {0.01, 0.05}) {
    ControllerBuild<VanDerPol> build = BuildHion(run);
    sim::FaultSpec faults;
    faults.delay = delay;
    const auto result = sim::SimulateWithFaults(VanDerPol{}, *build.cost, *build.controller, {1.0, 0.0},
                                           ComparisonOptions(), faults);
    ASSERT_TRUE(result.loop.finite) << delay;
    EXPECT_LE(result.loop.cost, 1.01 * Baseline().loop.cost) << delay;
    for (double next : {5.0, 10.0, 15.0, 20.0 + 1e-3}) EXPECT_LE(ErrorJustBefore(result.loop, next), 0.02);
    int rebased = 0;
    for (const auto& s : result.loop.trace) rebased += (s.status & kStatusLateObservation) != 0;
    EXPECT_EQ(rebased, 40) << delay;  // 40 of 41 arrive late (the sensor has no history before t = 0)
  }
}

// The remedy for actuator limits: the "hion" kind told the limits (actuator_limits) with
// saturated_commands = "replan-from-model" (ControllerOptions::replan_when_saturated, the weights'
// own system as the plant model) re-plans from the model's prediction after every clamped
// command. Measured over the whole run (J / J_fault-free, ∫e² ratio; weights b, then c of the
// table above, d ×1.067 / ×1.194, ×1.255 / ×1.672, ×1.476 / ×2.036, ×2.001 / ×2.303):
// |u| ≤ 40 ×1.056 / ×1.156, c ×1.067 / ×1.191; |u| ≤ 10 ×1.242 / ×1.616, c ×1.256 /
// ×1.654; |u| ≤ 5 ×1.466 / ×1.974, c ×1.496 / ×2.025 (without it b ×147, ×186, ×143; SLMPC at
// |u| ≤ 5: J 1.69, above Hion's 1.38). All faults at their issue level (σ 0.05, 50 ms stamped
// with the measurement time, 20 %, ±50 ms, |u| ≤ 20, NaN [5.2, 6.2)) with both remedies:
// J ×1.981 / c ×2.000, ∫e² ×2.236 / c ×2.297 (without them b ×239). Bounds: the larger ×1.25.
TEST(FaultHilTest, SaturationAwareReplanningBoundsTheActuatorLimitPenalty) {
  struct Case {
    double limit;
    sim::FaultSpec faults;
    double cost_ratio, tracking_ratio, recovery_bound;
  };
  const Case cases[] = {
      {40, Spec(0, 0, 0, 0, 40), 1.067, 1.194, 0.02},
      {10, Spec(0, 0, 0, 0, 10), 1.256, 1.672, 0.02},
      {5, Spec(0, 0, 0, 0, 5), 1.496, 2.036, 0.02},
      {20, Spec(0.05, 0.05, 0.2, 0.05, 20, 5.2, 6.2), 2.001, 2.303, 0.02 + 3 * 0.05},
  };
  const auto& base = Baseline().loop;
  for (const Case& c : cases) {
    RunSpec run = ComparisonRun();
    run.controller["actuator_limits"] = {{"u_min", {-c.limit}}, {"u_max", {c.limit}}};
    run.controller["saturated_commands"] = "replan-from-model";
    run.controller["late_observations"] = "rebase";
    ControllerBuild<VanDerPol> build = BuildHion(run);
    const auto result = sim::SimulateWithFaults(VanDerPol{}, *build.cost, *build.controller, {1.0, 0.0},
                                           ComparisonOptions(), c.faults);
    const auto& r = result.loop;
    for (const auto& s : r.trace) ASSERT_TRUE(std::isfinite(s.u[0])) << "t = " << s.t;
    ASSERT_TRUE(r.finite) << c.limit;
    ASSERT_EQ(r.trace.size(), base.trace.size());
    EXPECT_LE(r.max_abs_u, c.limit);
    for (double next : {5.0, 10.0, 15.0, 20.0 + 1e-3})
      EXPECT_LE(ErrorJustBefore(r, next), c.recovery_bound) << c.limit << " before t = " << next;
    long replans = 0, clamped = 0;
    for (const auto& s : r.trace) {
      clamped += (s.status & kStatusSaturated) != 0;
      replans += (s.status & kStatusSaturated) && (s.status & kStatusReplanned);
    }
    EXPECT_GT(clamped, 0) << c.limit;
    EXPECT_EQ(replans, clamped) << c.limit;  // every clamped command re-plans
    const double cost_ratio = r.cost / base.cost, tracking_ratio = r.tracking / base.tracking;
    std::printf("told |u| <= %-4g J = %.5g (x%.4g), ∫e² = %.5g (x%.4g), clamped ticks %ld\n", c.limit,
                r.cost, cost_ratio, r.tracking, tracking_ratio, clamped);
    EXPECT_LE(cost_ratio, 1.25 * c.cost_ratio) << c.limit;
    EXPECT_LE(tracking_ratio, 1.25 * c.tracking_ratio) << c.limit;
  }
}

/// ∫ L dt over the ticks from `from` on, by the rectangle rule on the 1 ms trace (the same rule
/// for every run, so their ratio is exact to the rule's shared error).
template <class Result, class Cost>
double CostFrom(const Result& r, const Cost& cost, double from) {
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < r.trace.size(); ++k) {
    const auto& s = r.trace[k];
    if (s.t < from - 1e-9) continue;
    sum += cost(s.t, s.x, s.x_r, s.u) * (r.trace[k + 1].t - s.t);
  }
  return sum;
}

class FaultCaseTest : public ::testing::TestWithParam<FaultCase> {};

TEST_P(FaultCaseTest, FiniteToTheEndRecoversBoundedDegradation) {
  const FaultCase& c = GetParam();
  const auto& base = Baseline().loop;
  const auto result = RunComparison(c.faults);
  const auto& r = result.loop;
  // No non-finite command, at any tick, and the loop ran to the end.
  for (const auto& s : r.trace) ASSERT_TRUE(std::isfinite(s.u[0])) << "t = " << s.t;
  ASSERT_TRUE(r.finite);
  ASSERT_EQ(r.trace.size(), base.trace.size());
  EXPECT_DOUBLE_EQ(r.trace.back().t, 20.0);
  double worst = 0.0;
  for (double next : c.recovered_before) {
    const double e = ErrorJustBefore(r, next);
    worst = std::max(worst, e);
    EXPECT_LE(e, c.recovery_bound) << "before t = " << next;
  }
  const double cost_ratio = r.cost / base.cost, tracking_ratio = r.tracking / base.tracking;
  std::printf("%-30s J = %.5g (×%.4g), ∫e² = %.5g (×%.4g), max|u| = %.4g, worst error %.3g; "
              "scheduled %d, delivered %d, dropped %d, NaN %d, delayed %d, jittered %d, saturated %ld ticks\n",
              c.name.c_str(), r.cost, cost_ratio, r.tracking, tracking_ratio, r.max_abs_u, worst,
              result.counts.scheduled, result.counts.delivered, result.counts.dropped, result.counts.nan,
              result.counts.delayed, result.counts.jittered, result.counts.saturated_ticks);
  EXPECT_LE(cost_ratio, c.max_cost_ratio);
  EXPECT_LE(tracking_ratio, c.max_tracking_ratio);
  // The windowed cases: not only back near the reference, but as cheap as an optimal controller
  // can be from there. From the first step after the window, J is bounded below by the calculus
  // of variations from the run's own errors at the steps (testing::TrackingLowerBound) and, for
  // a recovered Hion, above by 1.03 times that (hil_test's bar; fault-free 1.014): a bound from
  // the problem, not from an earlier run of this code.
  const auto cost = *BuildHion().cost;
  // No fault makes a loop cheaper than the infimum from its own errors at the steps.
  EXPECT_GE(r.cost, testing::TrackingLowerBound(r, ComparisonOptions().references, 20.0,
                                                cost.state_weight[1], cost.error_weight[0]));
  if (c.faults.active_until < c.recovered_before.front()) {
    const double from = c.recovered_before.front();
    std::vector<sim::ReferenceStep<1>> steps;
    for (const auto& step : ComparisonOptions().references)
      if (step.time >= from - 1e-9) steps.push_back(step);
    const double after = CostFrom(r, cost, from);
    const double bound = testing::TrackingLowerBound(r, steps, 20.0, cost.state_weight[1],
                                                     cost.error_weight[0]);
    std::printf("%-30s J from %g s = %.5g, %.4g × its lower bound\n", c.name.c_str(), from, after,
                after / bound);
    EXPECT_GE(after, bound * (1 - 1e-3)) << "from t = " << from;
    EXPECT_LE(after, 1.03 * bound) << "from t = " << from;
  }
  RecordProperty("cost_ratio", std::to_string(cost_ratio));
  RecordProperty("tracking_ratio", std::to_string(tracking_ratio));
}

INSTANTIATE_TEST_SUITE_P(ComparisonScenario, FaultCaseTest, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<FaultCase>& info) { return info.param.name; });

// NaN readings reach the controller, which rejects each of them (kStatusRejectedObservation) and
// keeps commanding finitely from the last valid plan; the others are accepted.
TEST(FaultHilTest, NanBurstIsRejectedObservationByObservation) {
  const sim::FaultSpec faults = Spec(0, 0, 0, 0, kInf, 5.2, 7.2);  // samples at 5.5, 6.0, 6.5, 7.0
  const auto result = RunComparison(faults);
  int rejected = 0;
  for (const auto& s : result.loop.trace) {
    ASSERT_TRUE(std::isfinite(s.u[0])) << "t = " << s.t;
    const bool in_burst = s.t >= 5.2 && s.t < 7.2;
    if (s.observed) {
      EXPECT_EQ((s.status & kStatusRejectedObservation) != 0, in_burst) << "t = " << s.t;
      rejected += in_burst;
    } else {
      EXPECT_EQ(s.status & kStatusRejectedObservation, 0u) << "t = " << s.t;
    }
  }
  EXPECT_EQ(rejected, 4);
  EXPECT_EQ(result.counts.nan, 4);
  EXPECT_EQ(result.counts.delivered, 41);
}

// A plant-side actuator limit: every applied (recorded) command is within it, the controller is
// not told (no kStatusSaturated), and the clamped ticks are counted.
TEST(FaultHilTest, SaturationIsAppliedOnThePlantSide) {
  const auto result = RunComparison(Spec(0, 0, 0, 0, 20));
  long clamped = 0;
  for (const auto& s : result.loop.trace) {
    EXPECT_LE(std::abs(s.u[0]), 20.0) << "t = " << s.t;
    EXPECT_EQ(s.status & kStatusSaturated, 0u);
    clamped += std::abs(s.u[0]) == 20.0;
  }
  EXPECT_GT(result.counts.saturated_ticks, 0);
  EXPECT_EQ(result.counts.saturated_ticks, clamped);
}

// Same spec, same run; another seed, another realisation. Each fault has its own random stream:
// the dropout pattern does not change when noise and jitter are switched on.
TEST(FaultHilTest, SeededStreamsAreDeterministicAndIndependent) {
  const sim::FaultSpec noisy = Spec(0.02, 0, 0.2, 0, kInf);
  const auto a = RunComparison(noisy), b = RunComparison(noisy);
  EXPECT_EQ(a.loop.cost, b.loop.cost);
  sim::FaultSpec other = noisy;
  other.seed = 2;
  EXPECT_NE(RunComparison(other).loop.cost, a.loop.cost);
  const auto dropout_only = RunComparison(Spec(0, 0, 0.2, 0, kInf));
  ASSERT_EQ(dropout_only.loop.trace.size(), a.loop.trace.size());
  for (std::size_t k = 0; k < a.loop.trace.size(); ++k)
    ASSERT_EQ(a.loop.trace[k].observed, dropout_only.loop.trace[k].observed) << "tick " << k;
  EXPECT_EQ(a.counts.dropped, dropout_only.counts.dropped);
}

// ---------------------------------------------------------------------------------------------
// The sensor model against an oracle: a double integrator coasting at unit speed from (0, 1)
// with no control, so that the measured position is the measurement time (RK4 is exact here).

/// Records every observation the controller gets; commands 0.
struct RecordingController : ControllerTypes<double, 2, 1, 1> {
  struct Observation {
    std::array<double, 2> x;
    double stamp;
  };
  std::vector<Observation> observations;
  std::uint32_t Observe(const std::array<double, 2>& x, double t) {
    observations.push_back({x, t});
    return kStatusOk;
  }
  std::uint32_t SetReference(const std::array<double, 1>&, double) { return kStatusOk; }
  std::uint32_t Command(double, std::array<double, 1>* u) {
    (*u)[0] = 0.0;
    return kStatusOk;
  }
  std::uint32_t Predict(double, std::array<double, 2>* x, std::array<double, 1>* u) {
    x->fill(0.0);
    (*u)[0] = 0.0;
    return kStatusOk;
  }
};

struct Coasting {
  RecordingController controller;
  sim::FaultyLoopResult<2, 1, 1> result;
};

Coasting Coast(const sim::FaultSpec& faults, double duration = 10.0, int sample_ticks = 100) {
  Coasting c;
  sim::LoopOptions<1> options;
  options.duration = duration;
  options.sample_ticks = sample_ticks;
  options.plant_substeps = 1;
  options.references = {{0.0, {0.0}}};
  QuadraticCost<2, 1, 1> cost;
  cost.referenced[0] = 0;
  c.result = sim::SimulateWithFaults(DoubleIntegrator{}, cost, c.controller, {0.0, 1.0}, options, faults);
  return c;
}

/// The arrival times (ticks the loop marked observed).
std::vector<double> ArrivalTimes(const Coasting& c) {
  std::vector<double> times;
  for (const auto& s : c.result.loop.trace)
    if (s.observed) times.push_back(s.t);
  return times;
}

TEST(FaultySensorTest, DelayDeliversTheStateMeasuredEarlierWithItsStamp) {
  for (const sim::DelayStamp stamp : {sim::DelayStamp::kMeasurement, sim::DelayStamp::kArrival}) {
    sim::FaultSpec faults;
    faults.delay = 0.05;
    faults.delay_stamp = stamp;
    const Coasting c = Coast(faults);
    const auto arrivals = ArrivalTimes(c);
    ASSERT_EQ(c.controller.observations.size(), 101u);
    for (std::size_t n = 0; n < arrivals.size(); ++n) {
      const double arrival = arrivals[n];
      EXPECT_NEAR(arrival, 0.1 * n, 1e-9);  // delivered on the nominal schedule
      const double measured_at = std::max(0.0, arrival - 0.05);  // nothing older than t = 0
      EXPECT_NEAR(c.controller.observations[n].x[0], measured_at, 1e-9) << n;
      EXPECT_NEAR(c.controller.observations[n].stamp, stamp == sim::DelayStamp::kMeasurement ? measured_at : arrival,
                  1e-12) << n;
    }
    EXPECT_EQ(c.result.counts.delayed, 100);
  }
}

TEST(FaultySensorTest, JitteredObservationsAreTakenWithinTheJitterAndStampedTruly) {
  sim::FaultSpec faults;
  faults.jitter = 0.02;  // ±20 ticks around every 100
  const Coasting c = Coast(faults, 10.05);  // the last one, due at 10 s ± 0.02, arrives in the run
  const auto arrivals = ArrivalTimes(c);
  ASSERT_EQ(arrivals.size(), 101u);
  int off_grid = 0;
  for (std::size_t n = 0; n < arrivals.size(); ++n) {
    EXPECT_LE(std::abs(arrivals[n] - 0.1 * n), 0.02 + 1e-9) << n;
    EXPECT_NEAR(c.controller.observations[n].x[0], arrivals[n], 1e-9);
    EXPECT_NEAR(c.controller.observations[n].stamp, arrivals[n], 1e-12);
    off_grid += std::abs(arrivals[n] - 0.1 * n) > 1e-9;
  }
  EXPECT_GT(off_grid, 80);  // each offset is one of 41 ticks, 40 of them off the grid
  EXPECT_EQ(off_grid, c.result.counts.jittered);
}

TEST(FaultySensorTest, DropoutLosesTheGivenFraction) {
  sim::FaultSpec faults;
  faults.dropout = 0.2;
  const Coasting c = Coast(faults, 200.0, 50);  // 4001 scheduled observations
  const double n = c.result.counts.scheduled;
  ASSERT_EQ(n, 4001);
  EXPECT_EQ(c.result.counts.delivered + c.result.counts.dropped, 4001);
  EXPECT_EQ(static_cast<int>(c.controller.observations.size()), c.result.counts.delivered);
  // Binomial(4001, 0.2): standard deviation 0.0063 of the fraction; 5 of them.
  EXPECT_NEAR(c.result.counts.dropped / n, 0.2, 5 * std::sqrt(0.2 * 0.8 / n));
}

TEST(FaultySensorTest, NoiseHasTheGivenDeviation) {
  sim::FaultSpec faults;
  faults.noise_sigma = 0.05;
  const Coasting c = Coast(faults, 200.0, 50);
  double sum = 0.0, sum2 = 0.0;
  int count = 0;
  for (const auto& o : c.controller.observations) {
    for (double e : {o.x[0] - o.stamp, o.x[1] - 1.0}) {
      sum += e;
      sum2 += e * e;
      ++count;
    }
  }
  const double mean = sum / count, deviation = std::sqrt(sum2 / count - mean * mean);
  // 8002 draws: the mean within 5 standard errors, the deviation within 5 % (≈ 6 of its own
  // standard errors, σ/√(2n)).
  EXPECT_NEAR(mean, 0.0, 5 * 0.05 / std::sqrt(count));
  EXPECT_NEAR(deviation, 0.05, 0.05 * 0.05);
}

TEST(FaultySensorTest, NanBurstCoversTheMeasurementsInItsInterval) {
  sim::FaultSpec faults;
  faults.nan_from = 2.0;
  faults.nan_until = 3.0;
  faults.delay = 0.05;  // by measurement time: the arrivals 2.05 .. 3.0 (exclusive of 2.0 and 3.05)
  const Coasting c = Coast(faults, 10.0, 50);
  int nan = 0;
  for (const auto& o : c.controller.observations) {
    const bool in = o.stamp >= 2.0 - 1e-12 && o.stamp < 3.0 - 1e-12;
    EXPECT_EQ(std::isnan(o.x[0]) && std::isnan(o.x[1]), in) << "measured at " << o.stamp;
    nan += in;
  }
  EXPECT_EQ(nan, 20);
  EXPECT_EQ(c.result.counts.nan, 20);
}

TEST(FaultySensorTest, FaultsApplyOnlyInTheirWindow) {
  sim::FaultSpec faults;
  faults.noise_sigma = 0.1;
  faults.active_from = 2.0;
  faults.active_until = 4.0;
  const Coasting c = Coast(faults, 6.0, 100);
  for (const auto& o : c.controller.observations) {
    const bool active = o.stamp >= 2.0 - 1e-12 && o.stamp < 4.0 - 1e-12;
    if (!active) {
      EXPECT_NEAR(o.x[0], o.stamp, 1e-9);
    } else {
      EXPECT_GT(std::abs(o.x[0] - o.stamp) + std::abs(o.x[1] - 1.0), 1e-6);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Out-of-distribution observations: the training box of the weights file reaches the controller.

TEST(TrainingBoxTest, IntervalsFromTheTrainingDistributions) {
  EXPECT_EQ(sim::TrainingInterval(true, -5.0, 5.0), std::make_pair(-5.0, 5.0));
  EXPECT_EQ(sim::TrainingInterval(false, 1.0, 0.5), std::make_pair(1.0 - 4 * 0.5, 1.0 + 4 * 0.5));
  EXPECT_EQ(sim::TrainingInterval(false, 0.0, 1.0, 3.0), std::make_pair(-3.0, 3.0));
}

// vdp-compare was trained on x_o ~ (uniform [−5, 5], normal (0, 1)): box [−5, 5] × [−4, 4].
TEST(TrainingBoxTest, HionKindFlagsObservationsOutsideTheBox) {
  ControllerBuild<VanDerPol> build = BuildHion();
  EXPECT_EQ(build.description.at("training_box"), Json::parse("[[-5.0, 5.0], [-4.0, 4.0]]"));
  auto& controller = *build.controller;
  ASSERT_EQ(controller.SetReference({0.0}, 0.0), kStatusOk);
  EXPECT_EQ(controller.Observe({1.0, 0.0}, 0.0) & kStatusOutOfDistribution, 0u);
  EXPECT_EQ(controller.Observe({4.99, -3.99}, 0.1) & kStatusOutOfDistribution, 0u);
  EXPECT_NE(controller.Observe({5.5, 0.0}, 0.2) & kStatusOutOfDistribution, 0u);
  EXPECT_NE(controller.Observe({0.0, -4.5}, 0.3) & kStatusOutOfDistribution, 0u);
  // Flagged, still used: the plan restarts from it.
  std::array<double, 1> u;
  controller.Command(0.3, &u);
  EXPECT_TRUE(std::isfinite(u[0]));
  // The comparison scenario stays inside the box.
  for (const auto& s : Baseline().loop.trace) ASSERT_EQ(s.status & kStatusOutOfDistribution, 0u) << s.t;
}

// ---------------------------------------------------------------------------------------------
// hion-sim: the "faults" block, the counts in metrics.json, the OOD flag in the CSV.

std::string Problem(const Json& j) {
  Scenario scenario;
  std::string error;
  if (!ParseScenario(j, "test", ".", &scenario, &error)) return error;
  return "";
}

void ExpectRejected(const Json& faults, const std::string& field, const std::string& also) {
  Json j = ComparisonScenario();
  j["faults"] = faults;
  const std::string message = Problem(j);
  ASSERT_FALSE(message.empty()) << "accepted " << faults.dump();
  EXPECT_EQ(message.rfind(field + ": ", 0), 0u) << message;
  EXPECT_NE(message.find(also), std::string::npos) << message;
}

TEST(FaultScenarioTest, ReaderRejectsBadFaultsNamingTheField) {
  ExpectRejected({{"noise", 0.1}}, "faults.noise", "unknown field");
  ExpectRejected({{"noise_sigma", -0.1}}, "faults.noise_sigma", ">= 0");
  ExpectRejected({{"noise_sigma", "big"}}, "faults.noise_sigma", "expected a number");
  ExpectRejected({{"delay", 0.0015}}, "faults.delay", "whole number of ticks");
  ExpectRejected({{"delay", -0.01}}, "faults.delay", ">= 0");
  ExpectRejected({{"delay", 30.0}}, "faults.delay", "longer than the duration");
  ExpectRejected({{"delay_stamp", "now"}}, "faults.delay_stamp", "\"measurement\", \"arrival\"");
  ExpectRejected({{"dropout", 1.5}}, "faults.dropout", "probability");
  ExpectRejected({{"jitter", 0.25}}, "faults.jitter", "2 jitter < sampling_period");
  ExpectRejected({{"saturation", 0}}, "faults.saturation", "> 0");
  ExpectRejected({{"nan_burst", {6.0, 5.0}}}, "faults.nan_burst[1]", "until > from");
  ExpectRejected({{"nan_burst", {5.0}}}, "faults.nan_burst", "expected 2 numbers");
  ExpectRejected({{"active", {-1.0, 5.0}}}, "faults.active[0]", ">= 0");
  ExpectRejected({{"seed", 1.5}}, "faults.seed", "integer");
  ExpectRejected(Json::array(), "faults", "expected an object");
  Json open_loop = Json::parse(R"({
    "format": "hion-scenario", "version": 1, "mode": "open-loop",
    "plant": {"system": "double_integrator"}, "initial_state": [0.0, 0.0], "references": [[0.0, 1.0]],
    "controller": {"kind": "hion", "weights": "weights/double-integrator.json"},
    "faults": {"noise_sigma": 0.1}})");
  EXPECT_EQ(Problem(open_loop).rfind("faults: only allowed", 0), 0u) << Problem(open_loop);
  Json good = ComparisonScenario();
  good["faults"] = Json::parse(R"({"seed": 3, "active": [0, 7.5], "noise_sigma": 0.05, "delay": 0.05,
      "delay_stamp": "arrival", "dropout": 0.2, "jitter": 0.1, "saturation": 40, "nan_burst": [5.2, 6.2]})");
  EXPECT_EQ(Problem(good), "");
  // A run's merge patch: fields merge into the scenario's faults; null removes them.
  good["runs"] = Json::parse(R"([{"label": "base"}, {"label": "louder", "faults": {"noise_sigma": 0.1}},
                                 {"label": "clean", "faults": null}])");
  Scenario scenario;
  std::string error;
  ASSERT_TRUE(ParseScenario(good, "test", ".", &scenario, &error)) << error;
  ASSERT_EQ(scenario.runs.size(), 3u);
  ASSERT_TRUE(scenario.runs[0].faults && scenario.runs[1].faults);
  EXPECT_EQ(scenario.runs[0].faults->noise_sigma, 0.05);
  EXPECT_EQ(scenario.runs[1].faults->noise_sigma, 0.1);
  EXPECT_EQ(scenario.runs[1].faults->saturation, 40.0);
  EXPECT_EQ(scenario.runs[1].faults->seed, 3u);
  EXPECT_FALSE(scenario.runs[2].faults.has_value());
}

// tests/data/scenarios/faults-combined-short.json through hion-sim's runner: the same J as the
// C++ path with the same spec (same code), counts and flags in metrics.json and the CSV, and a
// run whose start is outside the training box has its observation flagged.
TEST(FaultScenarioTest, HionSimRecordsFaultsAndOutOfDistributionObservations) {
  Scenario scenario;
  std::string error;
  ASSERT_TRUE(LoadScenario(std::string(HION_SCENARIO_DATA_DIR) + "/faults-combined-short.json", &scenario, &error))
      << error;
  PreparedScenario prepared;
  ExperimentOptions options;
  options.repo_directory = HION_SOURCE_DIR;
  ASSERT_TRUE(PrepareScenario(scenario, options, &prepared, &error)) << error;
  std::vector<RunOutput> outputs;
  ASSERT_TRUE(RunScenario(prepared, &outputs, &error)) << error;
  ASSERT_EQ(outputs.size(), 3u);
  const Json& none = outputs[0].metrics;
  const Json& combined = outputs[1].metrics;
  const Json& outside = outputs[2].metrics;
  EXPECT_EQ(none.at("faults"), nullptr);
  EXPECT_EQ(none.at("out_of_distribution_observations"), 0);
  EXPECT_EQ(none.at("rejected_observations"), 0);

  // The C++ path, same spec as the file's "combined" run, over the file's 8 s.
  RunSpec run = scenario.runs.at(1);
  ASSERT_TRUE(run.faults.has_value());
  ControllerBuild<VanDerPol> build = BuildHion(run);
  sim::LoopOptions<1> loop = ComparisonOptions();
  loop.duration = run.duration;
  loop.references.resize(2);
  const auto direct = sim::SimulateWithFaults(VanDerPol{}, *build.cost, *build.controller, {1.0, 0.0}, loop, *run.faults);
  EXPECT_EQ(combined.at("J").get<double>(), direct.loop.cost);
  const Json& counts = combined.at("faults").at("counts");
  EXPECT_EQ(counts.at("nan"), direct.counts.nan);
  EXPECT_GT(counts.at("nan").get<int>(), 0);
  EXPECT_EQ(counts.at("dropped"), direct.counts.dropped);
  EXPECT_EQ(combined.at("rejected_observations"), direct.counts.nan);
  EXPECT_EQ(combined.at("observations"), direct.counts.delivered);
  EXPECT_TRUE(combined.at("finite").get<bool>());

  EXPECT_GE(outside.at("out_of_distribution_observations").get<int>(), 1);
  // The CSV's status column of the first row (the observation of x(0) = (5.5, 0)) has the flag.
  std::istringstream csv(outputs[2].csv);
  std::string header, first;
  std::getline(csv, header);
  std::getline(csv, first);
  const std::string status = first.substr(first.rfind(',') + 1);
  EXPECT_NE(std::stoul(status) & kStatusOutOfDistribution, 0u) << first;
}

}  // namespace
}  // namespace hion::experiments
