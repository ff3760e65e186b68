// Hion model — the strict reader of every Hion file format (hion/model/json_reader.h).
#include "hion/model/json_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hion::model {

using Json = nlohmann::json;

std::string Where(const std::string& path) { return path.empty() ? "(top level)" : path; }

void Fail(const std::string& path, const std::string& problem) {
  throw InvalidDocument{path, Where(path) + ": " + problem};
}

std::string KeyText(const std::string& name) {
  const bool plain = std::none_of(name.begin(), name.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u < 0x20 || u == 0x7f;
  });
  return plain ? name : Json(name).dump(-1, ' ', false, Json::error_handler_t::replace);
}

std::string FieldPath(const std::string& path, const std::string& name) {
  return path.empty() ? KeyText(name) : path + "." + KeyText(name);
}

std::string ElementPath(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

std::string Count(std::size_t count, const std::string& noun) {
  return std::to_string(count) + " " + noun + (count == 1 ? "" : "s");
}

std::string NumberText(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return Json(value).dump();
}

std::string Describe(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::object:
      return "an object";
    case Json::value_t::array:
      return "an array of " + Count(j.size(), "element");
    case Json::value_t::string: {
      const std::string& s = j.get_ref<const std::string&>();
      if (s.size() > 60) return "a string of " + std::to_string(s.size()) + " bytes";
      return Json(s).dump(-1, ' ', false, Json::error_handler_t::replace);
    }
    case Json::value_t::number_float:
      return NumberText(j.get<double>());
    default:
      return j.dump();  // booleans and integers
  }
}

void SetError(std::string* error, std::string message) {
  if (error != nullptr) *error = std::move(message);
}

// ---------------------------------------------------------------------------------------------
// Objects

ObjectReader::ObjectReader(const Json& j, std::string path, std::vector<std::string> known)
    : object_(RequireObject(j, path)), path_(std::move(path)), known_(std::move(known)) {}

const Json* ObjectReader::Find(const std::string& name) const {
  Allow(name);
  const auto it = object_.find(name);
  return it == object_.end() ? nullptr : &*it;
}

const Json& ObjectReader::Required(const std::string& name, const std::string& why) const {
  const Json* value = Find(name);
  if (value == nullptr) {
    Fail(PathOf(name), "required field is missing" + (why.empty() ? "" : "; " + why));
  }
  return *value;
}

void ObjectReader::Allow(const std::string& name) const {
  if (std::find(known_.begin(), known_.end(), name) == known_.end()) known_.push_back(name);
}

