// Hion trainer — the schedule runner: the stages of Ceres solves that hion-train's trainer
// (trainer.cpp) and the PINC baseline's trainer (baselines/src/pinc_training.cpp) both run.
//
// Each stage of a schedule (model::StageSpec) runs `rounds` solves of `iterations` iterations,
// L-BFGS (line search) or Levenberg–Marquardt with a dense normal Cholesky solver
// (HION_DENSE_LIBRARY=lapack: LAPACK's), with zero tolerances (no early stop). Before each round
// the caller adds that round's residual blocks (fresh points) to a new ceres::Problem. LM's
// trust-region radius is carried from one LM round to the next, since Ceres resets it at every
// Solve(). A round whose solve fails or leaves a non-finite cost or weights restores the weights
// it started from and ends the run. Between rounds the state is a resumable checkpoint.
//
// What differs between the trainers (the points and the residual blocks, what is reported) comes
// through ScheduleHooks; the runner has one ceres::IterationCallback, which reports every
// iteration to ScheduleHooks::on_iteration.
#ifndef HION_TRAIN_SCHEDULE_H_
#define HION_TRAIN_SCHEDULE_H_

#include <functional>
#include <string>
#include <vector>

#include <ceres/ceres.h>

#include "hion/model/spec.h"
#include "hion/train/trainer.h"

namespace hion::train {

/// One Ceres iteration of a schedule run (or, to ScheduleHooks::on_round_done, a round's end).
struct ScheduleIteration {
  int stage = 0, round = 0;      ///< 0-based
  int iteration = 0;             ///< within the round's solve; at a round's end, its iterations
  double cost = 0.0;             ///< Ceres cost (½ Σ r²) at this iterate
  const double* params = nullptr;  ///< the weights at this iterate (TrainingState::params)
  double elapsed = 0.0;          ///< seconds, including TrainingState::seconds of earlier runs
  double eta = 0.0;              ///< seconds, from the iterations still scheduled; −1: unknown yet
};

/// Where and why a schedule run stopped early.
struct ScheduleDivergence {
  int stage = 0, round = 0;     ///< 0-based
  std::string what;             ///< "non-finite weights", "non-finite cost" or "the solver failed"
  std::string solver_message;   ///< the solver's own word on why it stopped
};

/// What a schedule run needs from its trainer; all but add_round optional.
struct ScheduleHooks {
  /// Draws the points of round `round` of stage `stage` and adds their residual blocks, on the
  /// parameter block `params`, to `problem`.
  std::function<void(int stage, int round, double* params, ceres::Problem* problem)> add_round;
  /// After every Ceres iteration of every round, iteration 0 included.
  std::function<void(const ScheduleIteration&)> on_iteration;
  /// After every solve, before its result is checked.
  std::function<void(const SolveReport&)> on_solve;
  /// After every round that stayed finite, the state already advanced past it.
  std::function<void(const ScheduleIteration&, const TrainingState&)> on_round_done;
  /// After a round, when checkpoint_seconds have passed since the run started or since the last
  /// checkpoint, and after the last round.
  std::function<void(const TrainingState&)> on_checkpoint;
  double checkpoint_seconds = 0.0;
};

/// Runs `schedule` from the round `state` names (stage, round) to its end, updating `state`
/// after every round. Ceres evaluates residuals on `threads` threads. Returns false, with
/// `state` as before the round that diverged, and fills `divergence` (may be null) on a Ceres
/// failure or a non-finite cost or weights.
bool RunSchedule(const std::vector<model::StageSpec>& schedule, int threads,
                 const ScheduleHooks& hooks, TrainingState* state,
                 ScheduleDivergence* divergence);

/// Fails, naming the stage, when a stage of `schedule` would need more memory than the machine
/// has: its dense Jacobian (`residuals_per_point` rows a point), the normal matrices of the LM
/// solvers, `bytes_per_point` of the trainer's own per point, a few parameter vectors.
bool CheckScheduleMemory(const std::vector<model::StageSpec>& schedule, int residuals_per_point,
                         double params, double bytes_per_point, std::string* error);

/// The progress report of iteration `it` of a run of `schedule`.
ScheduleProgress ProgressOf(const ScheduleIteration& it, const std::vector<model::StageSpec>& schedule);

/// "training diverged (what) at stage s/S, round r/R (Ceres: message)", 1-based as the progress
/// lines count: the one wording of both trainers' error.
std::string DescribeDivergence(const ScheduleDivergence& divergence,
                               const std::vector<model::StageSpec>& schedule);

}  // namespace hion::train

#endif  // HION_TRAIN_SCHEDULE_H_
