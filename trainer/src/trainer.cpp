// Hion trainer — the schedule of Ceres solves. See trainer.h.
#include "hion/train/trainer.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <optional>
#include <utility>

#include <unistd.h>

#include <ceres/ceres.h>

#include "hion/cost.h"
#include "hion/finite.h"
#include "hion/initialization.h"
#include "hion/tmano.h"
#include "hion/train/collocation.h"
#include "hion/train/pmp_cost.h"
#include "hion/train/setup.h"
#include "hion/train/systems.h"

namespace hion::train {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}


/// RMS of each residual group (unscaled) of `params` on `points`.
template <class S>
ResidualReport GroupReport(const S& setup, double horizon,
                           const std::vector<typename S::Point>& points, const double* params) {
  using Model = typename S::Model;
  using L = PmpLayout<Model>;
  const PmpScales unit{1.0, 1.0, 1.0, 1.0};
  PmpCostFunction<Model, typename S::Cost> f(&*setup.model, &setup.cost, unit, horizon, {});
  std::array<double, L::kResiduals> r;
  double sums[4] = {0, 0, 0, 0};
  for (const auto& p : points) {
    if (!f.EvaluatePoint(p, params, r.data(), nullptr)) {
      r.fill(std::numeric_limits<double>::quiet_NaN());
    }
    int k = 0;
    for (int i = 0; i < L::kCostate; ++i, ++k) sums[0] += r[k] * r[k];
    for (int i = 0; i < L::kStationarity; ++i, ++k) sums[1] += r[k] * r[k];
    for (int i = 0; i < L::kTerminalState; ++i, ++k) sums[2] += r[k] * r[k];
    for (int i = 0; i < L::kTerminalCostate; ++i, ++k) sums[3] += r[k] * r[k];
  }
  const double n = static_cast<double>(points.size());
  auto rms = [n](double sum, int size) { return size > 0 ? std::sqrt(sum / (n * size)) : 0.0; };
  return {rms(sums[2], L::kTerminalState), rms(sums[0], L::kCostate),
          rms(sums[3], L::kTerminalCostate), rms(sums[1], L::kStationarity)};
}

/// Reports progress after every Ceres iteration and remembers LM's trust-region radius.
class ProgressCallback final : public ceres::IterationCallback {
 public:
  ProgressCallback(std::function<void(const ceres::IterationSummary&)> f) : f_(std::move(f)) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    f_(s);
    return ceres::SOLVER_CONTINUE;
  }

 private:
  std::function<void(const ceres::IterationSummary&)> f_;
};

