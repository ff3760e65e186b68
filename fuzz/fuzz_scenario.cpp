// Fuzz target: hion-sim's scenario reader (experiments/include/hion/experiments/scenario.h), from
// text as LoadScenario() reads it once the file is in memory: ParseJsonText, then ParseScenario.
//
// Invariants besides "no crash, no sanitizer report" (fuzz_common.h): the JSON layer round-trips
// any document; a rejected scenario has a message naming a field ("PATH: problem") and leaves the
// output as it was; an accepted one satisfies the bounds of docs/experiments.md for every run
// (label, system and constants, one initial state per state of the system, references from t = 0
// strictly increasing and exactly one in open loop, the cost block's sizes, a known controller
// kind, the closed loop's duration, tick, tick and plant-step counts and sampling period, the
// faults block, the open loop's grids), each run's label is the one its patch gave (unique), and
// reading the same document again gives the same scenario bit for bit. The controller's own
// fields are the kind's factory's to check (PrepareScenario, not fuzzed: it loads files and needs
// Ceres), so only its "kind" is checked here.
#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include "fuzz_common.h"
#include "hion/experiments/scenario.h"

namespace {

using namespace hion;
using experiments::Mode;
using experiments::RunSpec;
using experiments::Scenario;
using hion::fuzz::Json;

constexpr const char* kDefaultName = "fuzz-default-name";
constexpr const char* kDirectory = "fuzz/directory";

// Every field of a scenario as text, doubles by their bits, so that two scenarios compare
// exactly ("-0" and "0" differ) and a difference prints readably.
std::string Bits(double v) {
  std::uint64_t u;
  std::memcpy(&u, &v, sizeof u);
  char text[64];
  std::snprintf(text, sizeof text, "%.17g/%016llx", v, static_cast<unsigned long long>(u));
  return text;
}

std::string Bits(const std::vector<double>& v) {
  std::string s = "[";
  for (const double x : v) s += Bits(x) + " ";
  return s + "]";
}

std::string Fingerprint(const RunSpec& r) {
  std::string s = "label=" + r.label + "\ncontext=" + r.context +
                  "\nmode=" + std::to_string(static_cast<int>(r.mode)) +
                  "\nskip=" + std::to_string(r.skip_if_missing) + "\nsystem=" + r.system + "\n";
  for (const auto& [name, value] : r.plant_constants)
    s += "constant " + name + "=" + Bits(value) + "\n";
  s += "x0=" + Bits(r.initial_state) + "\nreferences=";
  for (const auto& [t, v] : r.references) s += "(" + Bits(t) + "," + Bits(v) + ")";
  s += "\ncost=";
  if (r.cost) {
    for (const int i : r.cost->referenced) s += std::to_string(i) + " ";
    s += Bits(r.cost->state_weight) + Bits(r.cost->error_weight) + Bits(r.cost->control_weight);
  }
  s += "\ncontroller=" + r.controller.dump() + "\nkind=" + r.controller_kind +
       "\nduration=" + Bits(r.duration) + " tick=" + Bits(r.tick) +
       " substeps=" + std::to_string(r.plant_substeps) +
       " sample_ticks=" + std::to_string(r.sample_ticks) +
       " every_tick=" + std::to_string(r.every_tick) + "\nfaults=";
  if (r.faults) {
    const sim::FaultSpec& f = *r.faults;
    s += std::to_string(f.seed) + " " + Bits(f.active_from) + " " + Bits(f.active_until) + " " +
         Bits(f.noise_sigma) + " " + Bits(f.delay) + " " +
         std::to_string(static_cast<int>(f.delay_stamp)) + " " + Bits(f.dropout) + " " +
         Bits(f.jitter) + " " + Bits(f.saturation) + " " + Bits(f.nan_from) + " " +
         Bits(f.nan_until);
  }
  s += "\ngrid=" + std::to_string(r.grid_intervals) +
       " oracle=" + std::to_string(r.oracle_intervals);
  return s + "\n";
}

std::string Fingerprint(const Scenario& s) {
  std::string f = "name=" + s.name + "\ndescription=" + s.description +
                  "\ndirectory=" + s.directory + "\nmultiple=" + std::to_string(s.multiple_runs) +
                  "\n";
  for (const RunSpec& r : s.runs) f += "--- run\n" + Fingerprint(r);
  return f;
}

Scenario Sentinel() {
  Scenario s;
  s.name = "(sentinel)";
  s.directory = "(nowhere)";
  s.runs.resize(2);
  s.runs[1].label = "sentinel";
  s.runs[1].references = {{0.0, -0.0}};
  return s;
}

/// Whether k is within the reader's tolerance of a whole number (it allows 1e-6 relative).
bool WholeMultiple(double value, double tick) {
  const double k = value / tick;
  return std::abs(k - std::round(k)) <= 1e-6 * std::max(1.0, k);
}

bool ValidLabel(const std::string& label) {
  if (label.empty() || label.size() > 64 || label == "." || label == "..") return false;
  for (const char c : label) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

void CheckCost(const model::CostSpec& cost, int n, int m) {
  HION_FUZZ_CHECK(!cost.referenced.empty(), "cost: nothing referenced");
  std::set<int> distinct;
  for (const int i : cost.referenced) {
    HION_FUZZ_CHECK(i >= 0 && i < n, "cost.referenced: state " + std::to_string(i));
    HION_FUZZ_CHECK(distinct.insert(i).second, "cost.referenced: a state twice");
  }
  fuzz::CheckWeights(cost.state_weight, static_cast<std::size_t>(n), "cost.state_weight");
  fuzz::CheckWeights(cost.error_weight, cost.referenced.size(), "cost.error_weight");
  fuzz::CheckWeights(cost.control_weight, static_cast<std::size_t>(m), "cost.control_weight");
  bool any = false;
  for (const auto* w : {&cost.state_weight, &cost.error_weight, &cost.control_weight})
    for (const double v : *w) any = any || v != 0.0;
  HION_FUZZ_CHECK(any, "cost: every weight is zero");
}

void CheckFaults(const sim::FaultSpec& f, const RunSpec& r) {
  const double period = r.sample_ticks * r.tick;
  HION_FUZZ_CHECK(f.seed <= (std::uint64_t{1} << 53), "faults.seed beyond 2^53");
  HION_FUZZ_CHECK(f.active_from >= 0 && f.active_from < f.active_until, "faults.active");
  HION_FUZZ_CHECK(!std::isnan(f.active_until), "faults.active: NaN");
  HION_FUZZ_CHECK(fuzz::Finite(f.noise_sigma) && f.noise_sigma >= 0, "faults.noise_sigma");
  HION_FUZZ_CHECK(fuzz::Finite(f.delay) && f.delay >= 0 && f.delay <= r.duration,
                  "faults.delay " + Bits(f.delay));
  HION_FUZZ_CHECK(f.delay / r.tick <= 1e6 && WholeMultiple(f.delay, r.tick), "faults.delay ticks");
  HION_FUZZ_CHECK(f.dropout >= 0 && f.dropout <= 1, "faults.dropout");
  HION_FUZZ_CHECK(fuzz::Finite(f.jitter) && f.jitter >= 0 && WholeMultiple(f.jitter, r.tick),
                  "faults.jitter");
  // Observations stay in order: 2 jitter < Δ (the reader keeps half a tick of margin).
  if (f.jitter > 0) HION_FUZZ_CHECK(2 * f.jitter < period, "faults.jitter >= Δ / 2");
  HION_FUZZ_CHECK(f.saturation > 0 && !std::isnan(f.saturation), "faults.saturation");
  HION_FUZZ_CHECK(f.nan_from >= 0 || !f.HasNanBurst(), "faults.nan_burst");
  HION_FUZZ_CHECK(fuzz::Finite(f.nan_from) && fuzz::Finite(f.nan_until),
                  "faults.nan_burst: not finite");
}

void CheckRun(const RunSpec& r, const std::string& expected_label, const std::string& context) {
  HION_FUZZ_CHECK(r.label == expected_label, "label " + r.label + ", expected " + expected_label);
  HION_FUZZ_CHECK(ValidLabel(r.label), "label \"" + r.label + "\"");
  HION_FUZZ_CHECK(r.context == context, "context \"" + r.context + "\"");
  int n = -1, m = -1;
  std::map<std::string, double> defaults;
  const bool known = model::DispatchSystem(r.system, [&](auto system) {
    n = decltype(system)::kStates;
    m = decltype(system)::kControls;
    defaults = model::DefaultConstants(system);
  });
  HION_FUZZ_CHECK(known, "accepted an unknown system \"" + r.system + "\"");
  for (const auto& [name, value] : r.plant_constants) {
    HION_FUZZ_CHECK(defaults.count(name) == 1, "plant.constants: unknown " + name);
    HION_FUZZ_CHECK(fuzz::Finite(value), "plant.constants." + name + ": not finite");
  }
  HION_FUZZ_CHECK(r.initial_state.size() == static_cast<std::size_t>(n),
                  "initial_state: " + std::to_string(r.initial_state.size()) + " numbers for " +
                      std::to_string(n) + " states");
  for (const double v : r.initial_state) HION_FUZZ_CHECK(fuzz::Finite(v), "initial_state");

  HION_FUZZ_CHECK(!r.references.empty(), "no references");
  HION_FUZZ_CHECK(r.references.front().first == 0.0, "the first reference is not at t = 0");
  for (std::size_t i = 0; i < r.references.size(); ++i) {
    HION_FUZZ_CHECK(fuzz::Finite(r.references[i].first) && fuzz::Finite(r.references[i].second),
                    "references: not finite");
    if (i > 0)
      HION_FUZZ_CHECK(r.references[i].first > r.references[i - 1].first,
                      "references: times not strictly increasing at " + std::to_string(i));
  }
  if (r.cost) CheckCost(*r.cost, n, m);

  bool kind_known = false;
  for (const std::string_view kind : experiments::kControllerKindNames)
    kind_known = kind_known || r.controller_kind == kind;
  HION_FUZZ_CHECK(kind_known, "controller.kind \"" + r.controller_kind + "\"");
  HION_FUZZ_CHECK(r.controller.is_object() && r.controller.contains("kind") &&
                      r.controller["kind"] == r.controller_kind,
                  "controller: " + r.controller.dump());

  if (r.mode == Mode::kClosedLoop) {
    HION_FUZZ_CHECK(r.duration > 0 && r.duration <= experiments::kMaxDuration,
                    "duration " + Bits(r.duration));
    HION_FUZZ_CHECK(fuzz::Finite(r.tick) && r.tick > 0 && r.tick <= r.duration,
                    "timing.tick " + Bits(r.tick));
    const double ticks = r.duration / r.tick;
    HION_FUZZ_CHECK(ticks <= experiments::kMaxTicks && WholeMultiple(r.duration, r.tick),
                    "duration / tick = " + Bits(ticks));
    HION_FUZZ_CHECK(r.plant_substeps >= 1 && r.plant_substeps <= 100000, "timing.plant_substeps");
    HION_FUZZ_CHECK(std::round(ticks) * r.plant_substeps <= experiments::kMaxPlantSteps,
                    "more than 1e9 plant steps");
    HION_FUZZ_CHECK(r.sample_ticks >= 1, "sample_ticks " + std::to_string(r.sample_ticks));
    if (r.every_tick) HION_FUZZ_CHECK(r.sample_ticks == 1, "every tick, but sample_ticks > 1");
    // Δ = sample_ticks · tick is at most the duration (up to the whole-tick tolerance).
    HION_FUZZ_CHECK(r.sample_ticks <= std::round(ticks) + 1e-6 * std::max(1.0, ticks),
                    "sampling period longer than the duration: " + std::to_string(r.sample_ticks) +
                        " ticks of " + Bits(ticks));
    if (r.faults) CheckFaults(*r.faults, r);
  } else {
    HION_FUZZ_CHECK(r.mode == Mode::kOpenLoop, "mode");
    HION_FUZZ_CHECK(r.references.size() == 1, "open loop with several references");
    HION_FUZZ_CHECK(r.controller_kind == "hion", "open loop with kind " + r.controller_kind);
    HION_FUZZ_CHECK(!r.faults, "open loop with faults");
    HION_FUZZ_CHECK(r.duration == 0.0, "open loop with a duration");
    HION_FUZZ_CHECK(r.grid_intervals >= 2 && r.grid_intervals <= 1000000,
                    "open_loop.grid_intervals");
    HION_FUZZ_CHECK(r.oracle_intervals >= 1 && r.oracle_intervals <= 100000,
                    "open_loop.oracle_intervals");
  }
}

void CheckScenario(const Json& document, const Scenario& s) {
  HION_FUZZ_CHECK(s.directory == kDirectory, "directory " + s.directory);
  const std::string name =
      document.contains("name") ? document["name"].get<std::string>() : std::string(kDefaultName);
  HION_FUZZ_CHECK(s.name == name, "name " + s.name);
  const bool has_runs = document.contains("runs");
  HION_FUZZ_CHECK(s.multiple_runs == has_runs, "multiple_runs");
  if (!has_runs) {
    HION_FUZZ_CHECK(s.runs.size() == 1,
                    "a scenario without runs has " + std::to_string(s.runs.size()));
    const std::string label =
        document.contains("label") ? document["label"].get<std::string>() : std::string("run");
    CheckRun(s.runs[0], label, "");
    return;
  }
  const Json& runs = document["runs"];
  HION_FUZZ_CHECK(runs.is_array() && !runs.empty() && s.runs.size() == runs.size(),
                  std::to_string(s.runs.size()) + " runs for " + runs.dump());
  std::set<std::string> labels;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string label = runs[i]["label"].get<std::string>();
    HION_FUZZ_CHECK(labels.insert(label).second, "label \"" + label + "\" twice");
    CheckRun(s.runs[i], label, "runs[" + std::to_string(i) + "] (label \"" + label + "\"): ");
  }
}

}  // namespace

extern "C" int HION_FUZZ_ENTRY(const std::uint8_t* data, std::size_t size) {
  Json document;
  if (!fuzz::CheckJsonText(fuzz::Text(data, size), &document)) return 0;

  const Scenario sentinel = Sentinel();
  Scenario scenario = sentinel;
  std::string error;
  if (!experiments::ParseScenario(document, kDefaultName, kDirectory, &scenario, &error)) {
    HION_FUZZ_CHECK(!error.empty(), "rejected without a message");
    const std::size_t colon = error.find(": ");
    HION_FUZZ_CHECK(colon != std::string::npos && colon > 0, "message names no field: " + error);
    HION_FUZZ_CHECK(Fingerprint(scenario) == Fingerprint(sentinel),
                    "a rejected scenario changed the output:\n" + Fingerprint(scenario));
    return 0;
  }
  CheckScenario(document, scenario);
  // The reader is a function of the document: the same again, bit for bit.
  Scenario again = sentinel;
  HION_FUZZ_CHECK(experiments::ParseScenario(document, kDefaultName, kDirectory, &again, &error),
                  "accepted once, then rejected: " + error);
  HION_FUZZ_CHECK(Fingerprint(again) == Fingerprint(scenario), "a second reading differs");
  return 0;
}
