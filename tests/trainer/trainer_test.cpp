// The trainer end to end on a tiny double-integrator config: the PMP loss falls by two orders
// of magnitude, two runs give the same bytes, and a run resumed from a checkpoint gives the same
// bytes as one that was never interrupted.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "hion/train/collocation.h"
#include "hion/model/formats.h"
#include "hion/train/trainer.h"

namespace hion::train {
namespace {

model::TrainingConfig TinyConfig() {
  model::TrainingConfig c;
  c.problem.system = "double_integrator";
  c.problem.horizon = 2.0;
  c.problem.cost.referenced = {0};
  c.problem.cost.state_weight = {0.0, 1.0};
  c.problem.cost.error_weight = {0.0};
  c.problem.cost.control_weight = {0.5};
  c.problem.invariant = {true};
  c.problem.sampling.observed = {{model::Distribution::Kind::kUniform, -5, 5},
                                 {model::Distribution::Kind::kNormal, 0, 1}};
  c.problem.sampling.reference_noise = {{model::Distribution::Kind::kNormal, 0, 1}};
  c.state_network = {8, 1, 1};
  c.costate_network = {8, 1, 1};
  c.schedule = {{model::StageSpec::Solver::kLbfgs, 1, 60, 200},
                {model::StageSpec::Solver::kLevenbergMarquardt, 3, 8, 200}};
  c.seed = 7;
  c.threads = 2;
  return c;
}

std::string Bytes(const model::WeightsFile& w) {
  std::string text, error;
  EXPECT_TRUE(model::FormatJson(model::WeightsFileToJson(w), &text, &error)) << error;
  return text;
}

struct TrainingRun {
  model::WeightsFile weights;
  double first_cost = -1.0, last_cost = -1.0;
  std::vector<TrainingState> checkpoints;
};

TrainingRun RunTraining(const model::TrainingConfig& config, TrainingState state) {
  TrainingRun run;
  TrainingObserver observer;
  observer.on_progress = [&](const TrainingProgress& p) {
    if (run.first_cost < 0) run.first_cost = p.cost;
    run.last_cost = p.cost;
  };
  observer.on_checkpoint = [&](const TrainingState& s) { run.checkpoints.push_back(s); };
  std::string error;
  EXPECT_TRUE(hion::train::Train(config, state, "", observer, &run.weights, &error)) << error;
  return run;
}

// time_power p draws t̂ = t_f U^p: its CDF is (t / t_f)^(1/p), checked empirically (the
// Kolmogorov–Smirnov 99.9 % bound at n = 20000 is 0.014); p = 1 is the uniform draw itself.
TEST(CollocationTest, TimePowerConcentratesPointsNearZero) {
  const model::ProblemSpec problem = TinyConfig().problem;
  const int n = 20000;
  const auto points = DrawCollocationPoints<2, 1>(problem, n, 11, 2.0);
  for (const double t : {0.01, 0.1, 0.5, 1.0, 1.5}) {
    const double below = std::count_if(points.begin(), points.end(),
                                       [&](const auto& p) { return p.t_hat <= t; });
    EXPECT_NEAR(below / n, std::sqrt(t / problem.horizon), 0.014) << t;
  }
  model::Sampler sampler(11);
  const auto uniform = DrawCollocationPoints<2, 1>(problem, 1, 11, 1.0);
  EXPECT_EQ(uniform[0].t_hat, sampler.Uniform(0.0, problem.horizon));
}

// toward_rest moves a fraction of the points toward rest on their reference by a log-uniform
// factor in [down_to, 1]: with fraction 1 and down_to 1e-3 a third of the points should lie
// within 1e-2 of rest if the unmoved distances were all 1 (P(s < 1e-2) = 1/3); the unmoved ones
// (|e| ~ N(0, 1), |q'| ~ N(0, 1)) have under 1 % there. The references and the elapsed times
// are drawn as before the move.
TEST(CollocationTest, TowardRestMovesPointsTowardRestAtEveryScale) {
  model::ProblemSpec problem = TinyConfig().problem;
  const int n = 20000;
  auto near_rest = [&](const std::vector<CollocationPoint<2, 1>>& points, double radius) {
    const auto within = std::count_if(points.begin(), points.end(), [&](const auto& p) {
      return std::hypot(p.x_o[0] - p.x_r[0], p.x_o[1]) < radius;
    });
    return static_cast<double>(within) / static_cast<double>(points.size());
  };
  const auto plain = DrawCollocationPoints<2, 1>(problem, n, 12, 1.0);
  model::StageSpec::TowardRest all;
  all.fraction = 1.0;
  all.down_to = 1e-3;
  const auto moved = DrawCollocationPoints<2, 1>(problem, n, 12, 1.0, all);
  model::StageSpec::TowardRest half = all;
  half.fraction = 0.5;
  const auto some = DrawCollocationPoints<2, 1>(problem, n, 12, 1.0, half);
  EXPECT_LT(near_rest(plain, 1e-2), 0.01);
  EXPECT_GT(near_rest(moved, 1e-2), 0.2);
  EXPECT_NEAR(near_rest(some, 1e-2), 0.5 * near_rest(moved, 1e-2), 0.02);
  EXPECT_GT(near_rest(moved, 1e-3 * 0.5), 0.0);  // down to the floor, not beyond by much
  EXPECT_LT(near_rest(moved, 1e-5), 0.005);
  // The first point's time and reference are drawn before the move, from the same stream.
  EXPECT_EQ(moved[0].t_hat, plain[0].t_hat);
  EXPECT_EQ(moved[0].x_r[0], plain[0].x_r[0]);
  // Its offset from rest keeps its direction and shrinks.
  const double e0 = plain[0].x_o[0] - plain[0].x_r[0], v0 = plain[0].x_o[1];
  const double e1 = moved[0].x_o[0] - moved[0].x_r[0], v1 = moved[0].x_o[1];
  EXPECT_NEAR(e1 * v0, e0 * v1, 1e-12 * (1 + std::abs(e0 * v0)));
  EXPECT_LE(std::hypot(e1, v1), std::hypot(e0, v0));
  EXPECT_GE(std::hypot(e1, v1), 1e-3 * std::hypot(e0, v0) * (1 - 1e-12));
  // Without it the points are those drawn before it existed.
  const auto default_args = DrawCollocationPoints<2, 1>(problem, 3, 12);
  const auto explicit_off = DrawCollocationPoints<2, 1>(problem, 3, 12, 1.0, {});
  for (int i = 0; i < 3; ++i) EXPECT_EQ(default_args[i].x_o, explicit_off[i].x_o);
}

TEST(TrainerTest, TinyConfigReducesTheLossAndIsDeterministic) {
  model::TrainingConfig config = TinyConfig();
  config.checkpoint_seconds = 1e-9;  // checkpoint after every round
  TrainingState start;
  std::string error;
  ASSERT_TRUE(InitialParams(config, &start.params, &error)) << error;

  const TrainingRun a = RunTraining(config, start);
  ASSERT_GT(a.first_cost, 0.0);
  EXPECT_LT(a.last_cost, a.first_cost / 100.0)
      << "cost " << a.first_cost << " -> " << a.last_cost;

  const TrainingRun b = RunTraining(config, start);
  EXPECT_EQ(Bytes(a.weights), Bytes(b.weights));

  // Resume from the checkpoint after the first LM round (stage 1, round 1).
  ASSERT_GE(a.checkpoints.size(), 3u);
  const TrainingState& middle = a.checkpoints[1];
  ASSERT_EQ(middle.stage, 1);
  ASSERT_EQ(middle.round, 1);
  const TrainingRun resumed = RunTraining(config, middle);
  EXPECT_EQ(Bytes(resumed.weights), Bytes(a.weights));
}

TEST(TrainerTest, OneThreadGivesTheSameBytesAsTwo) {
  model::TrainingConfig config = TinyConfig();
  config.schedule = {{model::StageSpec::Solver::kLbfgs, 1, 10, 100},
                     {model::StageSpec::Solver::kLevenbergMarquardt, 1, 3, 100}};
  TrainingState start;
  std::string error;
  ASSERT_TRUE(InitialParams(config, &start.params, &error)) << error;
  const TrainingRun two = RunTraining(config, start);
  config.threads = 1;
  const TrainingRun one = RunTraining(config, start);
  // The provenance records the config, which differs in `threads`; the weights must not.
  EXPECT_EQ(one.weights.state_params, two.weights.state_params);
  EXPECT_EQ(one.weights.costate_params, two.weights.costate_params);
}

// The trainer's own LM ("lm_blas", both precisions) at the shipped width, where OpenBLAS runs
// its product on both threads: one and two threads give the same weights, a run resumed from a
// checkpoint between its rounds the same bytes, and the loss falls.
TEST(TrainerTest, LmBlasIsDeterministicOnOneAndTwoThreadsAndResumes) {
  model::TrainingConfig config = TinyConfig();
  config.state_network = {20, 2, 1};
  config.costate_network = {20, 2, 1};
  model::StageSpec exact{model::StageSpec::Solver::kLevenbergMarquardtBlas, 2, 4, 300};
  model::StageSpec mixed = exact;
  mixed.precision = model::StageSpec::Precision::kMixed;
  config.schedule = {exact, mixed};
  config.checkpoint_seconds = 1e-9;
  TrainingState start;
  std::string error;
  ASSERT_TRUE(InitialParams(config, &start.params, &error)) << error;
  ASSERT_GT(start.params.size(), 2000u);
  const TrainingRun two = RunTraining(config, start);
  EXPECT_LT(two.last_cost, two.first_cost / 5.0) << two.first_cost << " -> " << two.last_cost;
  ASSERT_GE(two.checkpoints.size(), 3u);
  const TrainingState& middle = two.checkpoints[1];  // before the first mixed round
  ASSERT_EQ(middle.stage, 1);
  ASSERT_EQ(middle.round, 0);
  EXPECT_EQ(Bytes(RunTraining(config, middle).weights), Bytes(two.weights));
  config.threads = 1;
  const TrainingRun one = RunTraining(config, start);
  EXPECT_EQ(one.weights.state_params, two.weights.state_params);
  EXPECT_EQ(one.weights.costate_params, two.weights.costate_params);
}

TEST(TrainerTest, RejectsWeightsThatDoNotFitTheArchitecture) {
  model::TrainingConfig config = TinyConfig();
  TrainingState state;
  state.params.assign(10, 0.0);
  model::WeightsFile out;
  std::string error;
  EXPECT_FALSE(hion::train::Train(config, state, "", {}, &out, &error));
  EXPECT_NE(error.find("expected"), std::string::npos) << error;
}

// Divergence (issue #6) on a real problem: x_0 ~ normal(0, 3e38) makes round 6 draw points at
// which the residuals' gradient overflows (tests/rejected/inputs/diverges-mid-run.config.json,
// which hion_train_cli_diverges runs through the tool). Train() fails naming the round, leaves
// `out` alone, and was asked to checkpoint only the five finite rounds before it.
TEST(TrainerTest, DivergenceStopsWithAnErrorAndCheckpointsOnlyFiniteRounds) {
  model::TrainingConfig c;
  c.problem.system = "van_der_pol";
  c.problem.constants = {{"mu", 1.0}};
  c.problem.horizon = 2.0;
  c.problem.cost.referenced = {0};
  c.problem.cost.state_weight = {0.0, 1.0};
  c.problem.cost.error_weight = {1.0};
  c.problem.cost.control_weight = {0.5};
  c.problem.invariant = {false};
  c.problem.sampling.observed = {{model::Distribution::Kind::kNormal, 0, 3e38},
                                 {model::Distribution::Kind::kNormal, 0, 1}};
  c.problem.sampling.reference_noise = {{model::Distribution::Kind::kNormal, 0, 1}};
  c.state_network = {4, 1, 0};
  c.costate_network = {4, 1, 0};
  c.schedule = {{model::StageSpec::Solver::kLbfgs, 6, 3, 20}};
  c.seed = 10;
  c.checkpoint_seconds = 1e-9;
  TrainingState start;
  std::string error;
  ASSERT_TRUE(InitialParams(c, &start.params, &error)) << error;
  std::vector<TrainingState> checkpoints;
  TrainingObserver observer;
  observer.on_checkpoint = [&](const TrainingState& s) { checkpoints.push_back(s); };
  model::WeightsFile out;
  out.provenance.parent = "untouched";
  EXPECT_FALSE(hion::train::Train(c, start, "", observer, &out, &error));
  EXPECT_EQ(error.rfind("training diverged (", 0), 0u) << error;
  EXPECT_NE(error.find(") at stage 1/1, round 6/6 (Ceres: "), std::string::npos) << error;
  EXPECT_EQ(out.provenance.parent, "untouched");
  EXPECT_TRUE(out.state_params.empty());
  ASSERT_EQ(checkpoints.size(), 5u);
  for (const TrainingState& s : checkpoints) {
    EXPECT_TRUE(std::all_of(s.params.begin(), s.params.end(), [](double x) { return std::isfinite(x); }));
  }
  EXPECT_EQ(checkpoints.back().round, 5);
}

// A schedule the machine cannot hold is refused before anything is allocated for it: LM's
// dense normal matrix for half a million parameters is 2 TB.
TEST(TrainerTest, RefusesAScheduleLargerThanTheMachine) {
  model::TrainingConfig config = TinyConfig();
  config.state_network = {1000, 2, 1};
  config.schedule = {{model::StageSpec::Solver::kLevenbergMarquardt, 1, 1, 10}};
  std::string error;
  EXPECT_FALSE(CheckTrainingMemory(config, &error));
  EXPECT_EQ(error.rfind("schedule[0] (", 0), 0u) << error;
  EXPECT_NE(error.find("normal matrix of Levenberg-Marquardt"), std::string::npos) << error;
  TrainingState state;  // Train() checks before it looks at the weights
  model::WeightsFile out;
  EXPECT_FALSE(hion::train::Train(config, state, "", {}, &out, &error));
  EXPECT_EQ(error.rfind("schedule[0] (", 0), 0u) << error;
  EXPECT_TRUE(CheckTrainingMemory(TinyConfig(), &error)) << error;
}

// Weights that no reader would take back (more than kMaxWeightsBytes) are refused up front too.
TEST(TrainerTest, RefusesAnArchitectureWhoseWeightsFileWouldBeTooLarge) {
  model::TrainingConfig config = TinyConfig();
  config.state_network = {1024, 4, 2};  // ~8.4 million parameters, ~200 MB of text
  config.schedule = {{model::StageSpec::Solver::kLbfgs, 1, 1, 10}};
  std::string error;
  EXPECT_FALSE(CheckTrainingMemory(config, &error));
  EXPECT_NE(error.find("parameters would make a weights file of about"), std::string::npos) << error;
  EXPECT_NE(error.find("more than the 64 MiB a weights file may be"), std::string::npos) << error;
}

}  // namespace
}  // namespace hion::train
