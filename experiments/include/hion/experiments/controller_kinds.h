// Hion — the controller kinds a scenario may name, and how each is built from its settings.
//
// A scenario's "controller" object has a "kind" and that kind's own fields. Each kind is ONE
// function template here,
//
//   template <class System>
//   ControllerBuild<System> MakeXxx(const ControllerContext<System>& context);
//
// which reads its fields strictly (model::ObjectReader: a typo is an error naming the field), loads what
// it needs, and returns the controller behind the AnyController interface plus the cost it
// optimises; and ONE line in ControllerKinds() below that names it (and its name in
// kControllerKindNames, scenario.h, which the scenario reader checks against). Nothing else in hion-sim
// changes: the runner, the metrics, the CSV and the plots work on AnyController.
//
// For the baselines (ideal NMPC, SLMPC, PINC) the helpers ModelOf() (the controller's internal
// model: the plant unless "model_constants" says otherwise) and ObjectiveOf() (the cost, horizon
// and control box: a "cost" block, a "cost_from" weights file, or the scenario's "cost";
// "control_bounds") do the common reading;
// docs/experiments.md lists the fields.
//
// Host only; needs hion::trainer.
#ifndef HION_EXPERIMENTS_CONTROLLER_KINDS_H_
#define HION_EXPERIMENTS_CONTROLLER_KINDS_H_

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "hion/baselines/ideal_nmpc.h"
#include "hion/baselines/pinc.h"
#include "hion/baselines/slmpc.h"
#include "hion/control_box.h"
#include "hion/sim/any_controller.h"
#include "hion/sim/hion_controller.h"
#include "hion/experiments/scenario.h"
#include "hion/model/files.h"
#include "hion/model/formats.h"
#include "hion/model/json_reader.h"
#include "hion/model/resources.h"
#include "hion/model/setup.h"
#include "hion/model/shipped_files.h"
#include "hion/model/systems.h"
#include "hion/model/training_box.h"

