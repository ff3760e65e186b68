// Evaluation of trained controllers: the closed-form limits against the direct-transcription
// oracle on a fine grid, and the quantiles.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hion/cost.h"
#include "hion/systems/van_der_pol.h"
#include "hion/ocp/direct_transcription.h"
#include "hion/train/evaluation.h"

namespace hion::train {
namespace {

model::CostSpec Spec(const SecondOrderCost& c) {
  return {{c.referenced[0]}, {c.state_weight[0], c.state_weight[1]}, {c.error_weight[0]},
          {c.control_weight[0]}};
}

// J* of the oracle decreases towards the limit like 1/N (tests/ocp/direct_transcription_test.cpp);
// at N = 400 it is within 1.5 % of it and above it.
TEST(CalculusOfVariationsLimitTest, OracleApproachesTheLimitFromAbove) {
  ocp::TranscriptionOptions options;
  options.intervals = 400;
  for (const SecondOrderCost& cost : {SpeedCost(0.7), TrackingAndSpeedCost()}) {
    const ocp::DirectTranscription<VanDerPol, SecondOrderCost> oracle(VanDerPol{}, cost, options);
    const auto solution = oracle.Solve({1.5, -0.5}, {-1.0}, 2.5);
    ASSERT_TRUE(solution.converged) << solution.message;
    const auto limit = CalculusOfVariationsLimit(Spec(cost), 1, 2, 1.5, -1.0, 2.5);
    ASSERT_TRUE(limit.has_value());
    EXPECT_GT(solution.cost, *limit);
    EXPECT_LT(solution.cost, *limit * 1.015);
  }
}

TEST(CalculusOfVariationsLimitTest, OnlyForCostsOfTheCoveredForm) {
  EXPECT_EQ(CalculusOfVariationsLimit(Spec(TrackingCost(2.0)), 1, 2, 1.0, 0.0, 5.0), 0.0);
  EXPECT_FALSE(CalculusOfVariationsLimit(Spec(ControlAndSpeedCost()), 1, 2, 1.0, 0.0, 2.0));
  SecondOrderCost position = SpeedCost(1.0);
  position.state_weight[0] = 1.0;
  EXPECT_FALSE(CalculusOfVariationsLimit(Spec(position), 1, 2, 1.0, 0.0, 2.0));
}

TEST(QuantilesTest, InterpolatesOrderStatisticsAndSkipsNaN) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Quantiles q = ComputeQuantiles({5, 1, nan, 3, 2, 4});
  EXPECT_EQ(q.count, 5);
  EXPECT_DOUBLE_EQ(q.median, 3.0);
  EXPECT_DOUBLE_EQ(q.p95, 4.8);
  EXPECT_DOUBLE_EQ(q.max, 5.0);
}

// The verdict against a config's bars: each set bar judged on its quantity (the cost bar on
// J_h / J_lim where a limit was evaluated, else on J_h / J*), none for quantities not evaluated.
TEST(JudgeBarsTest, JudgesTheSetBarsOnWhatWasEvaluated) {
  Evaluation e;
  e.terminal_error = {4e-4, 2e-2, 0.1, 10};
  e.cost_ratio = {1.03, 1.2, 2.0, 10};
  model::QualityBars bars;
  EXPECT_TRUE(JudgeBars(bars, e).empty());
  bars.terminal_error_median = 1e-3;
  bars.terminal_error_p95 = 1e-2;
  bars.cost_ratio_median = 1.02;
  std::vector<BarVerdict> v = JudgeBars(bars, e);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0].name, "terminal error median");
  EXPECT_TRUE(v[0].met);
  EXPECT_EQ(v[1].value, 2e-2);
  EXPECT_FALSE(v[1].met);
  EXPECT_EQ(v[2].name, "J_h / J* median");
  EXPECT_FALSE(v[2].met);
  e.limit_ratio = {1.01, 1.3, 3.0, 10};  // a limit exists: the cost bar is judged on it
  v = JudgeBars(bars, e);
  EXPECT_EQ(v[2].name, "J_h / J_lim median");
  EXPECT_TRUE(v[2].met);
  e.cost_ratio = {};  // no oracle and no limit: no cost verdict
  e.limit_ratio = {};
  v = JudgeBars(bars, e);
  EXPECT_EQ(v.size(), 2u);
}

}  // namespace
}  // namespace hion::train
