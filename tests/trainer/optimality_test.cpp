// A trained controller against the optimal-control oracle: a small double-integrator config
// (tests/data/small-double-integrator.config.json, seconds to train) must reach J_h / J* <= 1.05
// against the direct transcription on held-out problems, with the plant it drives landing on the
// reference. Unlike "the loss fell", this fails when the residuals, the Hamiltonian or the
// control definition are wrong in a way that still lets the loss fall (a co-state equation with
// the wrong sign is minimised just as well, by the wrong controller). Bounded configs: a
// symmetric box against the bounded transcription, an asymmetric and a one-sided box against the
// bounded optimum in closed form.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hion/model/formats.h"
#include "hion/model/setup.h"
#include "hion/systems/double_integrator.h"
#include "hion/train/evaluation.h"
#include "hion/train/trainer.h"
#include "saturated_optimum.h"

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


// ---------------------------------------------------------------------------------------------
// Asymmetric and one-sided boxes, trained: the plan from rest to a reference near the edge of
// the training distribution (|r| = 1.85, where the unbounded optimum opens with u = ±1.39)
// against the bounded optimum in closed form (tests/support/saturated_optimum.h), on the Simpson
// nodes of the plan itself: J_h within 1 % of J*, the reference reached, u inside the box (to
// 2 %) and, where the box is wider than the symmetric box a −min = max projection would make of
// it, using that width. An asymmetric box whose saturated arc lies on the upper bound alone, or
// a bound on one side alone, would pass a symmetric test whatever happened to the other side.

model::WeightsFile TrainConfig(const std::string& name) {
  model::TrainingConfig config;
  std::string error;
  EXPECT_TRUE(model::LoadTrainingConfig(std::string(HION_TEST_DATA_DIR) + "/" + name, &config, &error))
      << error;
  TrainingState start;
  EXPECT_TRUE(InitialParams(config, &start.params, &error)) << error;
  model::WeightsFile weights;
  EXPECT_TRUE(Train(config, start, "", TrainingObserver{}, &weights, &error)) << error;
  return weights;
}

struct PlanFigures {
  double cost = 0.0, optimum = 0.0, terminal_error = 0.0;
  double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
};

/// The trained plan from rest to r, on 2000 Simpson nodes, against the closed form of its box.
PlanFigures PlanFromRest(const model::WeightsFile& weights, double r) {
  model::Setup<DoubleIntegrator> setup;
  std::string error;
  PlanFigures out;
  if (!setup.Build(weights.problem, weights.state_network, weights.costate_network, &error)) {
    ADD_FAILURE() << error;
    return out;
  }
  const std::vector<double> params = model::FlatParams(weights);
  const double horizon = weights.problem.horizon;
  const int n = 2000;
  for (int i = 0; i <= n; ++i) {
    const double t = horizon * i / n;
    const auto plan = setup.model->Evaluate<2, false>(params.data(), t, {0.0, 0.0}, {r});
    const double u = plan.Control()[0];
    out.lowest = std::min(out.lowest, u);
    out.highest = std::max(out.highest, u);
    out.cost += (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * u * u / 2;  // L = u² / 2
    if (i == n) out.terminal_error = std::abs(plan.State()[0] - r);
  }
  out.cost *= horizon / (3.0 * n);
  out.optimum = testing::SaturatedOptimum(0.0, 0.0, r, horizon, weights.problem.control_min[0],
                                          weights.problem.control_max[0])
                    .Cost();
  return out;
}

void ExpectClosedFormOptimum(const PlanFigures& p, double lo, double hi, const char* what) {
  std::printf("%-40s J_h / J* = %.5f, terminal error %.1e, u in [%.4f, %.4f]\n", what,
              p.cost / p.optimum, p.terminal_error, p.lowest, p.highest);
  EXPECT_NEAR(p.cost / p.optimum, 1.0, 0.01) << what;
  EXPECT_LE(p.terminal_error, 5e-3) << what;
  // Measured when written: J_h / J* within 0.13 %, terminal error ≤ 6e-4, u beyond a bound by
  // ≤ 1 % of it (a smooth plan rounds the corner of a saturated arc).
  EXPECT_GE(p.lowest, lo - 0.02 * std::abs(lo)) << what;
  EXPECT_LE(p.highest, hi + 0.02 * std::abs(hi)) << what;
}

// |u| box [−1.2, 1] (tests/data/small-double-integrator-asymmetric.config.json): up to 1.85 the
// plan saturates on the upper bound 1; down to −1.85 on the lower bound −1.2, beyond −1 (where
// [−max, max] would have held it: J 6 % above the optimum) — both bounds bind, each its own.
TEST(OptimalityTest, AsymmetricBoxTrainsToTheClosedFormOnBothBounds) {
  const model::WeightsFile weights = TrainConfig("small-double-integrator-asymmetric.config.json");
  ASSERT_EQ(weights.problem.control_min, std::vector<double>{-1.2});
  ASSERT_EQ(weights.problem.control_max, std::vector<double>{1.0});
  const PlanFigures up = PlanFromRest(weights, 1.85), down = PlanFromRest(weights, -1.85);
  ExpectClosedFormOptimum(up, -1.2, 1.0, "asymmetric box, up to 1.85");
  ExpectClosedFormOptimum(down, -1.2, 1.0, "asymmetric box, down to -1.85");
  EXPECT_GE(up.highest, 0.99);   // on the upper bound
  EXPECT_LE(down.lowest, -1.18);  // on the lower bound, beyond −max
}

// u <= 1 and no lower bound (tests/data/small-double-integrator-one-sided.config.json): up to
// 1.85 the plan saturates on its one bound; down to −1.85 it is the unbounded optimum, opening
// with u = −1.39, beyond anything a symmetric or a dropped bound would give.
TEST(OptimalityTest, OneSidedBoxTrainsToTheClosedFormOnItsBoundAndFreeOffIt) {
  const model::WeightsFile weights = TrainConfig("small-double-integrator-one-sided.config.json");
  const double inf = std::numeric_limits<double>::infinity();
  ASSERT_EQ(weights.problem.control_min, std::vector<double>{-inf});
  const PlanFigures up = PlanFromRest(weights, 1.85), down = PlanFromRest(weights, -1.85);
  ExpectClosedFormOptimum(up, -inf, 1.0, "one-sided box, up to 1.85");
  ExpectClosedFormOptimum(down, -inf, 1.0, "one-sided box, down to -1.85");
  EXPECT_GE(up.highest, 0.99);
  EXPECT_LE(down.lowest, -1.3);
}

}  // namespace
}  // namespace hion::train