template <class S>
bool RunSchedule(const S& setup, const TrainingConfig& config, TrainingState* state,
                 const TrainingObserver& observer, ResidualReport* final_report,
                 std::string* error) {
  using Model = typename S::Model;
  const Model& model = *setup.model;
  const double horizon = config.problem.horizon;
  const auto start = Clock::now();
  const double seconds_before = state->seconds;
  auto last_checkpoint = Clock::now();

  // ETA: remaining iterations of each solver at that solver's measured seconds per iteration
  // (an LM iteration costs ~20 L-BFGS ones), falling back to the overall rate.
  double solver_seconds[2] = {0, 0};
  long solver_iterations[2] = {0, 0};
  auto eta = [&](int stage, int round, int iteration) {
    double overall_s = solver_seconds[0] + solver_seconds[1];
    long overall_n = solver_iterations[0] + solver_iterations[1];
    double seconds = 0.0;
    for (int s = stage; s < static_cast<int>(config.schedule.size()); ++s) {
      const StageSpec& spec = config.schedule[s];
      long left = static_cast<long>(spec.rounds) * spec.iterations;
      if (s == stage) left -= static_cast<long>(round) * spec.iterations + iteration;
      const int k = spec.solver == StageSpec::Solver::kLbfgs ? 0 : 1;
      const double rate = solver_iterations[k] > 0 ? solver_seconds[k] / solver_iterations[k]
                          : overall_n > 0           ? overall_s / overall_n
                                                    : 0.0;
      seconds += rate * std::max(0L, left);
    }
    return seconds;
  };

  std::vector<typename S::Point> points;
  for (int stage = state->stage; stage < static_cast<int>(config.schedule.size()); ++stage) {
    const StageSpec& spec = config.schedule[stage];
    for (int round = stage == state->stage ? state->round : 0; round < spec.rounds; ++round) {
      points = DrawCollocationPoints<S::N, 1>(config.problem, spec.points,
                                              RoundSeed(config.seed, stage, round),
                                              spec.time_power);
      const PmpScales scales = PmpScales::For<Model>(config.weights, spec.points);
      const std::size_t half = points.size() / 2;
      ceres::Problem problem;
      for (int shard = 0; shard < 2; ++shard) {
        std::vector<typename S::Point> part(points.begin() + (shard == 0 ? 0 : half),
                                            shard == 0 ? points.begin() + half : points.end());
        if (part.empty()) continue;
        problem.AddResidualBlock(
            new PmpCostFunction<Model, typename S::Cost>(&model, &setup.cost, scales, horizon,
                                                         std::move(part)),
            nullptr, state->params.data());
      }

      ceres::Solver::Options options;
      options.num_threads = config.threads;
      options.max_num_iterations = spec.iterations;
      options.function_tolerance = 0.0;
      options.gradient_tolerance = 0.0;
      options.parameter_tolerance = 0.0;
      options.logging_type = ceres::SILENT;
      options.update_state_every_iteration = true;
      if (spec.solver == StageSpec::Solver::kLbfgs) {
        options.minimizer_type = ceres::LINE_SEARCH;
        options.line_search_direction_type = ceres::LBFGS;
      } else {
        options.minimizer_type = ceres::TRUST_REGION;
        options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
        options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
        if (const char* lib = std::getenv("HION_DENSE_LIBRARY"); lib && std::string(lib) == "lapack")
          options.dense_linear_algebra_library_type = ceres::LAPACK;
        options.initial_trust_region_radius = state->trust_region_radius;
        options.max_trust_region_radius = 1e16;
      }
      double radius = state->trust_region_radius;
      const int solver_kind = spec.solver == StageSpec::Solver::kLbfgs ? 0 : 1;
      const auto round_start = Clock::now();
      int iterations_seen = 0;
      double round_seconds_counted = 0.0;
      auto last_groups = Clock::now() - std::chrono::hours(1);
      ProgressCallback callback([&](const ceres::IterationSummary& it) {
        radius = it.trust_region_radius;
        if (it.iteration > iterations_seen) {  // fold this round's rate in as it goes
          solver_seconds[solver_kind] += SecondsSince(round_start) - round_seconds_counted;
          round_seconds_counted = SecondsSince(round_start);
          solver_iterations[solver_kind] += it.iteration - iterations_seen;
          iterations_seen = it.iteration;
        }
        if (!observer.on_progress) return;
        TrainingProgress p;
        p.stage = stage;
        p.stages = static_cast<int>(config.schedule.size());
        p.round = round;
        p.rounds = spec.rounds;
        p.iteration = it.iteration;
        p.cost = it.cost;
        p.elapsed = seconds_before + SecondsSince(start);
        p.eta = eta(stage, round, it.iteration);
        if (std::chrono::duration<double>(Clock::now() - last_groups).count() >=
            observer.progress_seconds) {
          p.groups = GroupReport(setup, horizon, points, state->params.data());
          p.has_groups = true;
          last_groups = Clock::now();
        }
        observer.on_progress(p);
      });
      options.callbacks.push_back(&callback);

      const std::vector<double> before = state->params;
      ceres::Solver::Summary summary;
      ceres::Solve(options, &problem, &summary);
      if (observer.on_solve_report) observer.on_solve_report(summary.FullReport());
      if (summary.termination_type == ceres::FAILURE || !std::isfinite(summary.final_cost) ||
          !AllFinite(state->params)) {
        const char* what = !AllFinite(state->params)           ? "non-finite weights"
                           : !std::isfinite(summary.final_cost) ? "non-finite cost"
                                                                : "the solver failed";
        state->params = before;
        // 1-based, as the progress lines count.
        *error = "training diverged (" + std::string(what) + ") at stage " +
                 std::to_string(stage + 1) + "/" + std::to_string(config.schedule.size()) +
                 ", round " + std::to_string(round + 1) + "/" + std::to_string(spec.rounds) +
                 " (Ceres: " + summary.message + ")";
        return false;
      }
      const int iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);
      state->iterations += iterations;
      if (spec.solver == StageSpec::Solver::kLevenbergMarquardt) state->trust_region_radius = radius;
      state->stage = round + 1 < spec.rounds ? stage : stage + 1;
      state->round = round + 1 < spec.rounds ? round + 1 : 0;
      state->seconds = seconds_before + SecondsSince(start);
      const bool last = state->stage >= static_cast<int>(config.schedule.size());
      if (observer.on_checkpoint &&
          (last || std::chrono::duration<double>(Clock::now() - last_checkpoint).count() >=
                       config.checkpoint_seconds)) {
        observer.on_checkpoint(*state);
        last_checkpoint = Clock::now();
      }
    }
  }
  if (points.empty()) {  // resumed after the last round: report on the last round's points
    const int stage = static_cast<int>(config.schedule.size()) - 1;
    const StageSpec& last = config.schedule[stage];
    points = DrawCollocationPoints<S::N, 1>(config.problem, last.points,
                                            RoundSeed(config.seed, stage, last.rounds - 1),
                                            last.time_power);
  }
  *final_report = GroupReport(setup, horizon, points, state->params.data());
  return true;
}

}  // namespace

