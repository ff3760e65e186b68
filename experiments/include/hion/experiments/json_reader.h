// Hion — a small strict reader for the scenario format (docs/experiments.md).
//
// Same rules as the trainer's readers (docs/formats.md): every field is read by name, a field
// the reader did not ask for is an error, and the first problem stops the reader with a message
// naming the field by its JSON path:
//
//   controller.hold: expected one of "midpoint", "none"; found "mid"
//
// Problems are thrown as ScenarioError and caught at the public boundary of the loader and the
// runner (hion/experiments/experiment.h), which report them as messages; nothing here escapes a tool.
// Host only.
#ifndef HION_EXPERIMENTS_JSON_READER_H_
#define HION_EXPERIMENTS_JSON_READER_H_

#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace hion::experiments {

/// The first problem found in a scenario: `message` starts with the field's path.
struct ScenarioError {
  std::string message;
};

/// Throws ScenarioError{"PATH: what"}.
[[noreturn]] inline void FailAt(const std::string& path, const std::string& what) {
  throw ScenarioError{(path.empty() ? std::string("(top level)") : path) + ": " + what};
}

/// A short description of a JSON value for messages: `"mid"`, `2.5`, `an array of 3 elements`.
inline std::string DescribeJson(const nlohmann::json& j) {
  if (j.is_object()) return "an object";
  if (j.is_array()) return "an array of " + std::to_string(j.size()) + " elements";
  std::string text = j.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

/// A field name as paths show it: as is, or JSON-quoted when it holds control characters, so
/// that a message stays one line.
inline std::string KeyText(const std::string& name) {
  for (const char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f)
      return nlohmann::json(name).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  return name;
}

/// Path of field `name` in the object at `path`.
inline std::string FieldPath(const std::string& path, const std::string& name) {
  return path.empty() ? KeyText(name) : path + "." + KeyText(name);
}

/// Path of element `index` of the array at `path`.
inline std::string ElementPath(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

/// Reads the fields of one JSON object strictly: Take()/Require() each known field, then
/// Finish() rejects whatever was not asked for, listing the known names.
class ObjectFields {
 public:
  ObjectFields(const nlohmann::json& j, std::string path) : j_(j), path_(std::move(path)) {
    if (!j.is_object()) FailAt(path_, "expected an object; found " + DescribeJson(j));
  }

  const std::string& path() const { return path_; }
  std::string PathOf(const std::string& name) const { return FieldPath(path_, name); }

  /// The field, or null if absent. Marks it as known.
  const nlohmann::json* Take(const std::string& name) {
    known_.push_back(name);
    const auto it = j_.find(name);
    if (it == j_.end()) return nullptr;
    taken_.insert(name);
    return &*it;
  }

  /// The field; a missing one is an error (with `why` appended, if given).
  const nlohmann::json& Require(const std::string& name, const std::string& why = "") {
    const nlohmann::json* v = Take(name);
    if (v == nullptr) FailAt(PathOf(name), "required field is missing" + (why.empty() ? "" : "; " + why));
    return *v;
  }

  /// Marks a field as known without reading it (read elsewhere).
  void Known(const std::string& name) {
    known_.push_back(name);
    if (j_.contains(name)) taken_.insert(name);
  }

  /// Fails on the first field that was not asked for.
  void Finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      if (taken_.count(it.key()) == 0) {
        std::string list;
        for (const std::string& k : known_) list += (list.empty() ? "" : ", ") + k;
        FailAt(PathOf(it.key()), "unknown field (known: " + list + ")");
      }
    }
  }

 private:
  const nlohmann::json& j_;
  std::string path_;
  std::vector<std::string> known_;
  std::set<std::string> taken_;
};

/// A finite number.
inline double ReadNumber(const nlohmann::json& j, const std::string& path) {
  if (!j.is_number()) FailAt(path, "expected a number; found " + DescribeJson(j));
  const double v = j.get<double>();
  if (!std::isfinite(v)) FailAt(path, "expected a finite number; found " + DescribeJson(j));
  return v;
}

/// A finite number > 0.
inline double ReadPositive(const nlohmann::json& j, const std::string& path) {
  const double v = ReadNumber(j, path);
  if (!(v > 0.0)) FailAt(path, "expected a number > 0; found " + DescribeJson(j));
  return v;
}

/// An integer (no fractional part) in [lo, hi].
inline std::int64_t ReadInteger(const nlohmann::json& j, const std::string& path, std::int64_t lo,
                                std::int64_t hi) {
  const double v = ReadNumber(j, path);
  if (v != std::floor(v)) FailAt(path, "expected an integer; found " + DescribeJson(j));
  if (v < static_cast<double>(lo) || v > static_cast<double>(hi))
    FailAt(path, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                     "]; found " + DescribeJson(j));
  return static_cast<std::int64_t>(v);
}

inline bool ReadBool(const nlohmann::json& j, const std::string& path) {
  if (!j.is_boolean()) FailAt(path, "expected true or false; found " + DescribeJson(j));
  return j.get<bool>();
}

inline std::string ReadString(const nlohmann::json& j, const std::string& path) {
  if (!j.is_string()) FailAt(path, "expected a string; found " + DescribeJson(j));
  return j.get<std::string>();
}

/// A string from a fixed set.
inline std::string ReadChoice(const nlohmann::json& j, const std::string& path,
                              const std::vector<std::string>& choices) {
  const std::string v = ReadString(j, path);
  for (const std::string& c : choices)
    if (v == c) return v;
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
  FailAt(path, "expected one of " + list + "; found " + DescribeJson(j));
}

/// An array of exactly `size` finite numbers (`what` explains the size in the message).
inline std::vector<double> ReadNumbers(const nlohmann::json& j, const std::string& path,
                                       std::size_t size, const std::string& what) {
  if (!j.is_array()) FailAt(path, "expected an array of " + what + "; found " + DescribeJson(j));
  if (j.size() != size)
    FailAt(path, "expected " + std::to_string(size) + " numbers (" + what + "); found " +
                     std::to_string(j.size()));
  std::vector<double> out;
  for (std::size_t i = 0; i < j.size(); ++i) out.push_back(ReadNumber(j[i], ElementPath(path, i)));
  return out;
}

}  // namespace hion::experiments

#endif  // HION_EXPERIMENTS_JSON_READER_H_
