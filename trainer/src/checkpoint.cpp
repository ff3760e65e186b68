// Hion trainer — checkpoint files. See checkpoint.h.
#include "hion/train/checkpoint.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "hion/train/json_io.h"

namespace hion::train {

bool SaveCheckpoint(const std::string& path, const Checkpoint& c, std::string* error) {
  nlohmann::json j;
  j["format"] = kCheckpointFormat;
  j["version"] = kFormatVersion;
  j["config"] = TrainingConfigToJson(c.config);
  j["parent"] = c.parent;
  j["state"] = {{"stage", c.state.stage},
                {"round", c.state.round},
                {"trust_region_radius", c.state.trust_region_radius},
                {"iterations", c.state.iterations},
                {"seconds", c.state.seconds}};
  j["params"] = c.state.params;
  std::string text;
  if (!FormatJson(j, &text, error)) return false;
  return WriteFileAtomically(path, text, error);
}

bool LoadCheckpoint(const std::string& path, Checkpoint* out, std::string* error) {
  std::string text;
  {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) {
      *error = path + ": cannot open";
      return false;
    }
    char buffer[1 << 16];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, f)) > 0;) text.append(buffer, n);
    std::fclose(f);
  }
  nlohmann::json j;
  if (!ParseJsonText(text, &j, error)) {
    *error = path + ": " + *error;
    return false;
  }
  auto fail = [&](const std::string& what) {
    *error = path + ": " + what;
    return false;
  };
  if (!j.is_object()) return fail("not a JSON object");
  if (!j.contains("format") || j["format"] != kCheckpointFormat)
    return fail("format: expected \"hion-checkpoint\"");
  if (!j.contains("version") || j["version"] != kFormatVersion)
    return fail("version: unsupported (this build reads version " + std::to_string(kFormatVersion) + ")");
  Checkpoint c;
  if (!j.contains("config") || !ParseTrainingConfig(j["config"], &c.config, error))
    return fail("config: " + (j.contains("config") ? *error : std::string("missing")));
  if (!j.contains("parent") || !j["parent"].is_string()) return fail("parent: expected a string");
  c.parent = j["parent"].get<std::string>();
  if (!j.contains("state") || !j["state"].is_object()) return fail("state: expected an object");
  const auto& s = j["state"];
  for (const char* key : {"stage", "round", "iterations"})
    if (!s.contains(key) || !s[key].is_number_integer() || s[key].get<long long>() < 0)
      return fail(std::string("state.") + key + ": expected a non-negative integer");
  for (const char* key : {"trust_region_radius", "seconds"})
    if (!s.contains(key) || !s[key].is_number() || !std::isfinite(s[key].get<double>()))
      return fail(std::string("state.") + key + ": expected a finite number");
  c.state.stage = s["stage"].get<int>();
  c.state.round = s["round"].get<int>();
  c.state.iterations = s["iterations"].get<int>();
  c.state.trust_region_radius = s["trust_region_radius"].get<double>();
  c.state.seconds = s["seconds"].get<double>();
  if (c.state.stage > static_cast<int>(c.config.schedule.size()))
    return fail("state.stage: beyond the schedule");
  int state_params = 0, costate_params = 0;
  if (!CountParams(c.config.problem, c.config.state_network, c.config.costate_network,
                   &state_params, &costate_params, error))
    return fail(*error);
  if (!j.contains("params") || !j["params"].is_array() ||
      j["params"].size() != static_cast<std::size_t>(state_params + costate_params))
    return fail("params: expected " + std::to_string(state_params + costate_params) + " numbers");
  c.state.params.reserve(j["params"].size());
  for (const auto& v : j["params"]) {
    if (!v.is_number() || !std::isfinite(v.get<double>())) return fail("params: non-finite or non-numeric entry");
    c.state.params.push_back(v.get<double>());
  }
  *out = std::move(c);
  return true;
}

}  // namespace hion::train