void ObjectReader::RejectUnknownFields() const {
  for (auto it = object_.begin(); it != object_.end(); ++it) {
    if (std::find(known_.begin(), known_.end(), it.key()) == known_.end()) {
      Fail(PathOf(it.key()), "unknown field (known: " + Join(known_) + ")");
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Typed readers

const Json& RequireObject(const Json& j, const std::string& path) {
  if (!j.is_object()) Fail(path, "expected an object; found " + Describe(j));
  return j;
}

const Json& RequireArray(const Json& j, const std::string& path) {
  if (!j.is_array()) Fail(path, "expected an array; found " + Describe(j));
  return j;
}

void RequireSize(const Json& array, const std::string& path, std::size_t expected,
                 const std::string& what) {
  if (array.size() != expected) {
    Fail(path, "expected " + what + "; found " + std::to_string(array.size()));
  }
}

double ReadNumber(const Json& j, const std::string& path) {
  if (!j.is_number()) Fail(path, "expected a number; found " + Describe(j));
  const double value = j.get<double>();
  if (!std::isfinite(value)) Fail(path, "expected a finite number; found " + Describe(j));
  return value;
}

double ReadNonNegative(const Json& j, const std::string& path) {
  const double value = ReadNumber(j, path);
  if (value < 0) Fail(path, "expected a number >= 0; found " + Describe(j));
  return value;
}

double ReadPositive(const Json& j, const std::string& path) {
  const double value = ReadNumber(j, path);
  if (!(value > 0)) Fail(path, "expected a number > 0; found " + Describe(j));
  return value;
}

double ReadInRange(const Json& j, const std::string& path, double min, double max,
                   const std::string& unit, const std::string& why) {
  const double value = ReadNumber(j, path);
  const auto bound = [](double b) {  // as people write bounds: 0.001, 10000, 2e+06
    char text[32];
    std::snprintf(text, sizeof text, "%g", b);
    return std::string(text);
  };
  if (!(value >= min && value <= max))
    Fail(path, "expected " + unit + " in [" + bound(min) + ", " + bound(max) + "]" +
                   (why.empty() ? std::string() : " (" + why + ")") + "; found " + Describe(j));
  return value;
}

// Doubles represent every integer up to 2^53 exactly; beyond it "integral" means little.
constexpr double kMaxExactInteger = 9007199254740992.0;

std::int64_t ReadInteger(const Json& j, const std::string& path, std::int64_t min, std::int64_t max,
                         const std::string& what) {
  const std::string range = what + " in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (!j.is_number()) Fail(path, "expected " + range + "; found " + Describe(j));
  bool in_range = false;
  std::int64_t value = 0;
  if (j.is_number_unsigned()) {
    const std::uint64_t u = j.get<std::uint64_t>();
    in_range = u <= static_cast<std::uint64_t>(max) && static_cast<std::int64_t>(u) >= min;
    value = static_cast<std::int64_t>(u);
  } else if (j.is_number_integer()) {
    value = j.get<std::int64_t>();
    in_range = value >= min && value <= max;
  } else {
    const double d = j.get<double>();
    if (!std::isfinite(d) || std::floor(d) != d) {
      Fail(path, "expected " + what + "; found " + Describe(j));
    }
    in_range = std::fabs(d) <= kMaxExactInteger && d >= static_cast<double>(min) &&
               d <= static_cast<double>(max);
    if (in_range) value = static_cast<std::int64_t>(d);
  }
  if (!in_range) Fail(path, "expected " + range + "; found " + Describe(j));
  return value;
}

int ReadInt(const Json& j, const std::string& path, int min, int max, const std::string& what) {
  return static_cast<int>(ReadInteger(j, path, min, max, what));
}

std::uint64_t ReadUnsigned64(const Json& j, const std::string& path) {
  const std::string expected = "expected an integer in [0, 2^64 - 1]; found ";
  if (j.is_number_unsigned()) return j.get<std::uint64_t>();
  if (j.is_number_integer()) {
    const std::int64_t value = j.get<std::int64_t>();
    if (value < 0) Fail(path, expected + Describe(j));
    return static_cast<std::uint64_t>(value);
  }
  if (j.is_number_float()) {
    const double d = j.get<double>();
    if (std::isfinite(d) && std::floor(d) == d && d >= 0 && d <= kMaxExactInteger) {
      return static_cast<std::uint64_t>(d);
    }
  }
  Fail(path,
       expected + Describe(j) +
           (j.is_number_float() ? " (write large integers without a fraction or exponent)" : ""));
}

bool ReadBool(const Json& j, const std::string& path) {
  if (!j.is_boolean()) Fail(path, "expected true or false; found " + Describe(j));
  return j.get<bool>();
}

std::string ReadString(const Json& j, const std::string& path) {
  if (!j.is_string()) Fail(path, "expected a string; found " + Describe(j));
  return j.get<std::string>();
}

std::string ReadChoice(const Json& j, const std::string& path,
                       const std::vector<std::string>& choices) {
  const std::string value = ReadString(j, path);
  if (std::find(choices.begin(), choices.end(), value) != choices.end()) return value;
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
  Fail(path, "expected one of " + list + "; found " + Describe(j));
}

std::vector<double> ReadNumbers(const Json& j, const std::string& path, std::size_t size,
                                const std::string& why) {
  const std::string what = Count(size, "number") + " (" + why + ")";
  if (!j.is_array()) Fail(path, "expected an array of " + what + "; found " + Describe(j));
  RequireSize(j, path, size, what);
  std::vector<double> out;
  out.reserve(size);
  for (std::size_t i = 0; i < size; ++i) out.push_back(ReadNumber(j[i], ElementPath(path, i)));
  return out;
}

}  // namespace hion::model
