// hion-lm-iteration — seconds per Levenberg–Marquardt iteration of the trainer (hion::train::
// Train, the same code hion-train runs), as the network width and the number of collocation
// points grow.
//
//   hion-lm-iteration [--config FILE] [--widths 16,20,32,48] [--points 250,500,1000,2000]
//                     [--width-points 1000] [--points-width 20] [--iterations 3] [--threads N]
//                     [--solvers lm,lm_blas,lm_blas:mixed]
//
// Runs one LM stage (one round, --iterations iterations, uniform t̂) with each of --solvers
// (Ceres' "lm"; the trainer's own "lm_blas", ":mixed" for its mixed precision) of FILE's problem (default
// weights/vdp-compare.config.json) from fresh initial weights, for every width in --widths at
// --width-points points, and for every point count in --points at width --points-width (both
// generators get the width; depth and blocks stay the config's). Prints one JSON object per
// line: solver, width, points, params, iterations, seconds per iteration (wall, whole Train()
// call divided by the iterations), and the solver's own split per iteration (Jacobian &
// residual evaluation, linear solver = forming and factoring JᵀJ and the solves, solver
// total), and how many trial steps were accepted. HION_DENSE_LIBRARY=lapack is honoured as by
// hion-train (Ceres' LAPACK Cholesky for "lm").
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "hion/bench/arguments.h"
#include "hion/model/formats.h"
#include "hion/train/trainer.h"

#ifndef HION_BENCH_VDP_COMPARE_WEIGHTS
#error "define HION_BENCH_VDP_COMPARE_WEIGHTS"
#endif

namespace {

using hion::bench::ParseList;

std::string DefaultConfig() {
  std::string w = HION_BENCH_VDP_COMPARE_WEIGHTS;  // .../weights/vdp-compare.json
  return w.substr(0, w.size() - 5) + ".config.json";
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_path = DefaultConfig();
  std::vector<int> widths = {16, 20, 32, 48}, point_counts = {250, 500, 1000, 2000};
  int width_points = 1000, points_width = 20, iterations = 3, threads = 0;
  std::vector<std::string> solvers = {"lm", "lm_blas", "lm_blas:mixed"};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has = i + 1 < argc;
    if (a == "--config" && has) config_path = argv[++i];
    else if (a == "--widths" && has) widths = ParseList(argv[++i]);
    else if (a == "--points" && has) point_counts = ParseList(argv[++i]);
    else if (a == "--width-points" && has) width_points = std::atoi(argv[++i]);
    else if (a == "--points-width" && has) points_width = std::atoi(argv[++i]);
    else if (a == "--iterations" && has) iterations = std::atoi(argv[++i]);
    else if (a == "--threads" && has) threads = std::atoi(argv[++i]);
    else if (a == "--solvers" && has) {
      solvers.clear();
      std::stringstream in(argv[++i]);
      std::string item;
      while (std::getline(in, item, ',')) {
        if (item != "lm" && item != "lm_blas" && item != "lm_blas:mixed") {
          std::fprintf(stderr, "hion-lm-iteration: unknown solver '%s' (known: lm, lm_blas, "
                               "lm_blas:mixed)\n", item.c_str());
          return 2;
        }
        solvers.push_back(item);
      }
    } else {
      std::fprintf(stderr, "hion-lm-iteration: unknown argument '%s' (see the file comment)\n", a.c_str());
      return 2;
    }
  }
  if (iterations < 1 || width_points < 1 || points_width < 2) {
    std::fprintf(stderr, "hion-lm-iteration: --iterations, --width-points, --points-width must be positive\n");
    return 2;
  }
  hion::model::TrainingConfig base;
  std::string error;
  if (!hion::model::LoadTrainingConfig(config_path, &base, &error)) {
    std::fprintf(stderr, "hion-lm-iteration: %s\n", error.c_str());
    return 1;
  }
  if (threads > 0) base.threads = threads;

  std::vector<std::pair<int, int>> runs;  // (width, points)
  for (int w : widths) runs.emplace_back(w, width_points);
  for (int p : point_counts)
    if (!(p == width_points && std::find(widths.begin(), widths.end(), points_width) != widths.end()))
      runs.emplace_back(points_width, p);

  for (const auto& [width, points] : runs)
  for (const std::string& solver : solvers) {
    hion::model::TrainingConfig config = base;
    config.state_network.width = config.costate_network.width = width;
    hion::model::StageSpec stage;
    stage.solver = solver == "lm" ? hion::model::StageSpec::Solver::kLevenbergMarquardt
                                  : hion::model::StageSpec::Solver::kLevenbergMarquardtBlas;
    if (solver == "lm_blas:mixed") stage.precision = hion::model::StageSpec::Precision::kMixed;
    stage.rounds = 1;
    stage.iterations = iterations;
    stage.points = points;
    config.schedule = {stage};
    hion::train::TrainingState state;
    if (!hion::train::InitialParams(config, &state.params, &error)) {
      std::fprintf(stderr, "hion-lm-iteration: %s\n", error.c_str());
      return 1;
    }
    const int params = static_cast<int>(state.params.size());
    hion::train::SolveReport report;
    hion::train::TrainingObserver observer;
    observer.on_solve = [&](const hion::train::SolveReport& r) { report = r; };
    hion::model::WeightsFile out;
    const auto start = std::chrono::steady_clock::now();
    if (!hion::train::Train(config, state, "", observer, &out, &error)) {
      std::fprintf(stderr, "hion-lm-iteration: width %d, %d points: %s\n", width, points, error.c_str());
      return 1;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double done = out.provenance.iterations > 0 ? out.provenance.iterations : iterations;
    std::ostringstream line;
    line << "{\"solver\": \"" << solver << "\", \"width\": " << width << ", \"points\": " << points << ", \"params\": " << params
         << ", \"threads\": " << config.threads << ", \"iterations\": " << out.provenance.iterations
         << ", \"seconds_per_iteration\": " << wall / done
         << ", \"jacobian_seconds_per_iteration\": "
         << report.jacobian_seconds / done
         << ", \"linear_solver_seconds_per_iteration\": " << report.linear_solver_seconds / done
         << ", \"solver_seconds_per_iteration\": " << report.total_seconds / done
         << ", \"accepted\": " << report.accepted
         << ", \"wall_seconds\": " << wall << "}";
    std::cout << line.str() << std::endl;
  }
  return 0;
}
