// Hion trainer — the schedule of Ceres solves. See trainer.h.
#include "hion/train/trainer.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <utility>

#include <unistd.h>

#include <ceres/ceres.h>

#include "hion/cost.h"
#include "hion/finite.h"
#include "hion/initialization.h"
#include "hion/tmano.h"
#include "hion/train/collocation.h"
#include "hion/train/evaluation.h"
#include "hion/train/pmp_cost.h"
#include "hion/train/schedule.h"
#include "hion/model/formats.h"
#include "hion/model/resources.h"
#include "hion/model/setup.h"
#include "hion/model/systems.h"

namespace hion::train {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}


/// RMS of each residual group (unscaled) of `params` on `points`.
template <class S>
model::ResidualReport GroupReport(const S& setup, double horizon,
                           const std::vector<CollocationPoint<S::N, 1>>& points, const double* params) {
  using Model = typename S::Model;
  using L = PmpLayout<Model>;
  const PmpScales unit{1.0, 1.0, 1.0, 1.0};
  PmpCostFunction<Model, typename S::Cost> f(&*setup.model, &setup.cost, unit, horizon, {},
                                             setup.box);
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

/// The trainer's part of a schedule run (schedule.h): PMP residual blocks on each round's
/// collocation points, progress with residual groups at most every progress_seconds.
template <class S>
bool RunTrainingSchedule(const S& setup, const model::TrainingConfig& config, TrainingState* state,
                         const TrainingObserver& observer, model::ResidualReport* final_report,
                         std::string* error) {
  using Model = typename S::Model;
  const double horizon = config.problem.horizon;
  std::vector<CollocationPoint<S::N, 1>> points;  // the running round's
  auto last_groups = Clock::now();

  ScheduleHooks hooks;
  hooks.add_round = [&](int stage, int round, double* params, ceres::Problem* problem) {
    const model::StageSpec& spec = config.schedule[stage];
    points = DrawCollocationPoints<S::N, 1>(config.problem, spec.points,
                                            RoundSeed(config.seed, stage, round), spec.time_power,
                                            spec.toward_rest);
    const PmpScales scales = PmpScales::For<Model>(config.weights, spec.points);
    const std::size_t half = points.size() / 2;
    for (int shard = 0; shard < 2; ++shard) {
      std::vector<CollocationPoint<S::N, 1>> part(points.begin() + (shard == 0 ? 0 : half),
                                                  shard == 0 ? points.begin() + half : points.end());
      if (part.empty()) continue;
      problem->AddResidualBlock(new PmpCostFunction<Model, typename S::Cost>(
                                    &*setup.model, &setup.cost, scales, horizon, std::move(part),
                                    setup.box),
                                nullptr, params);
    }
    last_groups = Clock::now() - std::chrono::hours(1);  // every round reports its groups first
  };
  if (observer.on_progress) {
    hooks.on_iteration = [&](const ScheduleIteration& it) {
      TrainingProgress p;
      static_cast<ScheduleProgress&>(p) = ProgressOf(it, config.schedule);
      if (SecondsSince(last_groups) >= observer.progress_seconds) {
        p.groups = GroupReport(setup, horizon, points, it.params);
        p.has_groups = true;
        last_groups = Clock::now();
      }
      observer.on_progress(p);
    };
  }
  hooks.on_solve = observer.on_solve;
  if (observer.on_round) {
    hooks.on_round_done = [&](const ScheduleIteration& end, const TrainingState& state) {
      const auto start = Clock::now();
      RoundCheck check;
      check.stage = end.stage;
      check.stages = static_cast<int>(config.schedule.size());
      check.round = end.round;
      check.rounds = config.schedule[end.stage].rounds;
      check.elapsed = end.elapsed;
      check.eta = end.eta;
      check.params = &state.params;
      check.iterations = state.iterations;
      check.samples = observer.held_out_samples;
      check.terminal_error_median = check.terminal_error_p95 = check.limit_ratio_median =
          std::numeric_limits<double>::quiet_NaN();
      model::WeightsFile w;
      std::string ignored;
      if (observer.held_out_samples > 0 &&
          MakeWeightsFile(config, state.params, "", state.iterations, &w, &ignored)) {
        EvaluationOptions options;
        options.samples = observer.held_out_samples;
        options.oracle = false;
        options.residual_points = 0;
        options.quadrature_intervals = 1000;
        Evaluation e;
        if (EvaluateWeights(w, options, &e, &ignored)) {
          check.terminal_error_median = e.terminal_error.median;
          check.terminal_error_p95 = e.terminal_error.p95;
          if (e.limit_ratio.count > 0) check.limit_ratio_median = e.limit_ratio.median;
        }
      }
      check.check_seconds = SecondsSince(start);
      observer.on_round(check);
    };
  }
  hooks.on_checkpoint = observer.on_checkpoint;
  hooks.checkpoint_seconds = config.checkpoint_seconds;

  ScheduleDivergence diverged;
  if (!RunSchedule(config.schedule, config.threads, hooks, state, &diverged)) {
    // 1-based, as the progress lines count.
    *error = DescribeDivergence(diverged, config.schedule);
    return false;
  }
  if (points.empty()) {  // resumed after the last round: report on the last round's points
    const int stage = static_cast<int>(config.schedule.size()) - 1;
    const model::StageSpec& last = config.schedule[stage];
    points = DrawCollocationPoints<S::N, 1>(config.problem, last.points,
                                            RoundSeed(config.seed, stage, last.rounds - 1),
                                            last.time_power, last.toward_rest);
  }
  *final_report = GroupReport(setup, horizon, points, state->params.data());
  return true;
}

}  // namespace