bool CountParams(const ProblemSpec& problem, const NetworkSpec& state_network,
                 const NetworkSpec& costate_network, int* state_params, int* costate_params,
                 std::string* error) {
  return WithSetup(problem, state_network, costate_network, error, [&](const auto& setup) {
    *state_params = setup.model->state_generator().num_params();
    *costate_params = setup.model->costate_generator().num_params();
    return true;
  });
}

bool CheckTrainingMemory(const TrainingConfig& config, std::string* error) {
  return WithSetup(config.problem, config.state_network, config.costate_network, error,
                   [&](const auto& setup) {
    using L = PmpLayout<typename std::decay_t<decltype(setup)>::Model>;
    const double params = setup.model->num_params();
    const long pages = ::sysconf(_SC_PHYS_PAGES), page_size = ::sysconf(_SC_PAGESIZE);
    const double available = pages > 0 && page_size > 0 ? double(pages) * double(page_size) : 0.0;
    const auto gb = [](double bytes) {
      char buffer[32];
      std::snprintf(buffer, sizeof buffer, "%.3g GB", bytes / 1e9);
      return std::string(buffer);
    };
    for (std::size_t i = 0; i < config.schedule.size(); ++i) {
      const StageSpec& stage = config.schedule[i];
      // The dense Jacobian of the two residual blocks, and for LM the dense normal matrix;
      // a few copies of the parameter vector.
      const bool lm = stage.solver == StageSpec::Solver::kLevenbergMarquardt;
      const double jacobian = 8.0 * double(stage.points) * L::kResiduals * params;
      const double normal = lm ? 8.0 * params * params : 0.0;
      const double bytes = jacobian + normal + 8.0 * 16 * params;
      if (available > 0 && bytes > available) {
        *error = "schedule[" + std::to_string(i) + "]: needs about " + gb(bytes) +
                 " of memory (" + std::to_string(setup.model->num_params()) +
                 " parameters; a " + std::to_string(stage.points) + "-point Jacobian" +
                 (lm ? " and the " + std::to_string(setup.model->num_params()) + "^2 normal "
                       "matrix of Levenberg-Marquardt" : std::string()) +
                 "), more than the " + gb(available) + " of this machine";
        return false;
      }
    }
    return true;
  });
}

bool InitialParams(const TrainingConfig& config, std::vector<double>* params, std::string* error) {
  return WithSetup(config.problem, config.state_network, config.costate_network, error,
                   [&](const auto& setup) {
                     const auto& model = *setup.model;
                     params->assign(static_cast<std::size_t>(model.num_params()), 0.0);
                     InitializeUniform(model.state_generator(), SplitMix64(config.seed), params->data());
                     InitializeUniform(model.costate_generator(), SplitMix64(config.seed + 1),
                                       params->data() + model.costate_offset());
                     return true;
                   });
}

bool Train(const TrainingConfig& config, TrainingState state, const std::string& parent,
           const TrainingObserver& observer, WeightsFile* out, std::string* error) {
  if (config.schedule.empty()) {
    *error = "schedule: no stages to run";
    return false;
  }
  if (!CheckTrainingMemory(config, error)) return false;
  return WithSetup(config.problem, config.state_network, config.costate_network, error,
                   [&](const auto& setup) {
                     const auto& model = *setup.model;
                     if (static_cast<int>(state.params.size()) != model.num_params()) {
                       *error = "initial weights: expected " + std::to_string(model.num_params()) +
                                " parameters for this architecture, found " +
                                std::to_string(state.params.size());
                       return false;
                     }
                     if (!AllFinite(state.params)) {
                       *error = "initial weights: non-finite parameter";
                       return false;
                     }
                     ResidualReport report;
                     if (!RunSchedule(setup, config, &state, observer, &report, error)) return false;
                     WeightsFile w;
                     w.problem = config.problem;
                     w.state_network = config.state_network;
                     w.costate_network = config.costate_network;
                     const auto split = state.params.begin() + model.costate_offset();
                     w.state_params.assign(state.params.begin(), split);
                     w.costate_params.assign(split, state.params.end());
                     w.provenance.config = config;
                     w.provenance.parent = parent;
                     w.provenance.iterations = state.iterations;
                     w.provenance.residuals = report;
                     *out = std::move(w);
                     return true;
                   });
}

bool EvaluateResiduals(const WeightsFile& weights, const ResidualWeights& /*residual_weights*/,
                       int points, std::uint64_t seed, ResidualReport* report,
                       std::string* error) {
  return WithSetup(weights.problem, weights.state_network, weights.costate_network, error,
                   [&](const auto& setup) {
                     using S = std::decay_t<decltype(setup)>;
                     const std::vector<double> params = FlatParams(weights);
                     if (static_cast<int>(params.size()) != setup.model->num_params()) {
                       *error = "weights: parameter count does not match the architecture";
                       return false;
                     }
                     const auto pts = DrawCollocationPoints<S::N, 1>(weights.problem, points, seed);
                     *report = GroupReport(setup, weights.problem.horizon, pts, params.data());
                     return true;
                   });
}

}  // namespace hion::train
