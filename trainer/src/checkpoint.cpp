// Hion trainer — checkpoint files. See checkpoint.h.
#include "hion/train/checkpoint.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>

#include <nlohmann/json.hpp>

#include "hion/model/files.h"
#include "hion/model/formats.h"

namespace hion::train {

bool SaveCheckpoint(const std::string& path, const Checkpoint& c, std::string* error) {
  for (std::size_t i = 0; i < c.state.params.size(); ++i) {
    if (!std::isfinite(c.state.params[i])) {  // JSON would write null; never a checkpoint of it
      *error = path + ": not saved: params[" + std::to_string(i) + "] is not finite";
      return false;
    }
  }
  nlohmann::json j;
  j["format"] = kCheckpointFormat;
  j["version"] = model::kFormatVersion;
  j["config"] = model::TrainingConfigToJson(c.config);
  j["parent"] = c.parent;
  j["state"] = {{"stage", c.state.stage},
                {"round", c.state.round},
                {"trust_region_radius", c.state.trust_region_radius},
                {"iterations", c.state.iterations},
                {"seconds", c.state.seconds}};
  j["params"] = c.state.params;
  std::string text;
  if (!model::FormatJson(j, &text, error)) return false;
  return model::WriteFileAtomically(path, text, error);
}

bool LoadCheckpoint(const std::string& path, Checkpoint* out, std::string* error) {
  std::string text;
  if (!model::ReadFile(path, &text, error, model::kMaxWeightsBytes, "a checkpoint")) return false;
  nlohmann::json j;
  if (!model::ParseJsonText(text, &j, error)) {
    *error = path + ": " + *error;
    return false;
  }
  auto fail = [&](const std::string& what) {
    *error = path + ": " + what;
    return false;
  };
  if (!j.is_object()) return fail("not a JSON object");
  if (!j.contains("format") || j["format"] != kCheckpointFormat)
    return fail("format: expected \"hion-checkpoint\"; found " +
                (j.contains("format") ? j["format"].dump() : std::string("no format field")));
  if (!j.contains("version") || j["version"] != model::kFormatVersion)
    return fail("version: unsupported (this build reads version " + std::to_string(model::kFormatVersion) + ")");
  // Nothing but the fields this build writes: a field it does not know is a checkpoint of
  // another format, not one to resume bit for bit.
  const auto unknown = [](const nlohmann::json& object, std::initializer_list<const char*> known) {
    for (auto it = object.begin(); it != object.end(); ++it)
      if (std::none_of(known.begin(), known.end(), [&](const char* k) { return it.key() == k; }))
        return it.key();
    return std::string();
  };
  if (const std::string key = unknown(j, {"format", "version", "config", "parent", "state", "params"});
      !key.empty())
    return fail(key + ": unknown field (known: format, version, config, parent, state, params)");
  Checkpoint c;
  if (!j.contains("config") || !model::ParseTrainingConfig(j["config"], &c.config, error))
    return fail("config: " + (j.contains("config") ? *error : std::string("missing")));
  if (!j.contains("parent") || !j["parent"].is_string()) return fail("parent: expected a string");
  c.parent = j["parent"].get<std::string>();
  if (!j.contains("state") || !j["state"].is_object()) return fail("state: expected an object");
  const auto& s = j["state"];
  if (const std::string key = unknown(s, {"stage", "round", "trust_region_radius", "iterations", "seconds"});
      !key.empty())
    return fail("state." + key + ": unknown field (known: stage, round, trust_region_radius, "
                "iterations, seconds)");
  for (const char* key : {"stage", "round", "iterations"})
    if (!s.contains(key) || !s[key].is_number_integer() || s[key].get<long long>() < 0 ||
        s[key].get<long long>() > std::numeric_limits<int>::max())
      return fail(std::string("state.") + key + ": expected an integer in [0, 2^31 - 1]");
  for (const char* key : {"trust_region_radius", "seconds"})
    if (!s.contains(key) || !s[key].is_number() || !std::isfinite(s[key].get<double>()))
      return fail(std::string("state.") + key + ": expected a finite number");
  if (!(s["trust_region_radius"].get<double>() > 0))
    return fail("state.trust_region_radius: expected a number > 0");
  c.state.stage = s["stage"].get<int>();
  c.state.round = s["round"].get<int>();
  c.state.iterations = s["iterations"].get<int>();
  c.state.trust_region_radius = s["trust_region_radius"].get<double>();
  c.state.seconds = s["seconds"].get<double>();
  if (c.state.stage > static_cast<int>(c.config.schedule.size()))
    return fail("state.stage: beyond the schedule");
  const int rounds = c.state.stage < static_cast<int>(c.config.schedule.size())
                         ? c.config.schedule[c.state.stage].rounds
                         : 1;  // after the last stage only round 0
  if (c.state.round >= rounds)
    return fail("state.round: expected a round in [0, " + std::to_string(rounds - 1) +
                "] of stage " + std::to_string(c.state.stage) + "; found " +
                std::to_string(c.state.round));
  // The iterations counted so far cannot exceed what the schedule runs before this stage and
  // round (each round runs at most its stage's iterations), so that the count after the rest of
  // the schedule stays within the schedule's total, which the config reader bounds by 2^31 - 1:
  // the weights' provenance can always record it.
  long long before = 0;
  for (int stage = 0; stage < c.state.stage; ++stage)
    before += static_cast<long long>(c.config.schedule[stage].rounds) * c.config.schedule[stage].iterations;
  if (c.state.stage < static_cast<int>(c.config.schedule.size()))
    before += static_cast<long long>(c.state.round) * c.config.schedule[c.state.stage].iterations;
  if (c.state.iterations > before)
    return fail("state.iterations: " + std::to_string(c.state.iterations) + " is more than the " +
                std::to_string(before) + " the schedule runs before stage " +
                std::to_string(c.state.stage) + ", round " + std::to_string(c.state.round));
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
