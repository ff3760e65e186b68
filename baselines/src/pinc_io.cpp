// Hion baselines — PINC configs and weights files (docs/formats.md, section "PINC").
//
// Strict like the T-mano formats, with the same reader (hion/model/json_reader.h): one format
// string and version, no unknown fields, sizes checked against the named system, the first
// problem reported with its JSON path. Text goes through model::ParseJsonText (duplicate keys,
// overflow, trailing content) and model::FormatJson (deterministic layout).
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "hion/baselines/pinc.h"
#include "hion/model/files.h"
#include "hion/model/formats.h"
#include "hion/model/json_reader.h"
#include "hion/model/json_text.h"
#include "hion/model/systems.h"

namespace hion::baselines {
namespace {

using Json = nlohmann::json;

using model::Describe;
using model::ElementPath;
using model::Fail;
using model::FieldPath;
using model::InvalidDocument;
using model::Join;
using model::ReportErrors;

/// `j`, checked to be an object whose fields are all in `known`.
const Json& Object(const Json& j, const std::string& path, std::vector<std::string> known) {
  model::ObjectReader(j, path, std::move(known)).RejectUnknownFields();
  return j;
}
/// Field `key` of the object `obj` at `path`; a missing one is an error.
const Json& Required(const Json& obj, const std::string& path, const char* key) {
  return model::ObjectReader(obj, path).Required(key);
}

void CheckHeader(const Json& top, const char* format) {
  const std::string f = model::ReadString(Required(top, "", "format"), "format");
  if (f != format) {
    std::string hint;
    if (f == kPincWeightsFormat) hint = " (this is a PINC weights file, not a PINC config)";
    if (f == kPincConfigFormat) hint = " (this is a PINC config, not a PINC weights file)";
    if (f == model::kConfigFormat || f == model::kWeightsFormat)
      hint = " (this is a T-mano file; PINC files are read by hion-train-pinc and LoadPincModel)";
    Fail("format", std::string("expected \"") + format + "\"; found \"" + f + "\"" + hint);
  }
  const long long v = model::ReadInteger(Required(top, "", "version"), "version", 0, 1 << 30);
  if (v != kPincFormatVersion)
    Fail("version", "unsupported version " + std::to_string(v) + " (this build reads version " +
                        std::to_string(kPincFormatVersion) + ")");
}

/// State and control counts of a system name; fails on unknown names.
void SystemSizes(const std::string& name, const std::string& path, int* n, int* m,
                 std::map<std::string, double>* defaults) {
  const bool known = model::DispatchSystem(name, [&](auto system) {
    *n = decltype(system)::kStates;
    *m = decltype(system)::kControls;
    *defaults = model::DefaultConstants(system);
  });
  if (!known)
    Fail(path, "unknown system \"" + name + "\" (known: " + Join(model::SystemNames()) + ")");
}

std::vector<PincInterval> Intervals(const Json& j, const std::string& path, int count,
                                    const std::string& what) {
  model::RequireArray(j, path);
  if (static_cast<int>(j.size()) != count)
    Fail(path, "expected " + std::to_string(count) + " intervals (one per " + what + "); found " +
                   std::to_string(j.size()));
  std::vector<PincInterval> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string p = ElementPath(path, i);
    model::RequireArray(j[i], p);
    if (j[i].size() != 2) Fail(p, "expected [lo, hi]; found " + Describe(j[i]));
    PincInterval r{model::ReadNumber(j[i][0], ElementPath(p, 0)), model::ReadNumber(j[i][1], ElementPath(p, 1))};
    if (!(r.lo < r.hi)) Fail(p, "expected lo < hi; found " + j[i].dump());
    if (!std::isfinite(r.hi - r.lo)) Fail(p, "interval too wide");
    out.push_back(r);
  }
  return out;
}

/// The model part shared by configs and weights files.
struct ModelHeader {
  std::string system;
  std::map<std::string, double> constants;
  double window = 0.5;
  PincDomain domain;
  model::NetworkSpec network;
  int states = 0, controls = 0;
};

ModelHeader ReadModelHeader(const Json& top, const std::string& path) {
  ModelHeader h;
  h.system = model::ReadString(Required(top, path, "system"), FieldPath(path, "system"));
  std::map<std::string, double> defaults;
  SystemSizes(h.system, FieldPath(path, "system"), &h.states, &h.controls, &defaults);
  h.constants = defaults;
  if (const auto it = top.find("constants"); it != top.end()) {
    const std::string p = FieldPath(path, "constants");
    if (!it->is_object()) Fail(p, "expected an object; found " + Describe(*it));
    for (auto c = it->begin(); c != it->end(); ++c) {
      if (!defaults.count(c.key())) {
        std::vector<std::string> names;
        for (const auto& d : defaults) names.push_back(d.first);
        Fail(FieldPath(p, c.key()),
             "unknown constant of " + h.system + " (known: " + Join(names) + ")");
      }
      h.constants[c.key()] = model::ReadNumber(*c, FieldPath(p, c.key()));
    }
  }
  const std::string wp = FieldPath(path, "window");
  h.window = model::ReadInRange(Required(top, path, "window"), wp, kPincMinWindow, kPincMaxWindow,
                               "a number of seconds", "5 windows are the MPC's horizon, 1 ms to 10^4 s");
  const std::string dp = FieldPath(path, "domain");
  const Json& d = Object(Required(top, path, "domain"), dp, {"state", "control"});
  h.domain.state = Intervals(Required(d, dp, "state"), FieldPath(dp, "state"), h.states,
                             "state of " + h.system);
  h.domain.control = Intervals(Required(d, dp, "control"), FieldPath(dp, "control"), h.controls,
                               "control of " + h.system);
  const std::string np = FieldPath(path, "network");
  const Json& n = Object(Required(top, path, "network"), np, {"width", "depth", "blocks"});
  h.network.width = static_cast<int>(model::ReadInteger(Required(n, np, "width"), FieldPath(np, "width"),
                                             model::kMinWidth, model::kMaxWidth));
  h.network.depth = static_cast<int>(model::ReadInteger(Required(n, np, "depth"), FieldPath(np, "depth"),
                                             model::kMinDepth, model::kMaxDepth));
  h.network.blocks = static_cast<int>(model::ReadInteger(Required(n, np, "blocks"), FieldPath(np, "blocks"),
                                              model::kMinBlocks, model::kMaxBlocks));
  const std::int64_t w = h.network.width, e = w / 2, in = 1 + h.states + h.controls;
  const std::int64_t count = (in * w + w) + h.network.blocks * h.network.depth * (w * w + w) +
                             (w * e + e) + (e * h.states + h.states);
  if (count > model::kMaxNetworkParams)
    Fail(np, "gives " + std::to_string(count) + " parameters; at most " +
                 std::to_string(model::kMaxNetworkParams) + " are supported");
  return h;
}

Json HeaderToJson(const std::string& system, const std::map<std::string, double>& constants,
                  double window, const PincDomain& domain, const model::NetworkSpec& network) {
  Json j = Json::object();
  j["system"] = system;
  j["constants"] = Json::object();
  for (const auto& c : constants) j["constants"][c.first] = c.second;
  j["window"] = window;
  auto intervals = [](const std::vector<PincInterval>& v) {
    Json a = Json::array();
    for (const auto& r : v) a.push_back(Json::array({r.lo, r.hi}));
    return a;
  };
  j["domain"] = {{"state", intervals(domain.state)}, {"control", intervals(domain.control)}};
  j["network"] = {{"width", network.width}, {"depth", network.depth}, {"blocks", network.blocks}};
  return j;
}

PincTrainingConfig ReadConfig(const Json& top, const std::string& path) {
  // Format first: given another kind of file, "wrong format" says more than "unknown field".
  if (path.empty() && top.is_object()) CheckHeader(top, kPincConfigFormat);
  std::vector<std::string> fields = {"system", "constants", "window", "domain", "network",
                                     "schedule", "seed", "threads"};
  // A weights file's provenance.config is the config without format and version (docs/formats.md):
  // there they would be read unchecked and not written back.
  if (path.empty()) fields.insert(fields.begin(), {"format", "version"});
  Object(top, path, std::move(fields));
  const ModelHeader h = ReadModelHeader(top, path);
  PincTrainingConfig c;
  c.system = h.system;
  c.constants = h.constants;
  c.window = h.window;
  c.domain = h.domain;
  c.network = h.network;
  const std::string sp = FieldPath(path, "schedule");
  const Json& s = model::RequireArray(Required(top, path, "schedule"), sp);
  if (s.empty()) Fail(sp, "expected at least one stage; found none");
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::string p = ElementPath(sp, i);
    const Json& st = Object(s[i], p, {"solver", "rounds", "iterations", "points"});
    model::StageSpec stage;
    stage.solver = model::ReadSolver(Required(st, p, "solver"), FieldPath(p, "solver"));
    stage.rounds = static_cast<int>(
        model::ReadInteger(Required(st, p, "rounds"), FieldPath(p, "rounds"), 1, model::kMaxRounds));
    stage.iterations = static_cast<int>(model::ReadInteger(Required(st, p, "iterations"),
                                                FieldPath(p, "iterations"), 1, model::kMaxIterations));
    stage.points = static_cast<int>(
        model::ReadInteger(Required(st, p, "points"), FieldPath(p, "points"), 1, model::kMaxPoints));
    c.schedule.push_back(stage);
  }
  model::CheckScheduleLength(c.schedule, sp);
  c.seed = static_cast<std::uint64_t>(model::ReadInteger(Required(top, path, "seed"), FieldPath(path, "seed"),
                                              0, std::numeric_limits<long long>::max()));
  if (const auto it = top.find("threads"); it != top.end())
    c.threads = static_cast<int>(model::ReadInteger(*it, FieldPath(path, "threads"), 1, model::kMaxThreads));
  return c;
}

