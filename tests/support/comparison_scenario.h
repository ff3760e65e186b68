// The paper's comparison scenario (Table 1), as the closed-loop tests set it up: Van der Pol from
// (1, 0), the reference 0 → −0.5 (5 s) → 0.75 (10 s) → 1.0 (15 s), a 1 ms controller tick and
// the plant integrated with 10 RK4 steps per tick. One definition for hil_test, fault_hil_test
// and baselines_test (hion-sim's scenario file is examples/experiments/scenarios/fig11-comparison.json).
#ifndef HION_TESTS_COMPARISON_SCENARIO_H_
#define HION_TESTS_COMPARISON_SCENARIO_H_

#include <algorithm>
#include <cmath>
#include <vector>

#include "hion/sim/closed_loop.h"

namespace hion::testing {

/// The reference schedule.
inline const std::vector<sim::ReferenceStep<1>> kComparisonSteps = {
    {0.0, {0.0}}, {5.0, {-0.5}}, {10.0, {0.75}}, {15.0, {1.0}}};

/// The plant's initial state.
inline constexpr std::array<double, 2> kComparisonStart = {1.0, 0.0};

/// Loop options of the scenario: `duration` seconds, an observation every `sample_ticks` ticks.
inline sim::LoopOptions<1> ComparisonLoop(double duration = 20.0, int sample_ticks = 500) {
  sim::LoopOptions<1> options;
  options.duration = duration;
  options.tick = 1e-3;
  options.plant_substeps = 10;
  options.sample_ticks = sample_ticks;
  options.references = kComparisonSteps;
  return options;
}

/// |x_0 − x_r| at the last tick before `time` (of any loop result with a trace).
template <class Result>
double ErrorJustBefore(const Result& r, double time) {
  const auto* last = &r.trace.front();
  for (const auto& s : r.trace) {
    if (s.t >= time - 1e-9) break;
    last = &s;
  }
  return std::abs(last->x[0] - last->x_r[0]);
}

/// max |x_0 − x_r| over the ticks in [from, to): settled means over a window, not at one tick.
template <class Result>
double MaxErrorBetween(const Result& r, double from, double to) {
  double worst = 0.0;
  for (const auto& s : r.trace)
    if (s.t >= from - 1e-9 && s.t < to - 1e-9) worst = std::max(worst, std::abs(s.x[0] - s.x_r[0]));
  return worst;
}

/// A lower bound on J = ∫ a q'² + b (q − x_r)² dt for the loop's own trajectory, whatever the
/// controller: on each segment [s, next) of a constant reference, a path that starts at the
/// plant's error e(s) at the step costs at least e(s)² √(ab) tanh(√(b/a) (next − s)) (calculus
/// of variations with a free end and an unbounded control: e'' = (b/a) e, e'(next) = 0). With the
/// plant at rest on the previous reference at each step this is Table 1's J_limit.
template <class Result, class Step>
double TrackingLowerBound(const Result& r, const std::vector<Step>& steps, double end, double a,
                          double b) {
  double bound = 0.0;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const double start = steps[k].time, next = k + 1 < steps.size() ? steps[k + 1].time : end;
    const auto* at = &r.trace.back();
    for (const auto& s : r.trace)
      if (s.t >= start - 1e-9) { at = &s; break; }
    const double e = at->x[0] - steps[k].value[0];
    bound += e * e * std::sqrt(a * b) * std::tanh(std::sqrt(b / a) * (next - start));
  }
  return bound;
}

}  // namespace hion::testing

#endif  // HION_TESTS_COMPARISON_SCENARIO_H_
