// Tests of the schedule runner (trainer/include/hion/train/schedule.h) on a small least-squares
// problem of its own: the rounds run in order, a resumed run ends on the bits of an uninterrupted
// one, LM's radius is carried from round to round, divergence restores the round's start.
#include "hion/train/schedule.h"

#include "hion/model/formats.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace hion::train {
namespace {

using Solver = model::StageSpec::Solver;

/// Rosenbrock-like residuals 10 (p1 − p0²), a (1 − p0), shifted per round so that every round
/// has another optimum. `poison`: the Jacobian is non-finite from its fourth evaluation on, after
/// Ceres has accepted steps (and, updating the state every iteration, written them to the
/// weights), so that the round fails in the middle.
struct RoundResiduals {
  double a = 1.0;
  bool poison = false;
  mutable int jacobians = 0;
  template <class T>
  bool operator()(const T* p, T* r) const {
    r[0] = T(10.0) * (p[1] - p[0] * p[0]);
    r[1] = T(a) * (T(1.0) - p[0]);
    if constexpr (!std::is_same_v<T, double>) {
      if (poison && ++jacobians > 3) r[0] = r[0] * std::numeric_limits<double>::quiet_NaN();
    }
    return true;
  }
};

std::vector<model::StageSpec> Schedule() {
  model::StageSpec lbfgs, lm;
  lbfgs.solver = Solver::kLbfgs;
  lbfgs.rounds = 2;
  lbfgs.iterations = 5;
  lm.solver = Solver::kLevenbergMarquardt;
  lm.rounds = 3;
  lm.iterations = 10;
  return {lbfgs, lm};
}

struct ScheduleRun {
  std::vector<std::pair<int, int>> rounds_added, rounds_done;
  std::vector<TrainingState> checkpoints;
  std::vector<double> last_radius;  // per solve: the trust-region radius of its last iteration
  int iterations_reported = 0, iterations_done = 0;
  ScheduleDivergence divergence;
  bool ok = false;
};

ScheduleRun RunFrom(TrainingState* state, int poisoned_stage = -1, int poisoned_round = -1) {
  ScheduleRun run;
  ScheduleHooks hooks;
  hooks.add_round = [&](int stage, int round, double* params, ceres::Problem* problem) {
    run.rounds_added.emplace_back(stage, round);
    auto* f = new RoundResiduals{1.0 + 0.5 * (2 * stage + round),
                                 stage == poisoned_stage && round == poisoned_round};
    problem->AddResidualBlock(new ceres::AutoDiffCostFunction<RoundResiduals, 2, 2>(f), nullptr,
                              params);
  };
  hooks.on_iteration = [&](const ScheduleIteration& it) {
    ++run.iterations_reported;
    EXPECT_EQ(it.params, state->params.data());
  };
  hooks.on_solve = [&](const SolveReport& s) { run.last_radius.push_back(s.radius); };
  hooks.on_round_done = [&](const ScheduleIteration& end, const TrainingState&) {
    run.rounds_done.emplace_back(end.stage, end.round);
    run.iterations_done += end.iteration;
  };
  hooks.on_checkpoint = [&](const TrainingState& s) { run.checkpoints.push_back(s); };
  hooks.checkpoint_seconds = 0.0;  // after every round
  run.ok = RunSchedule(Schedule(), 1, hooks, state, &run.divergence);
  return run;
}

TrainingState Fresh() {
  TrainingState s;
  s.params = {-1.2, 1.0};
  return s;
}

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(Schedule, RunsEveryRoundInOrderAndCountsTheIterations) {
  TrainingState state = Fresh();
  const ScheduleRun run = RunFrom(&state);
  ASSERT_TRUE(run.ok);
  const std::vector<std::pair<int, int>> expected = {{0, 0}, {0, 1}, {1, 0}, {1, 1}, {1, 2}};
  EXPECT_EQ(run.rounds_added, expected);
  EXPECT_EQ(run.rounds_done, expected);
  ASSERT_EQ(run.checkpoints.size(), expected.size());
  EXPECT_EQ(state.stage, 2);
  EXPECT_EQ(state.round, 0);
  // The iterations of every round (each reported once more, for iteration 0), at most as many
  // as scheduled (LM may converge exactly, zero tolerances notwithstanding).
  EXPECT_EQ(state.iterations, run.iterations_done);
  EXPECT_EQ(run.iterations_reported, state.iterations + 5);
  EXPECT_LE(state.iterations, 2 * 5 + 3 * 10);
  EXPECT_GE(state.iterations, 2 * 5 + 1);
  EXPECT_NE(state.params[0], -1.2);
}

TEST(Schedule, ResumedFromAnyCheckpointEndsOnTheSameBits) {
  TrainingState whole = Fresh();
  const ScheduleRun run = RunFrom(&whole);
  ASSERT_TRUE(run.ok);
  for (std::size_t i = 0; i + 1 < run.checkpoints.size(); ++i) {
    TrainingState resumed = run.checkpoints[i];
    const ScheduleRun rest = RunFrom(&resumed);
    ASSERT_TRUE(rest.ok);
    EXPECT_EQ(rest.rounds_added.size(), run.checkpoints.size() - 1 - i);
    EXPECT_TRUE(SameBits(resumed.params, whole.params)) << "resumed from checkpoint " << i;
    EXPECT_EQ(resumed.iterations, whole.iterations);
    EXPECT_EQ(resumed.trust_region_radius, whole.trust_region_radius);
  }
}

TEST(Schedule, CarriesTheRadiusOfLevenbergMarquardtOnly) {
  TrainingState state = Fresh();
  const ScheduleRun run = RunFrom(&state);
  ASSERT_TRUE(run.ok);
  ASSERT_EQ(run.checkpoints.size(), 5u);
  // L-BFGS rounds leave Ceres' default start radius alone.
  EXPECT_EQ(run.checkpoints[0].trust_region_radius, 1e4);
  EXPECT_EQ(run.checkpoints[1].trust_region_radius, 1e4);
  // Each LM round ends with the radius of its last iteration, where the next one starts.
  for (int k = 2; k < 5; ++k) {
    EXPECT_EQ(run.checkpoints[k].trust_region_radius, run.last_radius[k]) << "round " << k;
  }
  EXPECT_NE(run.checkpoints[2].trust_region_radius, 1e4);
}

TEST(Schedule, DivergenceRestoresTheRoundsStartAndSaysWhere) {
  TrainingState clean = Fresh();
  const ScheduleRun reference = RunFrom(&clean);
  ASSERT_TRUE(reference.ok);
  TrainingState state = Fresh();
  const ScheduleRun run = RunFrom(&state, 1, 1);
  EXPECT_FALSE(run.ok);
  EXPECT_EQ(run.divergence.stage, 1);
  EXPECT_EQ(run.divergence.round, 1);
  EXPECT_FALSE(run.divergence.what.empty());
  EXPECT_FALSE(run.divergence.solver_message.empty());
  // The state is the checkpoint after round (1, 0): the weights, position and counts it had.
  const TrainingState& before = reference.checkpoints[2];
  EXPECT_TRUE(SameBits(state.params, before.params));
  EXPECT_EQ(state.stage, 1);
  EXPECT_EQ(state.round, 1);
  EXPECT_EQ(state.iterations, before.iterations);
  EXPECT_EQ(run.checkpoints.size(), 3u);  // none for the diverged round
  EXPECT_EQ(run.rounds_done.size(), 3u);
}

// The cost reported with every iteration is that of the weights the round stands on: with a
// radius far too large, both LM solvers reject trials (Ceres reports a rejected trial's own,
// higher cost as its iteration's), and the reported costs never rise within a round.
TEST(Schedule, ReportsTheCostOfTheAcceptedWeightsOnly) {
  for (Solver solver : {Solver::kLevenbergMarquardt, Solver::kLevenbergMarquardtBlas}) {
    model::StageSpec lm;
    lm.solver = solver;
    lm.rounds = 2;
    lm.iterations = 25;
    TrainingState state = Fresh();
    state.trust_region_radius = 1e12;
    std::vector<std::vector<double>> costs(2);
    int rejected = 0;
    ScheduleHooks hooks;
    hooks.add_round = [&](int, int round, double* params, ceres::Problem* problem) {
      problem->AddResidualBlock(new ceres::AutoDiffCostFunction<RoundResiduals, 2, 2>(
                                    new RoundResiduals{1.0 + round, false}),
                                nullptr, params);
    };
    hooks.on_iteration = [&](const ScheduleIteration& it) { costs[it.round].push_back(it.cost); };
    hooks.on_solve = [&](const SolveReport& r) { rejected += r.iterations - r.accepted; };
    ASSERT_TRUE(RunSchedule({lm}, 1, hooks, &state, nullptr));
    EXPECT_GT(rejected, 0) << model::SolverName(solver);
    for (const auto& round : costs) {
      ASSERT_FALSE(round.empty());
      for (std::size_t i = 1; i < round.size(); ++i)
        EXPECT_LE(round[i], round[i - 1]) << model::SolverName(solver) << ", iteration " << i;
    }
  }
}

}  // namespace
}  // namespace hion::train
