// Hion trainer — the schedule runner. See schedule.h.
#include "hion/train/schedule.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <utility>

#include "hion/finite.h"

namespace hion::train {
namespace {

using Clock = std::chrono::steady_clock;
using Solver = model::StageSpec::Solver;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

int SolverIndex(Solver solver) { return solver == Solver::kLbfgs ? 0 : 1; }

/// The ETA: the iterations still scheduled, each at its solver's measured seconds per iteration
/// (an LM iteration costs ~20 L-BFGS ones), falling back to the overall rate.
class RemainingTime {
 public:
  explicit RemainingTime(const std::vector<model::StageSpec>& schedule) : schedule_(schedule) {}

  /// Folds in `iterations` more iterations of `solver` that took `seconds`.
  void Count(Solver solver, int iterations, double seconds) {
    seconds_[SolverIndex(solver)] += seconds;
    iterations_[SolverIndex(solver)] += iterations;
  }

  /// Seconds left from iteration `iteration` of round `round` of stage `stage` on.
  double From(int stage, int round, int iteration) const {
    const double overall_s = seconds_[0] + seconds_[1];
    const long overall_n = iterations_[0] + iterations_[1];
    double seconds = 0.0;
    for (int s = stage; s < static_cast<int>(schedule_.size()); ++s) {
      const model::StageSpec& spec = schedule_[s];
      long left = static_cast<long>(spec.rounds) * spec.iterations;
      if (s == stage) left -= static_cast<long>(round) * spec.iterations + iteration;
      const int k = SolverIndex(spec.solver);
      const double rate = iterations_[k] > 0 ? seconds_[k] / iterations_[k]
                          : overall_n > 0    ? overall_s / overall_n
                                             : 0.0;
      seconds += rate * std::max(0L, left);
    }
    return seconds;
  }

 private:
  const std::vector<model::StageSpec>& schedule_;
  double seconds_[2] = {0, 0};
  long iterations_[2] = {0, 0};
};

/// Zero tolerances: a stage runs its iterations. LM starts from `radius`.
ceres::Solver::Options SolverOptions(const model::StageSpec& spec, int threads, double radius) {
  ceres::Solver::Options options;
  options.num_threads = threads;
  options.max_num_iterations = spec.iterations;
  options.function_tolerance = 0.0;
  options.gradient_tolerance = 0.0;
  options.parameter_tolerance = 0.0;
  options.logging_type = ceres::SILENT;
  options.update_state_every_iteration = true;
  if (spec.solver == Solver::kLbfgs) {
    options.minimizer_type = ceres::LINE_SEARCH;
    options.line_search_direction_type = ceres::LBFGS;
  } else {
    options.minimizer_type = ceres::TRUST_REGION;
    options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
    if (const char* lib = std::getenv("HION_DENSE_LIBRARY"); lib && std::string(lib) == "lapack")
      options.dense_linear_algebra_library_type = ceres::LAPACK;
    options.initial_trust_region_radius = radius;
    options.max_trust_region_radius = 1e16;
  }
  return options;
}

/// The one iteration callback: remembers LM's radius, times the solver, reports the iteration.
class RoundCallback final : public ceres::IterationCallback {
 public:
  RoundCallback(int stage, int round, const model::StageSpec& spec, const TrainingState& state,
                double seconds_before, Clock::time_point run_start, RemainingTime* remaining,
                const ScheduleHooks& hooks)
      : stage_(stage), round_(round), spec_(spec), state_(state), seconds_before_(seconds_before),
        run_start_(run_start), remaining_(remaining), hooks_(hooks),
        radius_(state.trust_region_radius) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
    radius_ = it.trust_region_radius;
    if (it.iteration > iterations_seen_) {  // fold this round's rate in as it goes
      const double seconds = SecondsSince(round_start_);
      remaining_->Count(spec_.solver, it.iteration - iterations_seen_, seconds - seconds_counted_);
      seconds_counted_ = seconds;
      iterations_seen_ = it.iteration;
    }
    if (hooks_.on_iteration) {
      ScheduleIteration i;
      i.stage = stage_;
      i.round = round_;
      i.iteration = it.iteration;
      i.cost = it.cost;
      i.params = state_.params.data();
      i.elapsed = seconds_before_ + SecondsSince(run_start_);
      i.eta = remaining_->From(stage_, round_, it.iteration);
      hooks_.on_iteration(i);
    }
    return ceres::SOLVER_CONTINUE;
  }

