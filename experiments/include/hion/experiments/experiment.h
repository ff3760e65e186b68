// Hion — running a scenario (hion/experiments/scenario.h): closed loops and open-loop plans, their
// metrics, and the files hion-sim writes.
//
//   Scenario scenario;                         // LoadScenario(path, &scenario, &error)
//   PreparedScenario prepared;                 // every controller built, every file loaded:
//   PrepareScenario(scenario, {}, &prepared, &error);   // a bad field fails here, nothing ran
//   std::vector<RunOutput> outputs;
//   RunScenario(prepared, &outputs, &error);   // simulates, in memory
//   WriteOutputs(out_dir, scenario, outputs, &error);   // temp files, then renames
//
// Closed loop: SimulateLoop (hion/sim/closed_loop.h) with the plant and the controller of the
// run; the record of every tick goes to the CSV, and the metrics are J = ∫ L dt on the plant's own
// trajectory (RK4 along with the plant), ∫ (x_ref − x_r)² dt, max |u|, the largest control jump
// at an observation or re-plan, and the wall time of the controller calls (per tick; per
// observation or re-plan; per second of closed-loop operation).
//
// Open loop (paper Fig. 4): the Hion plan x_h, u_h, λ_h on a fine grid over [0, t_f] from (x_o,
// x_r), its cost J_h (composite Simpson on L(x_h, u_h), as hion-evaluate), its terminal error, and
// the direct-transcription optimum J* (train::DirectTranscription, as hion-evaluate uses it),
// whose states, controls and co-states are overlaid in the CSV; J_lim where a closed form exists.
//
// No function here throws; failures are messages.
#ifndef HION_EXPERIMENTS_EXPERIMENT_H_
#define HION_EXPERIMENTS_EXPERIMENT_H_

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hion/experiments/scenario.h"

namespace hion::experiments {

struct ExperimentOptions {
  /// Relative paths not found from the scenario's directory are tried from here (hion-sim
  /// --repo; none when empty),
  std::string repo_directory;
  /// then from here: the source tree or the install's data directory the tool was built for
  /// (model::FindShippedDirectory; none when empty), where only files no other user controls
  /// are taken. No other directory is searched.
  std::string shipped_directory;
};

/// The result of one run, ready to be written.
struct RunOutput {
  std::string label;
  bool skipped = false;      ///< a missing input with skip_if_missing: no CSV
  std::string csv_name;      ///< file name inside the output directory
  std::string csv;           ///< the trajectory, with a header row
  nlohmann::json metrics;    ///< this run's entry of metrics.json
};

/// A scenario whose controllers are built and whose files are loaded, ready to run.
struct PreparedScenario {
  const Scenario* scenario = nullptr;
  std::vector<std::function<RunOutput()>> runs;
  /// The files the runs read (weights, PINC models), as resolved: an output must be none of them.
  std::vector<std::string> inputs;
  /// The names of the files WriteOutputs() will write into the output directory.
  std::vector<std::string> output_names;
};

/// Checks everything a run needs (controller fields, weights files, sizes) and builds it. False
/// with a message naming the first bad field. Runs with skip_if_missing whose files are absent
/// become skipped outputs (a message on stderr says so).
bool PrepareScenario(const Scenario& scenario, const ExperimentOptions& options,
                     PreparedScenario* out, std::string* error);

/// Runs every prepared run, in order.
bool RunScenario(const PreparedScenario& prepared, std::vector<RunOutput>* outputs,
                 std::string* error);

/// metrics.json: {"format": "hion-metrics", "version": 1, "scenario", "description", "runs": [...]}.
nlohmann::json MetricsDocument(const Scenario& scenario, const std::vector<RunOutput>& outputs);

/// Writes every CSV and metrics.json into `directory` (created if needed): each to a temporary
/// file first, then all renamed into place, so a failure leaves no partial output.
bool WriteOutputs(const std::string& directory, const Scenario& scenario,
                  const std::vector<RunOutput>& outputs, std::string* error);

}  // namespace hion::experiments

#endif  // HION_EXPERIMENTS_EXPERIMENT_H_