Json ConfigToJson(const PincTrainingConfig& c, bool top_level) {
  Json j = HeaderToJson(c.system, c.constants, c.window, c.domain, c.network);
  if (top_level) {
    j["format"] = kPincConfigFormat;
    j["version"] = kPincFormatVersion;
  }
  j["schedule"] = Json::array();
  for (const auto& s : c.schedule)
    j["schedule"].push_back({{"solver", model::SolverName(s.solver)},
                             {"rounds", s.rounds},
                             {"iterations", s.iterations},
                             {"points", s.points}});
  j["seed"] = c.seed;
  j["threads"] = c.threads;
  return j;
}

std::vector<double> Numbers(const Json& j, const std::string& path, int count) {
  model::RequireArray(j, path);
  if (count >= 0 && static_cast<int>(j.size()) != count)
    Fail(path, "expected " + std::to_string(count) + " numbers; found " + std::to_string(j.size()));
  std::vector<double> v;
  v.reserve(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) v.push_back(model::ReadNumber(j[i], ElementPath(path, i)));
  return v;
}

PincWeightsFile ReadWeights(const Json& top) {
  if (top.is_object()) CheckHeader(top, kPincWeightsFormat);  // format first, as above
  Object(top, "", {"format", "version", "system", "constants", "window", "domain", "network",
                   "params", "provenance"});
  const ModelHeader h = ReadModelHeader(top, "");
  PincWeightsFile w;
  w.model.system = h.system;
  w.model.constants = h.constants;
  w.model.window = h.window;
  w.model.domain = h.domain;
  w.model.network = h.network;
  const std::int64_t wd = h.network.width, e = wd / 2, in = 1 + h.states + h.controls;
  const int count = static_cast<int>((in * wd + wd) +
                                     h.network.blocks * h.network.depth * (wd * wd + wd) +
                                     (wd * e + e) + (e * h.states + h.states));
  const Json& params = Required(top, "", "params");
  model::RequireArray(params, "params");
  if (static_cast<int>(params.size()) != count)
    Fail("params", "expected " + std::to_string(count) + " numbers for width " +
                       std::to_string(h.network.width) + ", depth " +
                       std::to_string(h.network.depth) + ", blocks " +
                       std::to_string(h.network.blocks) + "; found " + std::to_string(params.size()));
  w.model.params = Numbers(params, "params", count);

  const Json& pv = Object(Required(top, "", "provenance"), "provenance",
                          {"config", "iterations", "residual_rms", "held_out"});
  w.provenance.config = ReadConfig(Required(pv, "provenance", "config"), "provenance.config");
  const Json expected = HeaderToJson(h.system, h.constants, h.window, h.domain, h.network);
  const Json recorded = HeaderToJson(w.provenance.config.system, w.provenance.config.constants,
                                     w.provenance.config.window, w.provenance.config.domain,
                                     w.provenance.config.network);
  for (auto it = expected.begin(); it != expected.end(); ++it)
    if (recorded[it.key()] != *it)
      Fail("provenance.config." + it.key(), "is " + recorded[it.key()].dump() + " but " + it.key() +
                                                " is " + it->dump() +
                                                "; a weights file must record the config of the "
                                                "run that trained it");
  // PincProvenance::iterations is an int (as the T-mano provenance's): a larger count would wrap.
  w.provenance.iterations = static_cast<int>(
      model::ReadInteger(Required(pv, "provenance", "iterations"), "provenance.iterations", 0,
                         std::numeric_limits<int>::max()));
  w.provenance.residual_rms = model::ReadNumber(Required(pv, "provenance", "residual_rms"), "provenance.residual_rms");
  const std::string hp = "provenance.held_out";
  const Json& ho = Object(Required(pv, "provenance", "held_out"), hp,
                          {"samples", "seed", "windows", "window_rms", "window_max", "rollout_rms",
                           "rollout_max"});
  PincAccuracy& a = w.provenance.held_out;
  a.samples = static_cast<int>(model::ReadInteger(Required(ho, hp, "samples"), hp + ".samples", 0, model::kMaxPoints));
  a.seed = static_cast<std::uint64_t>(model::ReadInteger(Required(ho, hp, "seed"), hp + ".seed", 0,
                                              std::numeric_limits<long long>::max()));
  a.windows = static_cast<int>(model::ReadInteger(Required(ho, hp, "windows"), hp + ".windows", 1, 1000));
  a.window_rms = Numbers(Required(ho, hp, "window_rms"), hp + ".window_rms", h.states);
  a.window_max = Numbers(Required(ho, hp, "window_max"), hp + ".window_max", h.states);
  a.rollout_rms = Numbers(Required(ho, hp, "rollout_rms"), hp + ".rollout_rms", h.states);
  a.rollout_max = Numbers(Required(ho, hp, "rollout_max"), hp + ".rollout_max", h.states);
  return w;
}