  /// The trust-region radius of the last iteration (the round's start value before any).
  double radius() const { return radius_; }

 private:
  const int stage_, round_;
  const model::StageSpec& spec_;
  const TrainingState& state_;
  const double seconds_before_;
  const Clock::time_point run_start_, round_start_ = Clock::now();
  RemainingTime* remaining_;
  const ScheduleHooks& hooks_;
  double radius_;
  int iterations_seen_ = 0;
  double seconds_counted_ = 0.0;
};

/// Why a finished solve counts as diverged, or null when it does not.
const char* DivergenceOf(const ceres::Solver::Summary& summary, const std::vector<double>& params) {
  if (!AllFinite(params)) return "non-finite weights";
  if (!std::isfinite(summary.final_cost)) return "non-finite cost";
  if (summary.termination_type == ceres::FAILURE) return "the solver failed";
  return nullptr;
}

/// Moves `state` past round `round` of stage `stage` of `schedule`.
void AdvancePast(const std::vector<model::StageSpec>& schedule, int stage, int round,
                 TrainingState* state) {
  const model::StageSpec& spec = schedule[stage];
  state->stage = round + 1 < spec.rounds ? stage : stage + 1;
  state->round = round + 1 < spec.rounds ? round + 1 : 0;
}

}  // namespace

bool RunSchedule(const std::vector<model::StageSpec>& schedule, int threads,
                 const ScheduleHooks& hooks, TrainingState* state,
                 ScheduleDivergence* divergence) {
  const auto start = Clock::now();
  const double seconds_before = state->seconds;
  auto last_checkpoint = Clock::now();
  RemainingTime remaining(schedule);
  for (int stage = state->stage; stage < static_cast<int>(schedule.size()); ++stage) {
    const model::StageSpec& spec = schedule[stage];
    for (int round = stage == state->stage ? state->round : 0; round < spec.rounds; ++round) {
      ceres::Problem problem;
      hooks.add_round(stage, round, state->params.data(), &problem);
      ceres::Solver::Options options = SolverOptions(spec, threads, state->trust_region_radius);
      RoundCallback callback(stage, round, spec, *state, seconds_before, start, &remaining, hooks);
      options.callbacks.push_back(&callback);

      const std::vector<double> before = state->params;
      ceres::Solver::Summary summary;
      ceres::Solve(options, &problem, &summary);
      if (hooks.on_solve) hooks.on_solve(summary);
      if (const char* what = DivergenceOf(summary, state->params)) {
        state->params = before;
        if (divergence) *divergence = {stage, round, what, summary.message};
        return false;
      }
      const int iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);
      state->iterations += iterations;
      if (spec.solver == Solver::kLevenbergMarquardt) state->trust_region_radius = callback.radius();
      AdvancePast(schedule, stage, round, state);
      state->seconds = seconds_before + SecondsSince(start);
      if (hooks.on_round_done) {
        ScheduleIteration end;
        end.stage = stage;
        end.round = round;
        end.iteration = iterations;
        end.cost = summary.final_cost;
        end.params = state->params.data();
        end.elapsed = state->seconds;
        end.eta = remaining.From(state->stage, state->round, 0);
        hooks.on_round_done(end, *state);
      }
      const bool last = state->stage >= static_cast<int>(schedule.size());
      if (hooks.on_checkpoint && (last || SecondsSince(last_checkpoint) >= hooks.checkpoint_seconds)) {
        hooks.on_checkpoint(*state);
        last_checkpoint = Clock::now();
      }
    }
  }
  return true;
}

ScheduleProgress ProgressOf(const ScheduleIteration& it, const std::vector<model::StageSpec>& schedule) {
  ScheduleProgress p;
  p.stage = it.stage;
  p.stages = static_cast<int>(schedule.size());
  p.round = it.round;
  p.rounds = schedule[it.stage].rounds;
  p.iteration = it.iteration;
  p.cost = it.cost;
  p.elapsed = it.elapsed;
  p.eta = it.eta;
  return p;
}

std::string DescribeDivergence(const ScheduleDivergence& divergence,
                               const std::vector<model::StageSpec>& schedule) {
  return "training diverged (" + divergence.what + ") at stage " +
         std::to_string(divergence.stage + 1) + "/" + std::to_string(schedule.size()) +
         ", round " + std::to_string(divergence.round + 1) + "/" +
         std::to_string(schedule[divergence.stage].rounds) +
         " (Ceres: " + divergence.ceres_message + ")";
}

}  // namespace hion::train
