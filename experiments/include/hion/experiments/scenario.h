// Hion — scenario files for hion-sim: what to simulate (format "hion-scenario", version 1).
//
// A scenario names a plant (system and constants), an initial state, a reference schedule, a
// controller and the timing of the loop; or, in open-loop mode, one (x_o, x_r) at which a Hion
// plan is compared with the direct-transcription optimum (paper Fig. 4). Optional "runs" repeat
// the scenario with changes (a list of sampling periods, of weights files, ...). The format is
// documented in docs/experiments.md.
//
// The reader is strict, as the trainer's are (docs/formats.md): unknown fields and duplicate keys
// are errors, and the first problem stops it with a message naming the field by its JSON path.
// Fields that only a controller kind knows (controller.*) are checked when the controller is
// built (hion/experiments/experiment.h, PrepareScenario), before anything runs.
//
// Host only; needs hion::trainer (system names, cost blocks, JSON parsing).
#ifndef HION_EXPERIMENTS_SCENARIO_H_
#define HION_EXPERIMENTS_SCENARIO_H_

#include <array>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "hion/sim/faults.h"
#include "hion/model/spec.h"

namespace hion::experiments {

/// Value of the top-level "format" field of a scenario.
inline constexpr const char* kScenarioFormat = "hion-scenario";
/// The one version this build reads.
inline constexpr int kScenarioVersion = 1;

/// Bounds of a closed-loop run's timing (docs/experiments.md). A duration of at most 10^6 s
/// (11.6 days) keeps every time stamp t = k·tick exact to 1e-10 s in double and bounds the
/// gap between an observation and a command, which the controllers bridge in steps of their
/// horizon; at most 1e8 ticks and 1e9 plant steps (ticks × plant_substeps, minutes of RK4)
/// bound the work and the trace held in memory.
inline constexpr double kMaxDuration = 1e6;
inline constexpr double kMaxTicks = 1e8;
inline constexpr double kMaxPlantSteps = 1e9;
/// The largest scenario file: 4 MiB holds a reference schedule of ~100 000 steps.
inline constexpr std::size_t kMaxScenarioBytes = std::size_t{4} << 20;
/// What a run keeps per row of its trajectory until the outputs are written (the trace sample
/// and its CSV text), per value of the row (4 + 3N + M + R: time, flags, x, x_h, λ, u, x_r):
/// 24 bytes. Measured: a 10^6-tick Van der Pol run (12 values a row) peaked at 253 MB; this
/// estimates 288 MB.
inline constexpr double kBytesPerRowValue = 24.0;

enum class Mode { kClosedLoop, kOpenLoop };

/// One simulation: a scenario with one run's changes applied, validated.
struct RunSpec {
  std::string label = "run";   ///< names the run's output files; [A-Za-z0-9._-]+
  /// Where messages about this run start: "" for a single-run scenario, else "runs[i] (label): ".
  std::string context;
  Mode mode = Mode::kClosedLoop;
  bool skip_if_missing = false;  ///< a missing weights file skips the run instead of failing

  std::string system;                            ///< plant.system (System::kName)
  std::map<std::string, double> plant_constants; ///< plant.constants, validated names
  std::vector<double> initial_state;             ///< x(0) (closed loop) or x_o (open loop)
  /// (time, value) of each reference step; closed loop: first at t = 0, strictly increasing;
  /// open loop: exactly one.
  std::vector<std::pair<double, double>> references;
  /// "cost" block (docs/formats.md, Cost): the Lagrangian J is measured with and the default
  /// cost of controllers that do not bring their own. Empty: the controller's cost.
  std::optional<model::CostSpec> cost;

  /// The "controller" object as written (kind plus its own fields, read by the kind's factory).
  nlohmann::json controller;
  std::string controller_kind;

  // Closed loop.
  double duration = 0.0;
  double tick = 1e-3;
  int plant_substeps = 10;
  int sample_ticks = 1;          ///< Δ = sample_ticks · tick
  bool every_tick = false;       ///< sampling_period was "every tick"
  /// "faults": sensor and actuator faults applied on the plant's side (hion/sim/faults.h);
  /// empty: none.
  std::optional<sim::FaultSpec> faults;

  // Open loop.
  int grid_intervals = 1000;     ///< the plan is written at grid_intervals + 1 times on [0, t_f]
  int oracle_intervals = 400;    ///< N of the direct-transcription grid (as hion-evaluate)
};

/// A validated scenario.
struct Scenario {
  std::string name;         ///< "name", or the file's stem
  std::string description;
  std::string directory;    ///< directory of the file: relative paths are tried from here first
  bool multiple_runs = false;  ///< the file had "runs": outputs are named by label
  std::vector<RunSpec> runs;
};

/// Validates a parsed "hion-scenario" document. `name` is the default scenario name and
/// `directory` where relative paths start. False with a message naming the first bad field.
bool ParseScenario(const nlohmann::json& document, const std::string& name,
                   const std::string& directory, Scenario* out, std::string* error);

/// The controller kinds a scenario may name, in the order messages list them. Here, not derived
/// from ControllerKinds() (hion/experiments/controller_kinds.h), so that the reader needs neither
/// Ceres nor the controllers (fuzz/fuzz_scenario.cpp compiles it alone); experiment.cpp
/// static_asserts that ControllerKinds() builds exactly these, in this order.
inline constexpr std::array<std::string_view, 4> kControllerKindNames = {"hion", "ideal-nmpc",
                                                                         "slmpc", "pinc"};

/// kControllerKindNames as strings.
std::vector<std::string> ControllerKindNames();

/// Reads, parses (duplicate keys are errors) and validates a scenario file; messages start with
/// the path.
bool LoadScenario(const std::string& path, Scenario* out, std::string* error);

}  // namespace hion::experiments

#endif  // HION_EXPERIMENTS_SCENARIO_H_
