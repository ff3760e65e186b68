// Hion trainer — the schedule runner. See schedule.h.
#include "hion/train/schedule.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <utility>

#include "hion/finite.h"
#include "hion/train/levenberg_marquardt.h"
#include "hion/model/resources.h"

namespace hion::train {
namespace {

using Clock = std::chrono::steady_clock;
using Solver = model::StageSpec::Solver;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

int SolverIndex(Solver solver) { return static_cast<int>(solver); }
constexpr int kSolvers = 3;

/// The ETA: the iterations still scheduled, each at its solver's measured seconds per
/// iteration and collocation point (an iteration's work grows with its points: the Jacobian,
/// and for LM the normal matrix, are linear in them; an LM iteration costs ~20 L-BFGS ones),
/// falling back to the overall rate. So a stage with other points than the last starts with
/// an ETA of its own size.
class RemainingTime {
 public:
  explicit RemainingTime(const std::vector<model::StageSpec>& schedule) : schedule_(schedule) {}

  /// Folds in `iterations` more iterations of `solver` on `points` points that took `seconds`.
  void Count(Solver solver, int iterations, int points, double seconds) {
    seconds_[SolverIndex(solver)] += seconds;
    work_[SolverIndex(solver)] += double(iterations) * points;
  }

  /// Seconds left from iteration `iteration` of round `round` of stage `stage` on; −1 before
  /// any iteration was timed.
  double From(int stage, int round, int iteration) const {
    double overall_s = 0.0, overall_work = 0.0;
    for (int k = 0; k < kSolvers; ++k) overall_s += seconds_[k], overall_work += work_[k];
    if (overall_work == 0) return -1.0;  // nothing measured yet
    double seconds = 0.0;
    for (int s = stage; s < static_cast<int>(schedule_.size()); ++s) {
      const model::StageSpec& spec = schedule_[s];
      long left = static_cast<long>(spec.rounds) * spec.iterations;
      if (s == stage) left -= static_cast<long>(round) * spec.iterations + iteration;
      const int k = SolverIndex(spec.solver);
      const double rate = work_[k] > 0     ? seconds_[k] / work_[k]
                          : overall_work > 0 ? overall_s / overall_work
                                             : 0.0;
      seconds += rate * double(std::max(0L, left)) * spec.points;
    }
    return seconds;
  }

 private:
  const std::vector<model::StageSpec>& schedule_;
  double seconds_[kSolvers] = {0, 0, 0};
  double work_[kSolvers] = {0, 0, 0};  ///< iterations × points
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

/// Every iteration of a round, from either solver: remembers LM's radius, times the solver,
/// reports the iteration.
class RoundObserver {
 public:
  RoundObserver(int stage, int round, const model::StageSpec& spec, const TrainingState& state,
                double seconds_before, Clock::time_point run_start, RemainingTime* remaining,
                const ScheduleHooks& hooks)
      : stage_(stage), round_(round), spec_(spec), state_(state), seconds_before_(seconds_before),
        run_start_(run_start), remaining_(remaining), hooks_(hooks),
        radius_(state.trust_region_radius) {}

