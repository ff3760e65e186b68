// Hion — reading scenario files. See hion/experiments/scenario.h and docs/experiments.md.
#include "hion/experiments/scenario.h"

#include <cmath>
#include <filesystem>
#include <set>
#include <tuple>

#include "hion/model/files.h"
#include "hion/model/formats.h"
#include "hion/model/json_reader.h"
#include "hion/model/json_text.h"
#include "hion/model/systems.h"

namespace hion::experiments {
namespace {

using model::Describe;
using model::ElementPath;
using model::Fail;
using model::FieldPath;
using model::ReadBool;
using model::ReadChoice;
using model::ReadInteger;
using model::ReadNumber;
using model::ReadNumbers;
using model::ReadPositive;
using model::ReadString;
using model::ObjectReader;
using model::InvalidDocument;

using Json = nlohmann::json;

using model::Join;

int StatesOf(const std::string& system) {
  int n = -1;
  model::DispatchSystem(system, [&](auto s) { n = decltype(s)::kStates; });
  return n;
}

bool ValidLabel(const std::string& label) {
  if (label.empty() || label.size() > 64) return false;
  for (char c : label)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) return false;
  return label != "." && label != "..";
}

/// A duration in seconds >= 0 that is a whole number of ticks.
double ReadWholeTicks(const Json& j, const std::string& path, double tick) {
  const double v = ReadNumber(j, path);
  if (v < 0.0) Fail(path, "expected a number >= 0; found " + Describe(j));
  const double k = v / tick;
  if (std::abs(k - std::round(k)) > 1e-6 * std::max(1.0, k))
    Fail(path, "expected a whole number of ticks (" + Describe(Json(tick)) + " s); found " + Describe(j));
  return v;
}

/// [from, until) with 0 <= from < until.
std::pair<double, double> ReadInterval(const Json& j, const std::string& path) {
  const auto v = ReadNumbers(j, path, 2, "[from, until) in seconds");
  if (v[0] < 0.0) Fail(ElementPath(path, 0), "expected a time >= 0; found " + Describe(j[0]));
  if (!(v[1] > v[0])) Fail(ElementPath(path, 1), "expected until > from; found " + Describe(j[1]));
  return {v[0], v[1]};
}

/// The "faults" block of a closed-loop run (docs/experiments.md, Faults), after its timing.
sim::FaultSpec ReadFaults(const Json& j, const RunSpec& run) {
  sim::FaultSpec spec;
  ObjectReader f(j, "faults");
  if (const Json* v = f.Find("seed"))
    spec.seed = static_cast<std::uint64_t>(ReadInteger(*v, "faults.seed", 0, std::int64_t(1) << 53));
  if (const Json* v = f.Find("active")) std::tie(spec.active_from, spec.active_until) = ReadInterval(*v, "faults.active");
  if (const Json* v = f.Find("noise_sigma")) {
    spec.noise_sigma = ReadNumber(*v, "faults.noise_sigma");
    if (spec.noise_sigma < 0.0) Fail("faults.noise_sigma", "expected a number >= 0; found " + Describe(*v));
  }
  if (const Json* v = f.Find("delay")) {
    spec.delay = ReadWholeTicks(*v, "faults.delay", run.tick);
    if (spec.delay > run.duration) Fail("faults.delay", "longer than the duration");
    if (spec.delay / run.tick > 1e6) Fail("faults.delay", "more than 1e6 ticks");
  }
  if (const Json* v = f.Find("delay_stamp")) {
    const std::string stamp = ReadChoice(*v, "faults.delay_stamp", {"measurement", "arrival"});
    spec.delay_stamp = stamp == "arrival" ? sim::DelayStamp::kArrival : sim::DelayStamp::kMeasurement;
  }
  if (const Json* v = f.Find("dropout")) {
    spec.dropout = ReadNumber(*v, "faults.dropout");
    if (spec.dropout < 0.0 || spec.dropout > 1.0)
      Fail("faults.dropout", "expected a probability in [0, 1]; found " + Describe(*v));
  }
  if (const Json* v = f.Find("jitter")) {
    spec.jitter = ReadWholeTicks(*v, "faults.jitter", run.tick);
    if (spec.jitter > 0.0 && !(2.0 * spec.jitter < run.sample_ticks * run.tick - 0.5 * run.tick))
      Fail("faults.jitter", "expected 2 jitter < sampling_period (" +
                                  Describe(Json(run.sample_ticks * run.tick)) +
                                  " s), so that observations stay in order; found " + Describe(*v));
  }
  if (const Json* v = f.Find("saturation")) spec.saturation = ReadPositive(*v, "faults.saturation");
  if (const Json* v = f.Find("nan_burst")) std::tie(spec.nan_from, spec.nan_until) = ReadInterval(*v, "faults.nan_burst");
  f.RejectUnknownFields();
  return spec;
}

/// "references": [time, value] steps from t = 0 with strictly increasing times.
void ReadReferences(const Json& refs, RunSpec* run) {
  if (!refs.is_array() || refs.empty())
    Fail("references", "expected a non-empty array of [time, value]; found " + Describe(refs));
  for (std::size_t i = 0; i < refs.size(); ++i) {
    const std::string path = ElementPath("references", i);
    const auto step = ReadNumbers(refs[i], path, 2, "[time, value]: this build has one referenced state");
    if (step[0] < 0.0) Fail(ElementPath(path, 0), "expected a time >= 0; found " + Describe(refs[i][0]));
    if (i == 0 && step[0] != 0.0)
      Fail(ElementPath(path, 0), "the first reference must apply from t = 0; found " + Describe(refs[i][0]));
    if (i > 0 && !(step[0] > run->references.back().first))
      Fail(ElementPath(path, 0), "times must increase strictly; found " + Describe(refs[i][0]) +
                                       " after " + Describe(refs[i - 1][0]));
    run->references.emplace_back(step[0], step[1]);
  }
  if (run->mode == Mode::kOpenLoop && run->references.size() != 1)
    Fail("references", "open-loop mode takes exactly one reference (the plan's x_r); found " +
                             std::to_string(run->references.size()));
}

/// A closed-loop run's "timing": the tick, plant substeps and sampling period (after "duration").
void ReadTiming(const Json& timing, RunSpec* run) {
  ObjectReader t(timing, "timing");
  if (const Json* v = t.Find("tick")) run->tick = ReadPositive(*v, "timing.tick");
  if (run->tick > run->duration) Fail("timing.tick", "the tick is longer than the duration");
  const double ticks = run->duration / run->tick;
  if (ticks > kMaxTicks) Fail("timing.tick", "more than 1e8 ticks in the duration");
  if (std::abs(ticks - std::round(ticks)) > 1e-6 * std::max(1.0, ticks))
    Fail("duration", "expected a whole number of ticks (" + Describe(Json(run->tick)) + " s)");
  if (const Json* v = t.Find("plant_substeps"))
    run->plant_substeps = static_cast<int>(ReadInteger(*v, "timing.plant_substeps", 1, 100000));
  if (std::round(ticks) * run->plant_substeps > kMaxPlantSteps)
    Fail("timing.plant_substeps", "ticks × plant_substeps is " + std::to_string(std::llround(ticks)) +
                                      " × " + std::to_string(run->plant_substeps) +
                                      "; at most 1e9 plant steps are simulated");
  const Json& period = t.Required("sampling_period", "seconds between observations, or \"every tick\"");
  if (period.is_string()) {
    ReadChoice(period, "timing.sampling_period", {"every tick"});
    run->every_tick = true;
    run->sample_ticks = 1;
  } else {
    const double delta = ReadPositive(period, "timing.sampling_period");
    // Bounded before the count is made an int (a period of 1e300 s would wrap it to 0).
    if (delta > run->duration)
      Fail("timing.sampling_period", "longer than the duration (" + Describe(Json(run->duration)) +
                                         " s); found " + Describe(period));
    const double k = delta / run->tick;
    if (std::abs(k - std::round(k)) > 1e-6 * std::max(1.0, k) || std::round(k) < 1)
      Fail("timing.sampling_period", "expected a whole number of ticks (" + Describe(Json(run->tick)) +
                                           " s); found " + Describe(period));
    run->sample_ticks = static_cast<int>(std::lround(k));
  }
  t.RejectUnknownFields();
}

/// One run's document (the scenario with the run's changes merged in), without the fields only
/// the top level has.
RunSpec ReadRun(const Json& doc) {
  RunSpec run;
  ObjectReader f(doc, "");
  if (const Json* v = f.Find("label")) {
    run.label = ReadString(*v, "label");
    if (!ValidLabel(run.label))
      Fail("label", "expected 1 to 64 characters from A-Z a-z 0-9 . _ -; found " + Describe(*v));
  }
  if (const Json* v = f.Find("skip_if_missing")) run.skip_if_missing = ReadBool(*v, "skip_if_missing");
  const std::string mode =
      ReadChoice(f.Required("mode", "\"closed-loop\" or \"open-loop\""), "mode", {"closed-loop", "open-loop"});
  run.mode = mode == "open-loop" ? Mode::kOpenLoop : Mode::kClosedLoop;

  {
    ObjectReader plant(f.Required("plant", "it names the system simulated"), "plant");
    run.system = ReadString(plant.Required("system", "known: " + Join(model::SystemNames())), "plant.system");
    std::map<std::string, double> defaults;
    if (!model::DispatchSystem(run.system, [&](auto s) { defaults = model::DefaultConstants(s); }))
      Fail("plant.system", "unknown system \"" + run.system + "\" (known: " + Join(model::SystemNames()) + ")");
    if (const Json* c = plant.Find("constants")) {
      if (!c->is_object()) Fail("plant.constants", "expected an object; found " + Describe(*c));
      for (auto it = c->begin(); it != c->end(); ++it) {
        const std::string path = "plant.constants." + it.key();
        if (defaults.count(it.key()) == 0) {
          std::vector<std::string> names;
          for (const auto& d : defaults) names.push_back(d.first);
          Fail(path, "unknown constant of " + run.system + " (known: " +
                           (names.empty() ? std::string("none") : Join(names)) + ")");
        }
        run.plant_constants[it.key()] = ReadNumber(*it, path);
      }
    }
    plant.RejectUnknownFields();
  }
  const int n = StatesOf(run.system);
  run.initial_state = ReadNumbers(f.Required("initial_state"), "initial_state", static_cast<std::size_t>(n),
                                  "one per state of " + run.system);

  ReadReferences(f.Required("references", "a list of [time, value] steps"), &run);

  if (const Json* c = f.Find("cost")) run.cost = model::ReadCostBlock(*c, "cost", run.system);

  {
    const Json& c = f.Required("controller", "it says which controller runs");
    ObjectReader controller(c, "controller");
    const std::vector<std::string> kinds = ControllerKindNames();
    run.controller_kind = ReadChoice(controller.Required("kind", "known: " + Join(kinds)), "controller.kind", kinds);
    run.controller = c;  // the kind's factory reads the rest, strictly, before anything runs
  }

  const Json* duration = f.Find("duration");
  const Json* timing = f.Find("timing");
  const Json* open_loop = f.Find("open_loop");
  const Json* faults = f.Find("faults");
  if (run.mode == Mode::kClosedLoop) {
    if (open_loop != nullptr) Fail("open_loop", "only allowed with \"mode\": \"open-loop\"");
    if (duration == nullptr) Fail("duration", "required field is missing; seconds of closed loop");
    run.duration = ReadPositive(*duration, "duration");
    if (run.duration > kMaxDuration)
      Fail("duration", "expected at most 1e6 s (bounds the time stamps and the work); found " +
                           Describe(*duration));
    if (timing == nullptr) Fail("timing", "required field is missing; it gives tick and sampling_period");
    ReadTiming(*timing, &run);
    // null (a run's merge patch removing the scenario's faults) means none.
    if (faults != nullptr && !faults->is_null()) run.faults = ReadFaults(*faults, run);
  } else {
    if (faults != nullptr) Fail("faults", "only allowed with \"mode\": \"closed-loop\"");
    if (duration != nullptr) Fail("duration", "not used in open-loop mode: the plan spans the controller's t_f");
    if (timing != nullptr) Fail("timing", "not used in open-loop mode");
    if (run.controller_kind != "hion")
      Fail("controller.kind", "open-loop mode evaluates a Hion plan: expected \"hion\"; found \"" +
                                    run.controller_kind + "\"");
    if (open_loop != nullptr) {
      ObjectReader o(*open_loop, "open_loop");
      if (const Json* v = o.Find("grid_intervals"))
        run.grid_intervals = static_cast<int>(ReadInteger(*v, "open_loop.grid_intervals", 2, 1000000));
      if (const Json* v = o.Find("oracle_intervals"))
        run.oracle_intervals = static_cast<int>(ReadInteger(*v, "open_loop.oracle_intervals", 1, 100000));
      o.RejectUnknownFields();
    }
  }
  f.RejectUnknownFields();
  return run;
}

/// The fields a scenario has once, not per run.
const std::set<std::string> kTopLevelOnly = {"format", "version", "name", "description", "runs"};

void ReadScenario(const Json& j, const std::string& default_name, Scenario* out) {
  if (!j.is_object()) Fail("", "expected an object; found " + Describe(j));
  const auto format = j.find("format");
  if (format == j.end()) Fail("format", "required field is missing; expected \"hion-scenario\"");
  if (ReadString(*format, "format") != kScenarioFormat) {
    std::string hint;
    if (*format == model::kWeightsFormat) hint = " (this is a weights file, not a scenario)";
    if (*format == model::kConfigFormat) hint = " (this is a training config, not a scenario)";
    Fail("format", "expected \"hion-scenario\"; found " + Describe(*format) + hint);
  }
  const auto version = j.find("version");
  if (version == j.end()) Fail("version", "required field is missing; expected 1");
  const std::int64_t v = ReadInteger(*version, "version", 0, 1 << 30);
  if (v != kScenarioVersion)
    Fail("version", "unsupported version " + std::to_string(v) + " (this build reads version 1)");
  Scenario s;
  s.name = default_name;
  if (j.contains("name")) s.name = ReadString(j["name"], "name");
  if (j.contains("description")) s.description = ReadString(j["description"], "description");

  Json base = j;
  for (const std::string& k : kTopLevelOnly) base.erase(k);
  if (!j.contains("runs")) {
    s.runs.push_back(ReadRun(base));
    *out = std::move(s);
    return;
  }
  const Json& runs = j["runs"];
  if (!runs.is_array() || runs.empty())
    Fail("runs", "expected a non-empty array of run objects; found " + Describe(runs));
  s.multiple_runs = true;
  std::set<std::string> labels;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string path = ElementPath("runs", i);
    const Json& patch = runs[i];
    if (!patch.is_object()) Fail(path, "expected an object; found " + Describe(patch));
    if (!patch.contains("label")) Fail(FieldPath(path, "label"), "required field is missing; it names the run's files");
    const std::string label = ReadString(patch["label"], FieldPath(path, "label"));
    if (!ValidLabel(label))
      Fail(FieldPath(path, "label"), "expected 1 to 64 characters from A-Z a-z 0-9 . _ -; found " +
                                           Describe(patch["label"]));
    if (!labels.insert(label).second) Fail(FieldPath(path, "label"), "label \"" + label + "\" is used twice");
    Json merged = base;
    for (auto it = patch.begin(); it != patch.end(); ++it) {
      if (kTopLevelOnly.count(it.key()))
        Fail(FieldPath(path, it.key()), "belongs to the whole scenario; a run cannot change it");
      // A controller with a kind is a new controller; without one it changes the base's fields.
      if (it.key() == "controller" && it->is_object() && it->contains("kind")) {
        merged["controller"] = *it;
      } else if (merged.contains(it.key())) {
        merged[it.key()].merge_patch(*it);
      } else {
        merged[it.key()] = *it;
      }
    }
    try {
      s.runs.push_back(ReadRun(merged));
    } catch (const InvalidDocument& e) {
      throw InvalidDocument{e.path, path + " (label \"" + label + "\"), with the run's changes applied: " + e.message};
    }
    s.runs.back().context = path + " (label \"" + label + "\"): ";
  }
  *out = std::move(s);
}

}  // namespace

std::vector<std::string> ControllerKindNames() {
  return std::vector<std::string>(kControllerKindNames.begin(), kControllerKindNames.end());
}

bool ParseScenario(const nlohmann::json& document, const std::string& name, const std::string& directory,
                   Scenario* out, std::string* error) {
  Scenario s;
  if (!model::ReportErrors(error, [&] { ReadScenario(document, name, &s); })) return false;
  s.directory = directory;
  *out = std::move(s);
  return true;
}

bool LoadScenario(const std::string& path, Scenario* out, std::string* error) {
  std::string text;
  if (!model::ReadFile(path, &text, error, kMaxScenarioBytes, "a scenario")) return false;
  nlohmann::json j;
  std::string why;
  if (!model::ParseJsonText(text, &j, &why)) {
    if (error != nullptr) *error = path + ": " + why;
    return false;
  }
  const std::filesystem::path p(path);
  const std::string directory = p.has_parent_path() ? p.parent_path().string() : std::string(".");
  if (!ParseScenario(j, p.stem().string(), directory, out, &why)) {
    if (error != nullptr) *error = path + ": " + why;
    return false;
  }
  return true;
}

}  // namespace hion::experiments