namespace hion::experiments {

/// A file a run needs does not exist. With "skip_if_missing" the run is skipped, else it fails.
struct MissingInput {
  std::string message;
};

/// What a controller kind's factory gets.
template <class System>
struct ControllerContext {
  const RunSpec& run;                 ///< the whole run: timing, plant, cost, controller object
  System plant;                       ///< the plant as simulated (plant.constants applied)
  std::string scenario_directory;     ///< relative paths are tried from here first,
  std::string repo_directory;         ///< then from here (hion-sim --repo; may be empty),
  std::string shipped_directory;      ///< then from here (ExperimentOptions; may be empty)
  std::vector<std::string>* inputs = nullptr;  ///< where ResolveInputPath() records what it found
};

/// What a controller kind's factory returns.
template <class System>
struct ControllerBuild {
  using Cost = typename model::Setup<System>::Cost;
  std::unique_ptr<sim::AnyController<System::kStates, System::kControls, 1>> controller;
  /// The Lagrangian the controller optimises: J is measured with it when the scenario has no
  /// "cost" block. Empty if the controller has none (then the scenario must give one).
  std::optional<Cost> cost;
  /// What ran, for metrics.json (kind, files, settings after defaults).
  nlohmann::json description;
};

/// A count computed in double, for a message: 200000000, 1e+304.
inline std::string CountText(double count) {
  char text[32];
  std::snprintf(text, sizeof text, "%.15g", count);
  return text;
}

/// The file a scenario field names: absolute, else relative to the scenario's directory, else to
/// `repo_directory`, else to `shipped_directory` (the source tree or install hion-sim was built
/// for, where a shipped scenario finds "weights/x.json"; there only a file no other user
/// controls, model::FindTrustedFile). Never any other directory: one above the scenario's may be
/// shared, and a file planted there would replace the one meant. Throws MissingInput (naming the
/// field and the places tried) if none exists, model::InvalidDocument for a name with a NUL byte
/// (the system would open the part before it) or a refused shipped file.
template <class System>
std::string ResolveInputPath(const ControllerContext<System>& context, const std::string& field,
                             const std::string& name) {
  namespace fs = std::filesystem;
  if (const std::size_t nul = name.find('\0'); nul != std::string::npos)
    model::Fail(field, "a path with a NUL byte (byte " + std::to_string(nul + 1) + ") names no file");
  std::error_code ec;
  const fs::path p(name);
  std::vector<fs::path> tried;
  if (p.is_absolute()) {
    tried.push_back(p);
  } else {
    tried.push_back(fs::path(context.scenario_directory) / p);
    if (!context.repo_directory.empty()) tried.push_back(fs::path(context.repo_directory) / p);
  }
  const auto found = [&](const fs::path& t) {
    const std::string path = t.lexically_normal().string();
    if (context.inputs != nullptr) context.inputs->push_back(path);
    return path;
  };
  for (const fs::path& t : tried)
    if (fs::is_regular_file(t, ec)) return found(t);
  if (!p.is_absolute() && !context.shipped_directory.empty()) {
    std::string why;
    const std::string shipped = model::FindTrustedFile(context.shipped_directory, name, &why);
    if (!why.empty()) model::Fail(field, why);
    if (!shipped.empty()) return found(shipped);
    tried.push_back(fs::path(context.shipped_directory) / p);
  }
  std::string where;
  for (const fs::path& t : tried) where += (where.empty() ? "" : ", ") + t.lexically_normal().string();
  throw MissingInput{field + ": file not found: \"" + name + "\" (tried " + where + ")"};
}

/// A Hion weights file, loaded and built for System.
template <class System>
struct LoadedWeights {
  model::Setup<System> setup;
  std::vector<double> params;
  double horizon = 0.0;
  std::string path;  ///< as resolved
  /// problem.sampling.observed: where training drew x_o from (the training box, TrainingInterval).
  std::vector<model::Distribution> observed;
};

/// Loads the weights file `name` (field `field`) for the plant's system. Throws MissingInput if it
/// does not exist, model::InvalidDocument if it is invalid or trained for another system.
template <class System>
LoadedWeights<System> LoadWeightsFor(const ControllerContext<System>& context, const std::string& field,
                                     const std::string& name) {
  LoadedWeights<System> out;
  out.path = ResolveInputPath(context, field, name);
  model::WeightsFile w;
  std::string error;
  if (!model::LoadWeightsFile(out.path, &w, &error)) model::Fail(field, error);
  if (w.problem.system != System::kName)
    model::Fail(field, out.path + " is a controller for " + w.problem.system + "; the plant is " + System::kName);
  if (!out.setup.Build(w.problem, w.state_network, w.costate_network, &error)) model::Fail(field, error);
  out.params = model::FlatParams(w);
  out.horizon = w.problem.horizon;
  out.observed = w.problem.sampling.observed;
  return out;
}

/// The QuadraticCost of a validated cost block (one referenced state) for the plant `system`
/// (its equilibrium input, where the block measures the control terms from it).
template <class System>
typename model::Setup<System>::Cost CostFromSpec(const model::CostSpec& spec, const System& system) {
  typename model::Setup<System>::Cost cost;
  std::string error;
  if (!model::BuildCost(spec, system, &cost, &error)) model::Fail("cost", error);
  return cost;
}

/// The plant's system with the controller's "model_constants" (optional; default: the plant's
/// own constants, a perfect model) applied. For controllers that carry a model (baselines).
template <class System>
System ModelOf(const ControllerContext<System>& context, model::ObjectReader* fields) {
  System model = context.plant;
  if (const nlohmann::json* c = fields->Find("model_constants")) {
    const std::string path = fields->PathOf("model_constants");
    if (!c->is_object()) model::Fail(path, "expected an object; found " + model::Describe(*c));
    const auto known = model::DefaultConstants(System{});
    std::map<std::string, double> values;
    for (auto it = c->begin(); it != c->end(); ++it) {
      if (known.count(it.key()) == 0) model::Fail(model::FieldPath(path, it.key()), std::string("unknown constant of ") + System::kName);
      values[it.key()] = model::ReadNumber(*it, model::FieldPath(path, it.key()));
    }
    model::ApplyConstants(values, &model);
  }
  return model;
}

/// What a baseline optimises: its cost, its horizon if the fields give one, and its control box.
template <class System>
struct Objective {
  typename model::Setup<System>::Cost cost;
  std::optional<double> horizon;
  ControlBox<System::kControls> box;  ///< unbounded unless the fields or cost_from give bounds
};

/// The objective of a baseline, from its optional fields: "cost" (a cost block, docs/formats.md)
/// or "cost_from" (a weights file whose problem's cost, horizon and control bounds are taken),
/// else the scenario's "cost"; "horizon" (s) overrides the horizon of "cost_from", and
/// "control_bounds" (a problem's control_bounds block) its bounds, so that a baseline solves the
/// bounded problem a bounded controller was trained on.
template <class System>
Objective<System> ObjectiveOf(const ControllerContext<System>& context, model::ObjectReader* fields) {
  Objective<System> out;
  const nlohmann::json* block = fields->Find("cost");
  const nlohmann::json* from = fields->Find("cost_from");
  if (block != nullptr && from != nullptr)
    model::Fail(fields->PathOf("cost_from"), "give either \"cost\" or \"cost_from\", not both");
  if (block != nullptr) {
    out.cost = CostFromSpec<System>(model::ReadCostBlock(*block, fields->PathOf("cost"), System::kName),
                                    context.plant);
  } else if (from != nullptr) {
    const std::string path = fields->PathOf("cost_from");
    const auto loaded = LoadWeightsFor(context, path, model::ReadString(*from, path));
    out.cost = loaded.setup.cost;
    out.horizon = loaded.horizon;
    out.box = loaded.setup.box;
  } else if (context.run.cost) {
    out.cost = CostFromSpec<System>(*context.run.cost, context.plant);
  } else {
    model::Fail(fields->PathOf("cost"), "required: this controller needs a cost (\"cost\" or \"cost_from\" here, "
                                   "or the scenario's \"cost\")");
  }
  if (const nlohmann::json* h = fields->Find("horizon")) out.horizon = model::ReadHorizon(*h, fields->PathOf("horizon"));
  if (const nlohmann::json* b = fields->Find("control_bounds")) {
    std::vector<double> lo, hi;
    model::ReadControlBoundsBlock(*b, fields->PathOf("control_bounds"), System::kName, &lo, &hi);
    std::copy(lo.begin(), lo.end(), out.box.min.begin());
    std::copy(hi.begin(), hi.end(), out.box.max.begin());
  }
  return out;
}

/// The box as a description's "control_bounds" (null for an unbounded side); null if unbounded.
template <int M>
nlohmann::json DescribeBox(const ControlBox<M>& box) {
  if (!box.AnyBounded()) return nullptr;
  nlohmann::json lo = nlohmann::json::array(), hi = nlohmann::json::array();
  for (int c = 0; c < M; ++c) {
    lo.push_back(std::isfinite(box.min[c]) ? nlohmann::json(box.min[c]) : nlohmann::json());
    hi.push_back(std::isfinite(box.max[c]) ? nlohmann::json(box.max[c]) : nlohmann::json());
  }
  return {{"min", lo}, {"max", hi}};
}

/// kind "hion": a shipped (or any) Hion weights file run as firmware runs it.
///   "weights": path (required); "hold": "midpoint" (default: the command at t + tick/2, as the
///   firmware's ControllerOptions::hold) or "none"; "beyond_horizon": "replan-from-prediction"
///   (default), "hold-end" or "extrapolate" (hion::BeyondHorizon); "late_observations":
///   "as-stamped" (default: a plan starts at its observation's stamp) or "rebase"
///   (ControllerOptions::rebase_late_observations); "actuator_limits": {"u_min": [..],
///   "u_max": [..]} (default none: the controller's own clamp, ControllerOptions::u_min/u_max);
///   "saturated_commands": "replan-from-model" (default: ControllerOptions::replan_when_saturated
///   with the weights' own system as plant model) or "clamp".
template <class System>
ControllerBuild<System> MakeHion(const ControllerContext<System>& context) {
  using Model = typename model::Setup<System>::Model;
  model::ObjectReader f(context.run.controller, "controller");
  f.Allow("kind");
  const std::string weights = model::ReadString(f.Required("weights", "a hion-weights file"), "controller.weights");
  std::string hold = "midpoint", beyond = "replan-from-prediction";
  if (const auto* v = f.Find("hold")) hold = model::ReadChoice(*v, "controller.hold", {"midpoint", "none"});
  if (const auto* v = f.Find("beyond_horizon"))
    beyond = model::ReadChoice(*v, "controller.beyond_horizon", {"replan-from-prediction", "hold-end", "extrapolate"});
  std::string late = "as-stamped";
  if (const auto* v = f.Find("late_observations"))
    late = model::ReadChoice(*v, "controller.late_observations", {"as-stamped", "rebase"});
  std::array<double, System::kControls> u_min, u_max;
  u_min.fill(-std::numeric_limits<double>::infinity());
  u_max.fill(std::numeric_limits<double>::infinity());
  if (const nlohmann::json* limits = f.Find("actuator_limits")) {
    model::ObjectReader lf(*limits, "controller.actuator_limits");
    const std::vector<double> lo = model::ReadNumbers(lf.Required("u_min"), lf.PathOf("u_min"), System::kControls, "one lower limit per control");
    const std::vector<double> hi = model::ReadNumbers(lf.Required("u_max"), lf.PathOf("u_max"), System::kControls, "one upper limit per control");
    lf.RejectUnknownFields();
    for (int c = 0; c < System::kControls; ++c) {
      if (!(lo[c] < hi[c])) model::Fail(lf.PathOf("u_max"), "must be above u_min for every control");
      u_min[c] = lo[c];
      u_max[c] = hi[c];
    }
  }
  std::string saturated = "replan-from-model";
  if (const auto* v = f.Find("saturated_commands"))
    saturated = model::ReadChoice(*v, "controller.saturated_commands", {"clamp", "replan-from-model"});
  f.RejectUnknownFields();
  auto loaded = LoadWeightsFor(context, "controller.weights", weights);
  // The firmware controller refuses a hold longer than its horizon (kStatusInvalidOptions on
  // every call): say so here, before a run of fallback commands.
  if (hold == "midpoint" && context.run.tick > loaded.horizon)
    model::Fail("timing.tick", "the tick (" + model::Describe(nlohmann::json(context.run.tick)) +
                                   " s) is longer than the horizon of controller.weights (" +
                                   model::Describe(nlohmann::json(loaded.horizon)) +
                                   " s): each held command would outlast the plan");
  typename sim::HionController<Model>::Options options(hold == "midpoint" ? context.run.tick : 0.0);
  options.beyond_horizon = beyond == "hold-end"      ? BeyondHorizon::kHoldEnd
                           : beyond == "extrapolate" ? BeyondHorizon::kExtrapolate
                                                     : BeyondHorizon::kReplanFromPrediction;
  options.rebase_late_observations = late == "rebase";
  // Without actuator_limits, a controller trained with control bounds is limited to them, as
  // the generated header's RecedingController is by default (HasControlBox).
  const bool limits_from_weights = !f.Find("actuator_limits") && loaded.setup.box.AnyBounded();
  if (limits_from_weights) {
    u_min = loaded.setup.box.min;
    u_max = loaded.setup.box.max;
  }
  options.u_min = u_min;
  options.u_max = u_max;
  options.replan_when_saturated = saturated == "replan-from-model";
  // The training box: observations outside it are flagged kStatusOutOfDistribution.
  nlohmann::json box = nlohmann::json::array();
  for (int i = 0; i < System::kStates; ++i) {
    const model::Distribution& d = loaded.observed.at(static_cast<std::size_t>(i));
    const auto [lo, hi] = model::IntervalOf(d);
    options.x_min[i] = lo;
    options.x_max[i] = hi;
    box.push_back({lo, hi});
  }
  ControllerBuild<System> out;
  out.cost = loaded.setup.cost;
  out.description = {{"kind", "hion"}, {"weights", loaded.path}, {"horizon", loaded.horizon},
                     {"hold", hold}, {"beyond_horizon", beyond}, {"late_observations", late},
                     {"saturated_commands", saturated},
                     {"training_box", box},
                     {"training_box_deviations", sim::kTrainingBoxDeviations}};
  if (limits_from_weights) {
    const nlohmann::json bounds = DescribeBox(loaded.setup.box);
    out.description["actuator_limits"] = {{"u_min", bounds["min"]}, {"u_max", bounds["max"]}, {"from", "weights"}};
  }
  out.controller = std::make_unique<sim::ControllerAdapter<sim::HionController<Model>>>(
      *loaded.setup.model, std::move(loaded.params), loaded.horizon, options);
  return out;
}

// The baselines (baselines/include/hion/baselines/): they have RecedingController's interface,
// so ControllerAdapter wraps them as they are. Their common fields: "model_constants" (ModelOf),
// "cost" | "cost_from", "horizon", "control_bounds" (ObjectiveOf).

/// kind "ideal-nmpc": baselines::IdealNmpc, the exact model solved to convergence at every
/// observation. "intervals" (default: one per tick over the horizon, so that the control grid is
/// the firmware tick), "substeps" (RK4 steps per interval, default 2), "warm_start" (default true).
template <class System>
ControllerBuild<System> MakeIdealNmpc(const ControllerContext<System>& context) {
  using Cost = typename model::Setup<System>::Cost;
  model::ObjectReader f(context.run.controller, "controller");
  f.Allow("kind");
  const System model = ModelOf(context, &f);
  const Objective<System> objective = ObjectiveOf(context, &f);
  const Cost& cost = objective.cost;
  baselines::IdealNmpcOptions options;
  options.horizon = objective.horizon.value_or(options.horizon);
  if (const auto* v = f.Find("intervals")) {
    options.intervals = static_cast<int>(model::ReadInteger(*v, "controller.intervals", 1, 1000000));
  } else {
    // One interval per tick, counted in double before it becomes an int.
    const double intervals = std::round(options.horizon / context.run.tick);
    if (intervals > 1e6)
      model::Fail("controller.horizon", "gives " + CountText(intervals) +
                                            " intervals of one tick; at most 1e6 (set controller.intervals)");
    options.intervals = static_cast<int>(intervals);
  }
  if (const auto* v = f.Find("substeps"))
    options.substeps = static_cast<int>(model::ReadInteger(*v, "controller.substeps", 1, 1000));
  if (const auto* v = f.Find("warm_start")) options.warm_start = model::ReadBool(*v, "controller.warm_start");
  f.RejectUnknownFields();
  if (options.intervals < 1) model::Fail("controller.horizon", "shorter than one tick");
  // The transcription's Ceres problem: measured 4 KB an interval (Van der Pol, 5 000 intervals
  // 27 MB peak, 20 000 intervals 87 MB), so 1e6 intervals need ~4 GB.
  std::string memory;
  if (!model::CheckMemory(4096.0 * options.intervals,
                          "the transcription of " + CountText(options.intervals) + " intervals",
                          &memory))
    model::Fail("controller.intervals", memory);
  ControllerBuild<System> out;
  out.cost = cost;
  out.description = {{"kind", "ideal-nmpc"}, {"horizon", options.horizon},
                     {"intervals", options.intervals}, {"substeps", options.substeps},
                     {"warm_start", options.warm_start}};
  if (objective.box.AnyBounded()) out.description["control_bounds"] = DescribeBox(objective.box);
  out.controller = std::make_unique<sim::ControllerAdapter<baselines::IdealNmpc<System, Cost>>>(
      model, cost, options, objective.box);
  return out;
}

/// kind "slmpc": baselines::Slmpc, successive linearisation with zero-order-hold moves of the
/// scenario's sampling period Δ. "iterations" (linearisations per sample, default 8),
/// "linearisation_point": "move-start" (default, Zhakatayev et al.) or "move-middle".
template <class System>
ControllerBuild<System> MakeSlmpc(const ControllerContext<System>& context) {
  using Cost = typename model::Setup<System>::Cost;
  model::ObjectReader f(context.run.controller, "controller");
  f.Allow("kind");
  const System model = ModelOf(context, &f);
  const Objective<System> objective = ObjectiveOf(context, &f);
  const Cost& cost = objective.cost;
  baselines::SlmpcOptions options;
  options.horizon = objective.horizon.value_or(options.horizon);
  options.sample_period = context.run.sample_ticks * context.run.tick;
  std::string point = "move-start";
  if (const auto* v = f.Find("iterations"))
    options.iterations = static_cast<int>(model::ReadInteger(*v, "controller.iterations", 1, 1000));
  if (const auto* v = f.Find("linearisation_point"))
    point = model::ReadChoice(*v, "controller.linearisation_point", {"move-start", "move-middle"});
  f.RejectUnknownFields();
  // P = horizon / Δ moves, whose dense P·M × P·M matrices every linearisation factors.
  const double moves = std::round(options.horizon / options.sample_period);
  if (!(moves >= 1 && moves <= baselines::kSlmpcMaxMoves))
    model::Fail("controller.horizon", "gives " + CountText(moves) +
                                          " moves of the sampling period (" +
                                          model::Describe(nlohmann::json(options.sample_period)) +
                                          " s); expected 1 to " + std::to_string(baselines::kSlmpcMaxMoves));
  options.linearisation_point = point == "move-middle"
                                    ? baselines::LinearisationPoint::kIntervalMidpoint
                                    : baselines::LinearisationPoint::kIntervalStart;
  ControllerBuild<System> out;
  out.cost = cost;
  out.description = {{"kind", "slmpc"}, {"horizon", options.horizon},
                     {"move_seconds", options.sample_period}, {"iterations", options.iterations},
                     {"linearisation_point", point}};
  if (objective.box.AnyBounded()) out.description["control_bounds"] = DescribeBox(objective.box);
  out.controller = std::make_unique<sim::ControllerAdapter<baselines::Slmpc<System, Cost>>>(
      model, cost, options, objective.box);
  return out;
}

/// kind "pinc": baselines::PincMpc, 5 zero-order-hold moves of the PINC network's window over
/// its chained rollout. "model": a hion-pinc-weights file (required; trained for the plant's
/// system), "terminal_weight" (ρ of the terminal penalty, default 1e4). The horizon is 5 windows.
template <class System>
ControllerBuild<System> MakePinc(const ControllerContext<System>& context) {
  using Cost = typename model::Setup<System>::Cost;
  using Mpc = baselines::PincMpc<System, Cost>;
  model::ObjectReader f(context.run.controller, "controller");
  f.Allow("kind");
  const std::string name = model::ReadString(f.Required("model", "a hion-pinc-weights file"), "controller.model");
  const Objective<System> objective = ObjectiveOf(context, &f);
  const Cost& cost = objective.cost;
  const std::optional<double>& horizon = objective.horizon;
  baselines::PincMpcOptions options;
  if (const auto* v = f.Find("terminal_weight"))
    options.terminal_weight = model::ReadPositive(*v, "controller.terminal_weight");
  f.RejectUnknownFields();
  baselines::PincModel model;
  std::string error;
  const std::string path = ResolveInputPath(context, "controller.model", name);
  if (!baselines::LoadPincModel(path, &model, &error)) model::Fail("controller.model", error);
  if (model.system != System::kName)
    model::Fail("controller.model", path + " is a PINC model of " + model.system + "; the plant is " + System::kName);
  const double pinc_horizon = Mpc::kMoves * model.window;
  if (horizon && std::abs(*horizon - pinc_horizon) > 1e-9)
    model::Fail("controller.horizon", "PINC's horizon is its " + std::to_string(Mpc::kMoves) +
                                     " windows of " + std::to_string(model.window) + " s");
  // The moves stay inside the network's control domain (outside it PINC was never trained);
  // control bounds narrow that further.
  ControlBox<System::kControls> moves_box;
  for (int c = 0; c < System::kControls; ++c) {
    moves_box.min[c] = std::max(model.domain.control[c].lo, objective.box.min[c]);
    moves_box.max[c] = std::min(model.domain.control[c].hi, objective.box.max[c]);
    if (!(moves_box.min[c] < moves_box.max[c]))
      model::Fail("controller.control_bounds", "leave no room inside the PINC model's control domain [" +
                                                   model::NumberText(model.domain.control[c].lo) + ", " +
                                                   model::NumberText(model.domain.control[c].hi) + "]");
    options.u_min.push_back(moves_box.min[c]);
    options.u_max.push_back(moves_box.max[c]);
  }
  ControllerBuild<System> out;
  out.cost = cost;
  out.description = {{"kind", "pinc"}, {"model", path}, {"horizon", pinc_horizon},
                     {"window", model.window}, {"moves", Mpc::kMoves},
                     {"terminal_weight", options.terminal_weight}};
  if (objective.box.AnyBounded()) {
    out.description["control_bounds"] = DescribeBox(objective.box);
    out.description["move_limits"] = DescribeBox(moves_box);
  }
  auto controller = std::make_unique<sim::ControllerAdapter<Mpc>>(model, cost, options);
  if (!controller->controller().valid()) model::Fail("controller.model", controller->controller().error());
  out.controller = std::move(controller);
  return out;
}

/// A factory: builds the controller of `context.run` or throws model::InvalidDocument / MissingInput.
template <class System>
using ControllerFactory = ControllerBuild<System> (*)(const ControllerContext<System>&);

/// Every controller kind, by the name a scenario gives it. A new kind's name also goes into
/// kControllerKindNames (scenario.h, which the reader checks against): a line here without it
/// does not compile (one initializer too many), and ControllerKindsAreNamed() catches the rest.
template <class System>
constexpr std::array<std::pair<std::string_view, ControllerFactory<System>>,
                     kControllerKindNames.size()>
ControllerKinds() {
  return {{
      {"hion", &MakeHion<System>},
      {"ideal-nmpc", &MakeIdealNmpc<System>},
      {"slmpc", &MakeSlmpc<System>},
      {"pinc", &MakePinc<System>},
  }};
}

/// Whether ControllerKinds() names exactly kControllerKindNames, in order. (Only the names: a
/// factory's address is not a constant expression under -fsanitize, and each entry names one.)
template <class System>
constexpr bool ControllerKindsAreNamed() {
  const auto kinds = ControllerKinds<System>();
  for (std::size_t i = 0; i < kinds.size(); ++i)
    if (kinds[i].first != kControllerKindNames[i]) return false;
  return true;
}

}  // namespace hion::experiments

#endif  // HION_EXPERIMENTS_CONTROLLER_KINDS_H_