  void Iteration(int iteration, double cost, double radius) {
    radius_ = radius;
    if (iteration > iterations_seen_) {  // fold this round's rate in as it goes
      const double seconds = SecondsSince(round_start_);
      remaining_->Count(spec_.solver, iteration - iterations_seen_, spec_.points,
                        seconds - seconds_counted_);
      seconds_counted_ = seconds;
      iterations_seen_ = iteration;
    }
    if (hooks_.on_iteration) {
      ScheduleIteration i;
      i.stage = stage_;
      i.round = round_;
      i.iteration = iteration;
      i.cost = cost;
      i.params = state_.params.data();
      i.elapsed = seconds_before_ + SecondsSince(run_start_);
      i.eta = remaining_->From(stage_, round_, iteration);
      hooks_.on_iteration(i);
    }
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

/// Ceres' callback, handing each iteration to the round's observer.
class CeresCallback final : public ceres::IterationCallback {
 public:
  explicit CeresCallback(RoundObserver* observer) : observer_(observer) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
    // Ceres reports a rejected trial's own cost as the iteration's; the weights stay where the
    // last accepted step left them, and so does the cost reported here.
    if (it.iteration == 0 || it.step_is_successful) cost_ = it.cost;
    observer_->Iteration(it.iteration, cost_, it.trust_region_radius);
    return ceres::SOLVER_CONTINUE;
  }

 private:
  RoundObserver* observer_;
  double cost_ = 0.0;
};

/// One round's solve on `problem` from `params`, by the stage's solver. False when the solver
/// failed; the report says what it did.
bool SolveRound(const model::StageSpec& spec, int threads, double radius, ceres::Problem* problem,
                double* params, int num_params, RoundObserver* observer, SolveReport* report) {
  if (spec.solver == Solver::kLevenbergMarquardtBlas) {
    std::vector<ceres::ResidualBlockId> ids;
    problem->GetResidualBlocks(&ids);
    std::vector<const ceres::CostFunction*> blocks;
    for (ceres::ResidualBlockId id : ids) blocks.push_back(problem->GetCostFunctionForResidualBlock(id));
    LevenbergMarquardtOptions options;
    options.max_iterations = spec.iterations;
    options.initial_radius = radius;
    options.threads = threads;
    options.precision = spec.precision == model::StageSpec::Precision::kMixed
                            ? LevenbergMarquardtOptions::Precision::kMixed
                            : LevenbergMarquardtOptions::Precision::kDouble;
    options.on_iteration = [&](int iteration, double cost, double r, bool) {
      observer->Iteration(iteration, cost, r);
    };
    LevenbergMarquardtSummary summary;
    SolveLevenbergMarquardt(blocks, num_params, params, options, &summary);
    report->initial_cost = summary.initial_cost;
    report->final_cost = summary.final_cost;
    report->iterations = summary.iterations;
    report->accepted = summary.accepted;
    report->radius = summary.radius;
    report->jacobian_seconds = summary.jacobian_seconds + summary.residual_seconds;
    report->linear_solver_seconds = summary.normal_seconds + summary.solve_seconds;
    report->total_seconds = summary.total_seconds;
    report->text = summary.Report();
    report->message = summary.message;
    return !summary.failed;
  }
  ceres::Solver::Options options = SolverOptions(spec, threads, radius);
  CeresCallback callback(observer);
  options.callbacks.push_back(&callback);
  ceres::Solver::Summary summary;
  ceres::Solve(options, problem, &summary);
  report->initial_cost = summary.initial_cost;
  report->final_cost = summary.final_cost;
  report->iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);
  report->accepted = summary.num_successful_steps;
  report->radius = observer->radius();
  report->jacobian_seconds = summary.jacobian_evaluation_time_in_seconds +
                             summary.residual_evaluation_time_in_seconds;
  report->linear_solver_seconds = summary.linear_solver_time_in_seconds;
  report->total_seconds = summary.total_time_in_seconds;
  report->text = summary.FullReport();
  report->message = summary.message;
  return summary.termination_type != ceres::FAILURE;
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
      RoundObserver observer(stage, round, spec, *state, seconds_before, start, &remaining, hooks);
      const std::vector<double> before = state->params;
      SolveReport report;
      const bool solved = SolveRound(spec, threads, state->trust_region_radius, &problem,
                                     state->params.data(), static_cast<int>(state->params.size()),
                                     &observer, &report);
      if (hooks.on_solve) hooks.on_solve(report);
      const char* what = !AllFinite(state->params)        ? "non-finite weights"
                         : !std::isfinite(report.final_cost) ? "non-finite cost"
                         : !solved                            ? "the solver failed"
                                                              : nullptr;
      if (what) {
        state->params = before;
        if (divergence) *divergence = {stage, round, what, report.message};
        return false;
      }
      const int iterations = report.iterations;
      state->iterations += iterations;
      if (model::FormsNormalMatrix(spec.solver)) state->trust_region_radius = report.radius;
      AdvancePast(schedule, stage, round, state);
      state->seconds = seconds_before + SecondsSince(start);
      if (hooks.on_round_done) {
        ScheduleIteration end;
        end.stage = stage;
        end.round = round;
        end.iteration = iterations;
        end.cost = report.final_cost;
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

bool CheckScheduleMemory(const std::vector<model::StageSpec>& schedule, int residuals_per_point,
                         double params, double bytes_per_point, std::string* error) {
  const std::string count = std::to_string(static_cast<long long>(params));
  for (std::size_t i = 0; i < schedule.size(); ++i) {
    const model::StageSpec& stage = schedule[i];
    const double jacobian = 8.0 * double(stage.points) * residuals_per_point * params;
    double bytes = jacobian + double(stage.points) * bytes_per_point + 8.0 * 16 * params;
    switch (stage.solver) {
      case Solver::kLbfgs: break;
      case Solver::kLevenbergMarquardt: bytes += 8.0 * params * params; break;
      case Solver::kLevenbergMarquardtBlas:  // JᵀJ and its damped copy; mixed: a float J too
        bytes += stage.precision == model::StageSpec::Precision::kMixed
                     ? jacobian / 2 + 8.0 * params * params
                     : 16.0 * params * params;
        break;
    }
    const bool lm = model::FormsNormalMatrix(stage.solver);
    const std::string work =
        "schedule[" + std::to_string(i) + "] (" + count + " parameters; a " +
        std::to_string(stage.points) + "-point Jacobian" +
        (lm ? " and the " + count + "^2 normal matrix of Levenberg-Marquardt)" : ")");
    if (!model::CheckMemory(bytes, work, error)) return false;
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
         " (" + (schedule[divergence.stage].solver == Solver::kLevenbergMarquardtBlas ? "lm_blas"
                                                                                 : "Ceres") +
         ": " + divergence.solver_message + ")";
}

}  // namespace hion::train