Json WeightsToJson(const PincWeightsFile& w) {
  const PincModel& m = w.model;
  Json j = HeaderToJson(m.system, m.constants, m.window, m.domain, m.network);
  j["format"] = kPincWeightsFormat;
  j["version"] = kPincFormatVersion;
  j["params"] = m.params;
  const PincAccuracy& a = w.provenance.held_out;
  j["provenance"] = {{"config", ConfigToJson(w.provenance.config, false)},
                     {"iterations", w.provenance.iterations},
                     {"residual_rms", w.provenance.residual_rms},
                     {"held_out",
                      {{"samples", a.samples},
                       {"seed", a.seed},
                       {"windows", a.windows},
                       {"window_rms", a.window_rms},
                       {"window_max", a.window_max},
                       {"rollout_rms", a.rollout_rms},
                       {"rollout_max", a.rollout_max}}}};
  return j;
}

}  // namespace

bool ParsePincTrainingConfig(const std::string& text, PincTrainingConfig* config,
                             std::string* error) {
  Json j;
  if (!model::ParseJsonText(text, &j, error)) return false;
  PincTrainingConfig c;
  if (!ReportErrors(error, [&] { c = ReadConfig(j, ""); })) return false;
  *config = std::move(c);
  return true;
}

bool LoadPincTrainingConfig(const std::string& path, PincTrainingConfig* config,
                            std::string* error) {
  std::string text, why;
  if (!model::ReadFile(path, &text, error, model::kMaxConfigBytes, "a PINC training config"))
    return false;
  if (!ParsePincTrainingConfig(text, config, &why)) {
    if (error) *error = path + ": " + why;
    return false;
  }
  return true;
}

