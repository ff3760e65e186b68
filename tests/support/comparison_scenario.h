// The paper's comparison scenario (Table 1), as the closed-loop tests set it up: Van der Pol from
// (1, 0), the reference 0 → −0.5 (5 s) → 0.75 (10 s) → 1.0 (15 s), a 1 ms controller tick and
// the plant integrated with 10 RK4 steps per tick. One definition for hil_test, fault_hil_test
// and baselines_test (hion-sim's scenario file is examples/experiments/scenarios/fig11-comparison.json).
#ifndef HION_TESTS_COMPARISON_SCENARIO_H_
#define HION_TESTS_COMPARISON_SCENARIO_H_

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

}  // namespace hion::testing

#endif  // HION_TESTS_COMPARISON_SCENARIO_H_
