// Hion — running scenarios. See hion/experiments/experiment.h.
#include "hion/experiments/experiment.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>

#include "hion/sim/closed_loop.h"
#include "hion/experiments/controller_kinds.h"
#include "hion/sim/faults.h"
#include "hion/ocp/direct_transcription.h"
#include "hion/train/evaluation.h"
#include "hion/model/resources.h"

namespace hion::experiments {

using model::Fail;
using model::ReadString;
using model::ObjectReader;
using model::InvalidDocument;

namespace {

using Json = nlohmann::json;

/// %.10g; NaN as "nan" (gnuplot skips it).
std::string Num(double v) {
  if (std::isnan(v)) return "nan";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

double Max(const std::vector<double>& v) {
  return v.empty() ? std::numeric_limits<double>::quiet_NaN() : *std::max_element(v.begin(), v.end());
}

// The command's jumps at observations that did not change the reference: count, 99th percentile
// (nearest rank) and max, absolute and relative to the run's max |u| (issue #16's bar: smooth
// commands across re-plans). Empty: null quantiles.
Json ObservationJumpJson(std::vector<double> jumps, double max_abs_u) {
  if (jumps.empty()) return {{"count", 0}, {"p99", nullptr}, {"max", nullptr}};
  std::sort(jumps.begin(), jumps.end());
  const std::size_t rank = static_cast<std::size_t>(std::ceil(0.99 * jumps.size()));
  const double p99 = jumps[std::max<std::size_t>(rank, 1) - 1], max = jumps.back();
  Json j = {{"count", jumps.size()}, {"p99", p99}, {"max", max}};
  if (max_abs_u > 0) j["relative_to_max_abs_u"] = {{"p99", p99 / max_abs_u}, {"max", max / max_abs_u}};
  return j;
}

std::string Columns(const std::string& prefix, int count) {
  std::string out;
  for (int i = 0; i < count; ++i) out += "," + prefix + std::to_string(i);
  return out;
}

template <std::size_t K>
std::string Values(const std::array<double, K>& a) {
  std::string out;
  for (double v : a) out += "," + Num(v);
  return out;
}

std::string CsvName(const Scenario& scenario, const RunSpec& run) {
  return scenario.multiple_runs ? "trajectory-" + run.label + ".csv" : std::string("trajectory.csv");
}

Json PlantJson(const RunSpec& run) {
  Json constants = Json::object();
  for (const auto& [name, value] : run.plant_constants) constants[name] = value;
  return {{"system", run.system}, {"constants", constants}};
}

template <class Cost>
model::CostSpec SpecOf(const Cost& cost) {
  model::CostSpec spec;
  spec.referenced.assign(cost.referenced.begin(), cost.referenced.end());
  spec.state_weight.assign(cost.state_weight.begin(), cost.state_weight.end());
  spec.error_weight.assign(cost.error_weight.begin(), cost.error_weight.end());
  spec.control_weight.assign(cost.control_weight.begin(), cost.control_weight.end());
  if (!cost.control_origin.empty()) spec.control_origin = model::CostSpec::ControlOrigin::kEquilibrium;
  return spec;
}

template <class Cost>
Json CostJson(const Cost& cost) {
  const model::CostSpec s = SpecOf(cost);
  Json j = {{"referenced", s.referenced}, {"state_weight", s.state_weight},
            {"error_weight", s.error_weight}, {"control_weight", s.control_weight}};
  if (s.control_origin == model::CostSpec::ControlOrigin::kEquilibrium) j["control_origin"] = "equilibrium";
  return j;
}

// ---------------------------------------------------------------------------------------------
// Closed loop.

/// metrics.json's "variables": per CSV column of the state and the control, the name and unit
/// the system declares (hion/system.h), else the column's own name and no unit.
template <class System>
Json VariablesJson() {
  Json v = Json::object();
  const auto add = [&](const std::string& column, const char* name, const char* unit) {
    v[column] = {{"name", name != nullptr ? name : column}, {"unit", unit != nullptr ? unit : ""}};
  };
  for (int i = 0; i < System::kStates; ++i)
    add("x_" + std::to_string(i), StateName<System>(i), StateUnit<System>(i));
  for (int j = 0; j < System::kControls; ++j)
    add("u_" + std::to_string(j), ControlName<System>(j), ControlUnit<System>(j));
  return v;
}

/// metrics.json's "faults": the settings (as read, after defaults) and what they did; null
/// without a "faults" block.
Json FaultsJson(const std::optional<sim::FaultSpec>& spec, const sim::FaultCounts& counts) {
  if (!spec) return nullptr;
  const auto time = [](double t) { return std::isfinite(t) ? Json(t) : Json(nullptr); };
  Json settings = {{"seed", spec->seed},
                   {"active", {spec->active_from, time(spec->active_until)}},
                   {"noise_sigma", spec->noise_sigma},
                   {"delay", spec->delay},
                   {"delay_stamp", spec->delay_stamp == sim::DelayStamp::kArrival ? "arrival" : "measurement"},
                   {"dropout", spec->dropout},
                   {"jitter", spec->jitter},
                   {"saturation", time(spec->saturation)},
                   {"nan_burst", spec->HasNanBurst() ? Json({spec->nan_from, spec->nan_until}) : Json(nullptr)}};
  settings["counts"] = {{"scheduled", counts.scheduled}, {"delivered", counts.delivered},
                        {"dropped", counts.dropped},     {"nan", counts.nan},
                        {"delayed", counts.delayed},     {"jittered", counts.jittered},
                        {"saturated_ticks", counts.saturated_ticks}};
  return settings;
}

template <class System>
std::function<RunOutput()> PrepareClosedLoop(const Scenario& scenario, const RunSpec& run,
                                             const ControllerContext<System>& context) {
  constexpr int N = System::kStates, M = System::kControls;
  using Cost = typename model::Setup<System>::Cost;
  // The scenario reader accepted a kind of kControllerKindNames (scenario.h): the same list.
  static_assert(ControllerKindsAreNamed<System>(),
                "ControllerKinds() (controller_kinds.h) and kControllerKindNames (scenario.h) differ");
  ControllerFactory<System> factory = nullptr;
  for (const auto& kind : ControllerKinds<System>())
    if (kind.first == run.controller_kind) factory = kind.second;
  if (factory == nullptr) Fail("controller.kind", "unknown kind \"" + run.controller_kind + "\"");
  ControllerBuild<System> build = factory(context);
  Cost cost;
  std::string cost_source = "scenario";
  if (run.cost) {
    cost = CostFromSpec<System>(*run.cost, context.plant);
  } else if (build.cost) {
    cost = *build.cost;
    cost_source = "controller";
  } else {
    Fail("cost", "required: controller kind \"" + run.controller_kind + "\" has no cost of its own to measure J with");
  }
  std::shared_ptr<sim::AnyController<N, M, 1>> controller = std::move(build.controller);
  const System plant = context.plant;
  const std::string csv_name = CsvName(scenario, run);
  const Json description = build.description;

  return [run, plant, cost, cost_source, controller, csv_name, description]() {
    sim::LoopOptions<1> options;
    options.duration = run.duration;
    options.tick = run.tick;
    options.plant_substeps = run.plant_substeps;
    options.sample_ticks = run.sample_ticks;
    for (const auto& [t, v] : run.references) options.references.push_back({t, {v}});
    std::array<double, N> x0;
    std::copy(run.initial_state.begin(), run.initial_state.end(), x0.begin());
    const auto started = std::chrono::steady_clock::now();
    const sim::FaultSpec faults = run.faults.value_or(sim::FaultSpec());
    const auto faulty = sim::SimulateWithFaults(plant, cost, *controller, x0, options, faults);
    const auto& r = faulty.loop;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

    RunOutput out;
    out.label = run.label;
    out.csv_name = csv_name;
    out.csv = "t" + Columns("x_", N) + Columns("x_h_", N) + Columns("u_", M) + Columns("x_r_", 1) +
              Columns("lambda_", N) + ",observed,replanned,status\n";
    out.csv.reserve(r.trace.size() * 16 * (3 * N + M + 4));
    std::vector<double> per_tick, per_event;
    per_tick.reserve(r.trace.size());
    int observations = 0, replans = 0, rejected = 0, out_of_distribution = 0;
    for (const auto& s : r.trace) {
      out.csv += Num(s.t) + Values(s.x) + Values(s.x_h) + Values(s.u) + Values(s.x_r) + Values(s.costate) +
                 (s.observed ? ",1" : ",0") + (s.replanned ? ",1," : ",0,") + std::to_string(s.status) + "\n";
      per_tick.push_back(s.compute_seconds);
      if (s.observed || s.replanned) per_event.push_back(s.compute_seconds);
      observations += s.observed;
      replans += s.replanned;
      if (s.observed) {
        rejected += (s.status & kStatusRejectedObservation) != 0;
        out_of_distribution += (s.status & kStatusOutOfDistribution) != 0;
      }
    }
    const auto& last = r.trace.back();
    const double final_error = std::abs(last.x[cost.referenced[0]] - last.x_r[0]);
    const double operated = std::max(last.t, run.tick);
    // A result only when everything it reports is a number: states and commands can stay finite
    // while J overflows (an initial state or a reference of 1e300).
    const bool finite = r.finite && std::isfinite(r.cost) && std::isfinite(r.tracking) &&
                        std::isfinite(final_error) && std::isfinite(r.max_abs_u);
    out.metrics = {
        {"label", run.label},
        {"mode", "closed-loop"},
        {"trajectory", csv_name},
        {"variables", VariablesJson<System>()},
        {"controller", description},
        {"plant", PlantJson(run)},
        {"cost", CostJson(cost)},
        {"cost_source", cost_source},
        {"initial_state", run.initial_state},
        {"references", run.references},
        {"duration", run.duration},
        {"tick", run.tick},
        {"plant_substeps", run.plant_substeps},
        {"sampling_period", run.every_tick ? Json("every tick") : Json(run.sample_ticks * run.tick)},
        {"sample_ticks", run.sample_ticks},
        {"J", r.cost},
        {"tracking", r.tracking},
        {"max_abs_u", r.max_abs_u},
        {"max_replan_jump", r.max_replan_jump},
        {"observation_jump", ObservationJumpJson(r.observation_jumps, r.max_abs_u)},
        {"final_error", final_error},
        {"finite", finite},
        {"simulated_until", last.t},
        {"observations", observations},
        {"replans", replans},
        {"rejected_observations", rejected},
        {"out_of_distribution_observations", out_of_distribution},
        {"faults", FaultsJson(run.faults, faulty.counts)},
        {"compute",
         {{"per_tick_median_s", Median(per_tick)},
          {"per_tick_max_s", Max(per_tick)},
          {"per_observation_or_replan_median_s", Median(per_event)},
          {"per_observation_or_replan_max_s", Max(per_event)},
          {"total_s", r.compute_seconds},
          {"per_second_of_operation", r.compute_seconds / operated}}},
        {"wall_seconds", wall},
    };
    return out;
  };
}

// ---------------------------------------------------------------------------------------------
// Open loop.

template <class System>
std::function<RunOutput()> PrepareOpenLoop(const Scenario& scenario, const RunSpec& run,
                                           const ControllerContext<System>& context) {
  constexpr int N = System::kStates, M = System::kControls;
  using Cost = typename model::Setup<System>::Cost;
  ObjectReader f(run.controller, "controller");
  f.Allow("kind");
  const std::string weights = ReadString(f.Required("weights", "a hion-weights file"), "controller.weights");
  f.RejectUnknownFields();
  auto loaded = std::make_shared<LoadedWeights<System>>(LoadWeightsFor(context, "controller.weights", weights));
  const Cost cost = run.cost ? CostFromSpec<System>(*run.cost, context.plant) : loaded->setup.cost;
  const std::string cost_source = run.cost ? "scenario" : "controller";
  const System plant = context.plant;
  const std::string csv_name = CsvName(scenario, run);

  return [run, plant, cost, cost_source, loaded, csv_name]() {
    const auto& model = *loaded->setup.model;
    const double* params = loaded->params.data();
    const double horizon = loaded->horizon;
    std::array<double, N> x_o;
    std::copy(run.initial_state.begin(), run.initial_state.end(), x_o.begin());
    const std::array<double, 1> x_r = {run.references.front().second};
    const auto started = std::chrono::steady_clock::now();

    ocp::TranscriptionOptions dt_options;
    dt_options.intervals = run.oracle_intervals;
    // The problem the controller was trained on, its control bounds included.
    const ocp::DirectTranscription<System, Cost> oracle(plant, cost, dt_options, loaded->setup.box);
    const auto optimum = oracle.Solve(x_o, x_r, horizon);

    const int n = run.grid_intervals + run.grid_intervals % 2;  // even, for Simpson
    RunOutput out;
    out.label = run.label;
    out.csv_name = csv_name;
    out.csv = "t" + Columns("x_h_", N) + Columns("u_h_", M) + Columns("lambda_h_", N) + Columns("x_dt_", N) +
              Columns("u_dt_", M) + Columns("lambda_dt_", N) + Columns("x_r_", 1) + "\n";
    double simpson = 0.0, max_abs_u = 0.0;
    std::array<double, N> x_end{};
    for (int i = 0; i <= n; ++i) {
      const double t = horizon * i / n;
      const auto plan = model.template Evaluate<System::kOrder, true>(params, t, x_o, x_r);
      const auto x = plan.State();
      const auto u = plan.Control();
      const auto lambda = plan.Costate();
      simpson += (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * cost(t, x, x_r, u);
      for (double v : u) max_abs_u = std::max(max_abs_u, std::abs(v));
      if (i == n) x_end = x;
      std::array<double, N> x_dt, l_dt;
      std::array<double, M> u_dt;
      x_dt.fill(std::numeric_limits<double>::quiet_NaN());
      l_dt = x_dt;
      u_dt.fill(std::numeric_limits<double>::quiet_NaN());
      if (!optimum.times.empty() && optimum.states.size() == optimum.times.size()) {
        x_dt = ocp::InterpolateNodes(optimum.times, optimum.states, t);
        if (optimum.costates.size() == optimum.times.size())
          l_dt = ocp::InterpolateNodes(optimum.times, optimum.costates, t);
        const std::size_t k = std::min<std::size_t>(
            static_cast<std::size_t>(t / horizon * optimum.controls.size()), optimum.controls.size() - 1);
        u_dt = optimum.controls[k];
      }
      out.csv += Num(t) + Values(x) + Values(u) + Values(lambda) + Values(x_dt) + Values(u_dt) + Values(l_dt) +
                 Values(x_r) + "\n";
    }
    const double j_h = simpson * horizon / (3.0 * n);
    const double j_star = optimum.converged ? optimum.cost : std::numeric_limits<double>::quiet_NaN();
    // The closed form is of the unbounded problem: no limit for a bounded one.
    const auto limit = loaded->setup.box.AnyBounded()
                           ? std::nullopt
                           : train::CalculusOfVariationsLimit(SpecOf(cost), System::kPrimitives,
                                                              System::kOrder, x_o[0], x_r[0], horizon);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const double terminal_error = std::abs(x_end[cost.referenced[0]] - x_r[0]);
    out.metrics = {
        {"label", run.label},
        {"mode", "open-loop"},
        {"finite", std::isfinite(j_h) && std::isfinite(terminal_error) && std::isfinite(max_abs_u)},
        {"trajectory", csv_name},
        {"variables", VariablesJson<System>()},
        {"controller", {{"kind", "hion"}, {"weights", loaded->path}, {"horizon", horizon}}},
        {"plant", PlantJson(run)},
        {"cost", CostJson(cost)},
        {"cost_source", cost_source},
        {"x_o", run.initial_state},
        {"x_r", {x_r[0]}},
        {"horizon", horizon},
        {"J_h", j_h},
        {"J_star", j_star},
        {"J_h_over_J_star", j_h / j_star},
        {"J_lim", limit ? Json(*limit) : Json(nullptr)},
        {"terminal_error", terminal_error},
        {"max_abs_u_h", max_abs_u},
        {"oracle",
         {{"intervals", run.oracle_intervals},
          {"converged", optimum.converged},
          {"message", optimum.message},
          {"solve_seconds", optimum.solve_seconds}}},
        {"grid_intervals", n},
        {"wall_seconds", wall},
    };
    if (loaded->setup.box.AnyBounded()) {
      out.metrics["controller"]["control_bounds"] = DescribeBox(loaded->setup.box);
      out.metrics["oracle"]["regularisation"] = optimum.regularisation;
      out.metrics["oracle"]["suboptimality_bound"] = optimum.suboptimality_bound;
    }
    return out;
  };
}

}  // namespace

bool PrepareScenario(const Scenario& scenario, const ExperimentOptions& options, PreparedScenario* out,
                     std::string* error) {
  PreparedScenario prepared;
  prepared.scenario = &scenario;
  double trajectory_bytes = 0.0;  // every run's rows are kept until all outputs are written
  for (const RunSpec& run : scenario.runs) {
    try {
      const bool known = model::DispatchSystem(run.system, [&](auto system) {
        using System = decltype(system);
        constexpr int kRowValues = 4 + 3 * System::kStates + System::kControls + 1;
        const double rows = run.mode == Mode::kClosedLoop ? std::round(run.duration / run.tick) + 1
                                                          : double(run.grid_intervals) + 1;
        trajectory_bytes += rows * kRowValues * kBytesPerRowValue;
        model::ApplyConstants(run.plant_constants, &system);
        const ControllerContext<System> context{run, system, scenario.directory, options.repo_directory,
                                                options.shipped_directory, &prepared.inputs};
        try {
          prepared.runs.push_back(run.mode == Mode::kClosedLoop ? PrepareClosedLoop(scenario, run, context)
                                                                : PrepareOpenLoop(scenario, run, context));
          prepared.output_names.push_back(CsvName(scenario, run));
        } catch (const MissingInput& missing) {
          if (!run.skip_if_missing) throw InvalidDocument{"", missing.message};
          std::fprintf(stderr, "hion-sim: skipping run \"%s\": %s\n", run.label.c_str(), missing.message.c_str());
          RunOutput skipped;
          skipped.label = run.label;
          skipped.skipped = true;
          skipped.metrics = {{"label", run.label}, {"skipped", missing.message}};
          prepared.runs.push_back([skipped]() { return skipped; });
        }
      });
      if (!known) Fail("plant.system", "unknown system \"" + run.system + "\"");
    } catch (const InvalidDocument& e) {
      if (error != nullptr) *error = run.context + e.message;
      return false;
    } catch (const std::exception& e) {
      if (error != nullptr) *error = run.context + "internal error: " + e.what();
      return false;
    }
  }
  if (!model::CheckMemory(trajectory_bytes,
                          "keeping the runs' trajectories until every output is written", error))
    return false;
  prepared.output_names.push_back("metrics.json");
  *out = std::move(prepared);
  return true;
}

bool RunScenario(const PreparedScenario& prepared, std::vector<RunOutput>* outputs, std::string* error) {
  std::vector<RunOutput> results;
  try {
    for (const auto& run : prepared.runs) results.push_back(run());
  } catch (const std::exception& e) {
    if (error != nullptr) *error = std::string("run ") + std::to_string(results.size()) + ": " + e.what();
    return false;
  }
  *outputs = std::move(results);
  return true;
}

Json MetricsDocument(const Scenario& scenario, const std::vector<RunOutput>& outputs) {
  Json runs = Json::array();
  for (const RunOutput& o : outputs) runs.push_back(o.metrics);
  return {{"format", "hion-metrics"}, {"version", 1}, {"scenario", scenario.name},
          {"description", scenario.description}, {"runs", runs}};
}

bool WriteOutputs(const std::string& directory, const Scenario& scenario, const std::vector<RunOutput>& outputs,
                  std::string* error) {
  namespace fs = std::filesystem;
  std::vector<std::pair<std::string, const std::string*>> files;
  // A path in another encoding is recorded with U+FFFD, instead of failing after the runs.
  const std::string metrics =
      MetricsDocument(scenario, outputs).dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
  for (const RunOutput& o : outputs)
    if (!o.skipped) files.emplace_back(o.csv_name, &o.csv);
  files.emplace_back("metrics.json", &metrics);

  std::error_code ec;
  fs::create_directories(directory, ec);
  if (ec || !fs::is_directory(directory)) {
    if (error != nullptr) *error = directory + ": cannot create the output directory: " + ec.message();
    return false;
  }
  // All or none: model::WriteFilesAtomically writes every temporary file before it renames one.
  std::vector<model::FileToWrite> writes;
  for (const auto& [name, contents] : files)
    writes.push_back({(fs::path(directory) / name).string(), *contents});
  return model::WriteFilesAtomically(writes, error);
}

}  // namespace hion::experiments
