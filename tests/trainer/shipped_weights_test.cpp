// A reduced version of weights/RESULTS.md on the shipped controllers, so that a regression in
// the runtime, the trainer's file format or the weights themselves fails CI: fewer held-out
// samples and a coarser oracle grid than evaluate-all.sh, the same bars.
#include <gtest/gtest.h>

#include <string>

#include "hion/train/evaluation.h"
#include "hion/model/formats.h"

namespace hion::train {
namespace {

struct Shipped {
  const char* name;
  double cost_bar;  // on the median of J_h / J_lim where a limit exists, else J_h / J*; 0: none
};

class ShippedWeightsTest : public ::testing::TestWithParam<Shipped> {};

TEST_P(ShippedWeightsTest, MeetsItsBars) {
  const Shipped s = GetParam();
  model::WeightsFile weights;
  std::string error;
  ASSERT_TRUE(model::LoadWeightsFile(std::string(HION_WEIGHTS_DIR) + "/" + s.name + ".json", &weights, &error))
      << error;
  EvaluationOptions options;
  options.samples = 40;
  options.seed = 4242;  // not the seed of RESULTS.md, nor of training
  options.oracle_intervals = 100;
  options.quadrature_intervals = 2000;
  options.residual_points = 200;
  Evaluation e;
  ASSERT_TRUE(EvaluateWeights(weights, options, &e, &error)) << error;
  EXPECT_LE(e.terminal_error.median, 1e-3);
  EXPECT_LE(e.terminal_error.p95, 1e-2);
  // The plant's own dynamics under u_h (not the plan's x_h) reach the reference too, at the cost
  // the plan promised: a control definition that disagrees with the plant fails here.
  EXPECT_LE(e.plant_terminal_error.median, 1e-3);
  EXPECT_LE(e.plant_terminal_error.p95, 1e-2);
  ASSERT_EQ(e.plant_cost_ratio.count, e.cost_ratio.count);
  EXPECT_NEAR(e.plant_cost_ratio.median, e.cost_ratio.median, 1e-3 * e.cost_ratio.median);
  if (s.cost_bar > 0) {
    const Quantiles& ratio = e.limit_ratio.count > 0 ? e.limit_ratio : e.cost_ratio;
    ASSERT_GT(ratio.count, options.samples / 2);
    EXPECT_LE(ratio.median, s.cost_bar);
    EXPECT_GE(ratio.median, e.limit_ratio.count > 0 ? 1.0 : 1.0 - 1e-3)
        << "a plan cheaper than the optimum means the evaluation is wrong";
  }
}

INSTANTIATE_TEST_SUITE_P(
    Weights, ShippedWeightsTest,
    ::testing::Values(Shipped{"double-integrator", 1.01}, Shipped{"vdp-velocity", 1.05},
                      Shipped{"vdp-compare", 1.10}, Shipped{"vdp-tracker", 0.0}),
    [](const auto& info) {
      std::string n = info.param.name;
      for (char& c : n) if (c == '-') c = '_';
      return n;
    });

}  // namespace
}  // namespace hion::train
