// A reduced version of weights/RESULTS.md on the shipped controllers, so that a regression in
// the runtime, the trainer's file format or the weights themselves fails CI: fewer held-out
// samples and a coarser oracle grid than evaluate-all.sh, the same bars: those of each
// controller's own config, carried in the weights' provenance.
#include <gtest/gtest.h>

#include <string>

#include "hion/train/evaluation.h"
#include "hion/model/formats.h"

namespace hion::train {
namespace {

class ShippedWeightsTest : public ::testing::TestWithParam<const char*> {};

TEST_P(ShippedWeightsTest, MeetsItsBars) {
  model::WeightsFile weights;
  std::string error;
  ASSERT_TRUE(model::LoadWeightsFile(std::string(HION_WEIGHTS_DIR) + "/" + GetParam() + ".json",
                                     &weights, &error))
      << error;
  const model::QualityBars& bars = weights.provenance.config.bars;
  // Every shipped controller states the terminal bars; the cost bar where a ratio is meaningful.
  ASSERT_TRUE(bars.terminal_error_median && bars.terminal_error_p95);
  EvaluationOptions options;
  options.samples = 40;
  options.seed = 4242;  // not the seed of RESULTS.md, nor of training
  options.oracle_intervals = 100;
  options.quadrature_intervals = 2000;
  options.residual_points = 200;
  Evaluation e;
  ASSERT_TRUE(EvaluateWeights(weights, options, &e, &error)) << error;
  EXPECT_LE(e.terminal_error.median, *bars.terminal_error_median);
  EXPECT_LE(e.terminal_error.p95, *bars.terminal_error_p95);
  // The plant's own dynamics under u_h (not the plan's x_h) reach the reference too, at the cost
  // the plan promised: a control definition that disagrees with the plant fails here.
  EXPECT_LE(e.plant_terminal_error.median, *bars.terminal_error_median);
  EXPECT_LE(e.plant_terminal_error.p95, *bars.terminal_error_p95);
  ASSERT_EQ(e.plant_cost_ratio.count, e.cost_ratio.count);
  EXPECT_NEAR(e.plant_cost_ratio.median, e.cost_ratio.median, 1e-3 * e.cost_ratio.median);
  if (bars.cost_ratio_median) {
    const Quantiles& ratio = e.limit_ratio.count > 0 ? e.limit_ratio : e.cost_ratio;
    ASSERT_GT(ratio.count, options.samples / 2);
    EXPECT_LE(ratio.median, *bars.cost_ratio_median);
    EXPECT_GE(ratio.median, e.limit_ratio.count > 0 ? 1.0 : 1.0 - 1e-3)
        << "a plan cheaper than the optimum means the evaluation is wrong";
  }
}

INSTANTIATE_TEST_SUITE_P(
    Weights, ShippedWeightsTest,
    ::testing::Values("double-integrator", "vdp-velocity", "vdp-compare", "vdp-compare-u20",
                      "vdp-compare-u10", "vdp-tracker", "vdp-tracker-u20-base", "vdp-tracker-u20",
                      "vdp-velocity-k0.1",
                      "vdp-velocity-k0.5", "vdp-velocity-k2"),
    [](const auto& info) {
      std::string n = info.param;
      for (char& c : n) if (c == '-' || c == '.') c = '_';
      return n;
    });

}  // namespace
}  // namespace hion::train