bool LoadPincWeightsFile(const std::string& path, PincWeightsFile* weights, std::string* error) {
  std::string text, why;
  if (!model::ReadFile(path, &text, error, model::kMaxWeightsBytes, "a PINC weights file"))
    return false;
  Json j;
  PincWeightsFile w;
  if (!model::ParseJsonText(text, &j, &why) || !ReportErrors(&why, [&] { w = ReadWeights(j); })) {
    if (error) *error = path + ": " + why;
    return false;
  }
  *weights = std::move(w);
  return true;
}

bool LoadPincModel(const std::string& path, PincModel* model, std::string* error) {
  PincWeightsFile w;
  if (!LoadPincWeightsFile(path, &w, error)) return false;
  *model = std::move(w.model);
  return true;
}

bool PincTrainingConfigToText(const PincTrainingConfig& config, std::string* text,
                              std::string* error) {
  return ReportErrors(error, [&] {
    std::string why;
    if (!model::FormatJson(ConfigToJson(config, true), text, &why)) throw InvalidDocument{"", why};
  });
}

bool PincWeightsFileToText(const PincWeightsFile& weights, std::string* text, std::string* error) {
  return ReportErrors(error, [&] {
    const Json j = WeightsToJson(weights);
    ReadWeights(j);  // never write what the reader would reject (NaN, wrong counts, ...)
    std::string why;
    if (!model::FormatJson(j, text, &why)) throw InvalidDocument{"", why};
  });
}

bool SavePincWeightsFile(const std::string& path, const PincWeightsFile& weights,
                         std::string* error) {
  std::string text, why;
  if (!PincWeightsFileToText(weights, &text, &why)) {
    if (error) *error = path + ": not saved: " + why;
    return false;
  }
  return model::WriteFileAtomically(path, text, error);
}

}  // namespace hion::baselines
