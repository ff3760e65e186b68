// hion-lm-iteration — seconds per Levenberg–Marquardt iteration of the trainer (hion::train::
// Train, the same code hion-train runs), as the network width and the number of collocation
// points grow.
//
//   hion-lm-iteration [--config FILE] [--widths 16,20,32,48] [--points 250,500,1000,2000]
//                     [--width-points 1000] [--points-width 20] [--iterations 3] [--threads N]
//                     [--solvers lm,lm_blas,lm_blas:mixed]     (--help: the flags, defaults)
//
// Runs one LM stage (one round, --iterations iterations, uniform t̂) with each of --solvers
// (Ceres' "lm"; the trainer's own "lm_blas", ":mixed" for its mixed precision) of FILE's problem (default
// weights/vdp-compare.config.json of the source tree it was built from) from fresh initial weights, for every width in --widths at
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
#include "hion/model/shipped_files.h"
#include "hion/model/formats.h"
#include "hion/train/trainer.h"

namespace {

std::string DefaultConfig() {
  std::string why;
  return hion::model::FindShippedFile(hion::model::RecordedLocationsOfThisExecutable(),
                                      "weights/vdp-compare.config.json", "", &why);
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_path = DefaultConfig();
  std::vector<int> widths = {16, 20, 32, 48}, point_counts = {250, 500, 1000, 2000};
  int width_points = 1000, points_width = 20, iterations = 3, threads = 0;
  std::vector<std::string> solvers = {"lm", "lm_blas", "lm_blas:mixed"};
  hion::cli::ToolInfo info("hion-lm-iteration",
      "Seconds per Levenberg-Marquardt iteration of the trainer, as width and points grow.", R"(
Runs one LM stage (one round, --iterations iterations, uniform t̂) of the config's problem from
fresh initial weights with each of --solvers (Ceres' "lm"; the trainer's own "lm_blas",
"lm_blas:mixed" in mixed precision), for every width in --widths at --width-points points and
every point count in --points at width --points-width (both generators get the width). Prints
one JSON object per line: solver, width, points, params, iterations, seconds per iteration and
the solver's own split (Jacobian, linear solver, total), accepted steps. HION_DENSE_LIBRARY=
lapack is honoured as by hion-train. Tables: bench/README.md.)");
  info.examples = {"hion-lm-iteration --widths 20 --points 1000 --solvers lm_blas"};
  info.success = "every measurement was printed";
  info.failure = "the config could not be read, or a training run failed";
  info.reads = {{"hion-config", hion::model::kFormatVersion, ""}};
  hion::cli::Tool tool(info);
  const char* const bad = "{flag}: expected an integer in the range given in --help; found '{value}'";
  tool.Add(hion::cli::Value("--config", "FILE", "the training config whose problem is solved", &config_path)
               .Default(config_path.empty() ? "weights/vdp-compare.config.json above this executable: not found, give it" : config_path));
  tool.Add(hion::cli::Value("--widths", "LIST", "network widths, each in [2, 512]",
                            hion::bench::IntegerList(2, 512, &widths)).Default("16,20,32,48"));
  tool.Add(hion::cli::Value("--points", "LIST", "collocation point counts, each in [1, 1000000]",
                            hion::bench::IntegerList(1, 1000000, &point_counts)).Default("250,500,1000,2000"));
  tool.Add(hion::cli::Value("--width-points", "N", "points of the width sweep, in [1, 1000000]",
                            hion::cli::IntegerIn(1, 1000000, &width_points, bad)).Default("1000"));
  tool.Add(hion::cli::Value("--points-width", "N", "width of the points sweep, in [2, 512]",
                            hion::cli::IntegerIn(2, 512, &points_width, bad)).Default("20"));
  tool.Add(hion::cli::Value("--iterations", "N", "iterations per measurement, in [1, 10000]",
                            hion::cli::IntegerIn(1, 10000, &iterations, bad)).Default("3"));
  tool.Add(hion::cli::Value("--threads", "N", "threads, in [1, 64] (default: the config's)",
                            hion::cli::IntegerIn(1, 64, &threads, bad)));
  tool.Add(hion::cli::Value("--solvers", "LIST", "solvers: lm, lm_blas, lm_blas:mixed, comma-separated",
      [&solvers](const std::string& flag, const std::string& value, std::string* error) {
        std::vector<std::string> list;
        std::stringstream in(value);
        std::string item;
        while (std::getline(in, item, ',')) {
          if (item != "lm" && item != "lm_blas" && item != "lm_blas:mixed") {
            *error = flag + ": unknown solver '" + item + "' (known: lm, lm_blas, lm_blas:mixed)";
            return false;
          }
          list.push_back(item);
        }
        if (list.empty()) {
          *error = flag + ": expected at least one solver";
          return false;
        }
        solvers = list;
        return true;
      }).Default("lm,lm_blas,lm_blas:mixed"));
  int status = 0;
  if (!tool.ParseOrExit(argc, argv, &status)) return status;
  if (config_path.empty()) return tool.UsageError("no weights/vdp-compare.config.json above this executable: give --config FILE");
  hion::model::TrainingConfig base;
  std::string error;
  if (!hion::model::LoadTrainingConfig(config_path, &base, &error)) {
    return tool.Fail(error);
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
      return tool.Fail(error);
    }
    const int params = static_cast<int>(state.params.size());
    hion::train::SolveReport report;
    hion::train::TrainingObserver observer;
    observer.on_solve = [&](const hion::train::SolveReport& r) { report = r; };
    hion::model::WeightsFile out;
    const auto start = std::chrono::steady_clock::now();
    if (!hion::train::Train(config, state, "", observer, &out, &error)) {
      return tool.Fail("width " + std::to_string(width) + ", " + std::to_string(points) + " points: " + error);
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