bool CountParams(const model::ProblemSpec& problem, const model::NetworkSpec& state_network,
                 const model::NetworkSpec& costate_network, int* state_params, int* costate_params,
                 std::string* error) {
  return model::WithSetup(problem, state_network, costate_network, error, [&](const auto& setup) {
    *state_params = setup.model->state_generator().num_params();
    *costate_params = setup.model->costate_generator().num_params();
    return true;
  });
}

bool CheckTrainingMemory(const model::TrainingConfig& config, std::string* error) {
  return model::WithSetup(config.problem, config.state_network, config.costate_network, error,
                   [&](const auto& setup) {
    using L = PmpLayout<typename std::decay_t<decltype(setup)>::Model>;
    const double params = setup.model->num_params();
    if (!model::CheckWeightsFileSize(params, "state_network, costate_network", error)) return false;
    return CheckScheduleMemory(config.schedule, L::kResiduals, params, 0.0, error);
  });
}

bool InitialParams(const model::TrainingConfig& config, std::vector<double>* params, std::string* error) {
  return model::WithSetup(config.problem, config.state_network, config.costate_network, error,
                   [&](const auto& setup) {
                     const auto& model = *setup.model;
                     params->assign(static_cast<std::size_t>(model.num_params()), 0.0);
                     InitializeUniform(model.state_generator(), model::SplitMix64(config.seed), params->data());
                     InitializeUniform(model.costate_generator(), model::SplitMix64(config.seed + 1),
                                       params->data() + model.costate_offset());
                     return true;
                   });
}

bool MakeWeightsFile(const model::TrainingConfig& config, const std::vector<double>& params,
                     const std::string& parent, int iterations, model::WeightsFile* out,
                     std::string* error) {
  int state_params = 0, costate_params = 0;
  if (!CountParams(config.problem, config.state_network, config.costate_network, &state_params,
                   &costate_params, error))
    return false;
  if (static_cast<int>(params.size()) != state_params + costate_params) {
    *error = "weights: expected " + std::to_string(state_params + costate_params) +
             " parameters for this architecture, found " + std::to_string(params.size());
    return false;
  }
  model::WeightsFile w;
  w.problem = config.problem;
  w.state_network = config.state_network;
  w.costate_network = config.costate_network;
  w.state_params.assign(params.begin(), params.begin() + state_params);
  w.costate_params.assign(params.begin() + state_params, params.end());
  w.provenance.config = config;
  w.provenance.parent = parent;
  w.provenance.iterations = iterations;
  *out = std::move(w);
  return true;
}

bool Train(const model::TrainingConfig& config, TrainingState state, const std::string& parent,
           const TrainingObserver& observer, model::WeightsFile* out, std::string* error) {
  if (config.schedule.empty()) {
    *error = "schedule: no stages to run";
    return false;
  }
  if (!CheckTrainingMemory(config, error)) return false;
  return model::WithSetup(config.problem, config.state_network, config.costate_network, error,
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
                     model::ResidualReport report;
                     if (!RunTrainingSchedule(setup, config, &state, observer, &report, error)) return false;
                     model::WeightsFile w;
                     if (!MakeWeightsFile(config, state.params, parent, state.iterations, &w, error))
                       return false;
                     w.provenance.residuals = report;
                     *out = std::move(w);
                     return true;
                   });
}

bool EvaluateResiduals(const model::WeightsFile& weights, const model::ResidualWeights& /*residual_weights*/,
                       int points, std::uint64_t seed, model::ResidualReport* report,
                       std::string* error) {
  return model::WithSetup(weights.problem, weights.state_network, weights.costate_network, error,
                   [&](const auto& setup) {
                     using S = std::decay_t<decltype(setup)>;
                     const std::vector<double> params = model::FlatParams(weights);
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
