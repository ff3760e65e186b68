// A trained controller against the optimal-control oracle: a small double-integrator config
// (tests/data/small-double-integrator.config.json, seconds to train) must reach J_h / J* <= 1.05
// against the direct transcription on held-out problems, with the plant it drives landing on the
// reference. Unlike "the loss fell", this fails when the residuals, the Hamiltonian or the
// control definition are wrong in a way that still lets the loss fall (a co-state equation with
// the wrong sign is minimised just as well, by the wrong controller).
#include <string>
#include <vector>

#include <gtest/gtest.h>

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
  TrainingObserver observer;
  std::vector<RoundCheck> checks;
  std::vector<std::vector<double>> round_params;
  observer.held_out_samples = 32;
  observer.on_round = [&](const RoundCheck& c) {
    checks.push_back(c);
    round_params.push_back(*c.params);
  };
  ASSERT_TRUE(Train(config, start, "", observer, &weights, &error)) << error;

  // The progress check after every round is hion-evaluate --no-oracle of the weights so far:
  // after the last round, of the weights written.
  int rounds = 0;
  for (const auto& stage : config.schedule) rounds += stage.rounds;
  ASSERT_EQ(static_cast<int>(checks.size()), rounds);
  EXPECT_EQ(round_params.back(), model::FlatParams(weights));
  EvaluationOptions quick;
  quick.samples = 32;
  quick.oracle = false;
  quick.residual_points = 0;
  Evaluation q;
  ASSERT_TRUE(EvaluateWeights(weights, quick, &q, &error)) << error;
  EXPECT_EQ(checks.back().terminal_error_median, q.terminal_error.median);
  EXPECT_EQ(checks.back().terminal_error_p95, q.terminal_error.p95);
  EXPECT_EQ(q.cost_ratio.count, 0);  // no oracle, no J*
  EXPECT_EQ(q.oracle_failures, 0);
  EXPECT_LT(checks.back().terminal_error_median, checks.front().terminal_error_median);

  EvaluationOptions options;
  options.samples = 50;
  options.seed = 777;  // held out: neither the training seed nor evaluate's default
  options.oracle_intervals = 200;
  options.quadrature_intervals = 2000;
  options.residual_points = 200;
  Evaluation e;
  ASSERT_TRUE(EvaluateWeights(weights, options, &e, &error)) << error;
  EXPECT_EQ(e.oracle_failures, 0);
  options.oracle = false;  // the same samples and plan: only J* and its ratios go
  Evaluation without;
  ASSERT_TRUE(EvaluateWeights(weights, options, &without, &error)) << error;
  EXPECT_EQ(without.terminal_error.median, e.terminal_error.median);
  EXPECT_EQ(without.plant_terminal_error.p95, e.plant_terminal_error.p95);
  EXPECT_EQ(without.cost_ratio.count, 0);
  EXPECT_EQ(without.plant_cost_ratio.count, 0);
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

// A bounded problem (|u| <= 1, tests/data/small-double-integrator-bounded.config.json: about a
// third of the references need the bound at the start): trained with the bounded stationarity
// residual, the plan stays in the box and reaches the bounded optimum of the direct
// transcription; the same config trained without the bound leaves the box as often as the
// unbounded optimum does (and is cheaper than the bounded optimum by doing so).
TEST(OptimalityTest, BoundedConfigTrainsToTheBoundedOptimumInsideTheBox) {
  model::TrainingConfig config;
  std::string error;
  ASSERT_TRUE(model::LoadTrainingConfig(
      std::string(HION_TEST_DATA_DIR) + "/small-double-integrator-bounded.config.json", &config,
      &error))
      << error;
  ASSERT_TRUE(config.problem.HasControlBounds());
  auto train = [&](const model::TrainingConfig& c) {
    TrainingState start;
    EXPECT_TRUE(InitialParams(c, &start.params, &error)) << error;
    model::WeightsFile weights;
    EXPECT_TRUE(Train(c, start, "", TrainingObserver{}, &weights, &error)) << error;
    return weights;
  };
  EvaluationOptions options;
  options.samples = 50;
  options.seed = 777;
  options.oracle_intervals = 200;
  options.quadrature_intervals = 2000;
  options.residual_points = 0;

  const model::WeightsFile bounded = train(config);
  Evaluation e;
  ASSERT_TRUE(EvaluateWeights(bounded, options, &e, &error)) << error;
  EXPECT_EQ(e.oracle_failures, 0);
  EXPECT_EQ(e.limit_ratio.count, 0) << "no closed-form limit of a bounded problem";
  // Measured when written: J_h / J* median 1.00014, p95 1.00076; terminal error median 1.0e-4;
  // 0.09 % of plan points beyond 1.01 x the bound.
  EXPECT_LE(e.cost_ratio.median, 1.01);
  EXPECT_LE(e.cost_ratio.p95, 1.05);
  EXPECT_GE(e.cost_ratio.median, 0.99);
  EXPECT_LE(e.terminal_error.median, 1e-3);
  EXPECT_LE(e.fraction_beyond_bound, 0.01);

  model::TrainingConfig free = config;
  free.problem.control_min.clear();
  free.problem.control_max.clear();
  model::WeightsFile unbounded = train(free);
  unbounded.problem = config.problem;  // judged by the bounded problem
  unbounded.provenance.config.problem = config.problem;
  Evaluation f;
  ASSERT_TRUE(EvaluateWeights(unbounded, options, &f, &error)) << error;
  // Measured: 4.7 % beyond the bound, J_h / J*_bounded median 0.99999 (max below 1).
  EXPECT_GE(f.fraction_beyond_bound, 0.02);
  EXPECT_GT(f.fraction_beyond_bound, 10 * e.fraction_beyond_bound);
}

}  // namespace
}  // namespace hion::train
