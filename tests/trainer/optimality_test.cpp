// A trained controller against the optimal-control oracle: a small double-integrator config
// (tests/data/small-double-integrator.config.json, seconds to train) must reach J_h / J* <= 1.05
// against the direct transcription on held-out problems, with the plant it drives landing on the
// reference. Unlike "the loss fell", this fails when the residuals, the Hamiltonian or the
// control definition are wrong in a way that still lets the loss fall (a co-state equation with
// the wrong sign is minimised just as well, by the wrong controller).
#include <gtest/gtest.h>

#include <string>

#include "hion/model/formats.h"
#include "hion/train/evaluation.h"
#include "hion/train/trainer.h"

namespace hion::train {
namespace {

TEST(OptimalityTest, SmallConfigTrainsToTheTranscriptionOptimum) {
  model::TrainingConfig config;
  std::string error;
  ASSERT_TRUE(model::LoadTrainingConfig(
      std::string(HION_TEST_DATA_DIR) + "/small-double-integrator.config.json", &config, &error))
      << error;
  TrainingState start;
  ASSERT_TRUE(InitialParams(config, &start.params, &error)) << error;
  model::WeightsFile weights;
  ASSERT_TRUE(Train(config, start, "", TrainingObserver{}, &weights, &error)) << error;

  EvaluationOptions options;
  options.samples = 50;
  options.seed = 777;  // held out: neither the training seed nor evaluate's default
  options.oracle_intervals = 200;
  options.quadrature_intervals = 2000;
  options.residual_points = 200;
  Evaluation e;
  ASSERT_TRUE(EvaluateWeights(weights, options, &e, &error)) << error;
  EXPECT_EQ(e.oracle_failures, 0);
  ASSERT_EQ(e.cost_ratio.count, options.samples);
  // Measured when written (hion-evaluate, these options): median 1.00002, p95 1.00045; terminal
  // error median 2.0e-4, p95 6.6e-4. The bars leave room for another compiler's rounding.
  EXPECT_LE(e.cost_ratio.p95, 1.05);
  EXPECT_LE(e.cost_ratio.median, 1.01);
  // Below the optimum only by what the terminal error buys (a plan that stops short is cheaper).
  EXPECT_GE(e.cost_ratio.median, 0.99);
  EXPECT_LE(e.terminal_error.median, 1e-3);
  EXPECT_LE(e.terminal_error.p95, 1e-2);
  // The plant, integrated under u_h, goes where the plan says.
  EXPECT_LE(e.plant_terminal_error.median, 1e-3);
  EXPECT_LE(e.plant_terminal_error.p95, 1e-2);
  EXPECT_LE(e.plant_cost_ratio.p95, 1.05);
}

}  // namespace
}  // namespace hion::train
