// Hion model — the strict reader every Hion file format is read with: training configs and
// weights files (formats.h), PINC configs and weights (hion/baselines/pinc.h) and scenarios
// (hion/experiments/scenario.h). docs/formats.md gives the rules:
//
// every field is read by name, a field the reader did not ask for is an error (a typo must not
// silently fall back to a default), and the first problem stops the reader with a message that
// names the field by its JSON path:
//
//   problem.cost.state_weight: expected 2 numbers (one per state of van_der_pol); found 3
//
// A reader is a plain sequence of "read a field, check it": problems are thrown as
// InvalidDocument and turned into a message at the format's public boundary by ReportErrors(),
// so none escapes a library. Host only.
#ifndef HION_MODEL_JSON_READER_H_
#define HION_MODEL_JSON_READER_H_

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace hion::model {

// ---------------------------------------------------------------------------------------------
// Errors and paths

/// The first problem found in a document. Not a std::exception, so that a reader's
/// `catch (const std::exception&)` never mistakes it for an internal error.
struct InvalidDocument {
  std::string path;     ///< the field's JSON path ("" for the document itself)
  std::string message;  ///< "PATH: problem", as reported
};

/// `path` as messages show it: "(top level)" for the document itself.
std::string Where(const std::string& path);

/// Throws InvalidDocument{path, "PATH: problem"}.
[[noreturn]] void Fail(const std::string& path, const std::string& problem);

/// A field name as paths show it: as is, or JSON-quoted when it holds control characters (a
/// newline in a key must not split a message, nor start a line of its own).
std::string KeyText(const std::string& name);

/// Path of field `name` in the object at `path`: "problem.cost".
std::string FieldPath(const std::string& path, const std::string& name);

/// Path of element `index` of the array at `path`: "schedule[2]".
std::string ElementPath(const std::string& path, std::size_t index);

// ---------------------------------------------------------------------------------------------
// Message text

/// "a, b, c".
std::string Join(const std::vector<std::string>& items);

/// "1 number", "2 numbers".
std::string Count(std::size_t count, const std::string& noun);

/// A double as the writer spells it (text that reads back to the same bits), or NaN/inf/-inf.
std::string NumberText(double value);

/// How a value appears in messages: scalars by value (strings over 60 bytes by their length),
/// containers by kind: `"mid"`, `2.5`, `null`, `an array of 3 elements`, `an object`.
std::string Describe(const nlohmann::json& j);

/// `*error = message` unless `error` is null.
void SetError(std::string* error, std::string message);

/// Runs a reader (or writer) and reports how it ended: true, or false with the InvalidDocument's
/// message in `error` (which may be null). Any other exception, std::bad_alloc included,
/// becomes "internal error: WHAT"; nothing escapes.
template <class Body>
bool ReportErrors(std::string* error, Body&& body) {
  try {
    std::forward<Body>(body)();
    return true;
  } catch (const InvalidDocument& e) {
    SetError(error, e.message);
  } catch (const std::exception& e) {
    SetError(error, std::string("internal error: ") + e.what());
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// Objects

/// The fields of one JSON object and the names it may contain: those given to the constructor
/// and every name asked for since. RejectUnknownFields() then fails on any other field (a
/// misspelt optional field would otherwise be ignored and its default used without a word).
/// Fails at construction if `j` is not an object.
class ObjectReader {
 public:
  ObjectReader(const nlohmann::json& j, std::string path, std::vector<std::string> known = {});

  const std::string& path() const { return path_; }
  std::string PathOf(const std::string& name) const { return FieldPath(path_, name); }

  /// The field, or null if absent.
  const nlohmann::json* Find(const std::string& name) const;

  /// The field; a missing one fails with "required field is missing" (and "; WHY" if given).
  const nlohmann::json& Required(const std::string& name, const std::string& why = "") const;

  /// Accepts field `name` without reading it (another reader reads it).
  void Allow(const std::string& name) const;

  /// Fails on the first field whose name was neither given nor asked for, listing the known.
  void RejectUnknownFields() const;

 private:
  const nlohmann::json& object_;
  std::string path_;
  mutable std::vector<std::string> known_;  // grows as fields are asked for; the message lists it
};

// ---------------------------------------------------------------------------------------------
// Typed readers. Each checks the JSON type and the range, then converts; none throws anything
// but InvalidDocument (and std::bad_alloc).

/// `j` itself, if it is an object.
const nlohmann::json& RequireObject(const nlohmann::json& j, const std::string& path);

/// `j` itself, if it is an array.
const nlohmann::json& RequireArray(const nlohmann::json& j, const std::string& path);

/// Fails with "expected WHAT; found SIZE" unless `array` has `expected` elements.
void RequireSize(const nlohmann::json& array, const std::string& path, std::size_t expected,
                 const std::string& what);

/// A finite number. (Text never holds NaN or infinities, but a document built in memory can.)
double ReadNumber(const nlohmann::json& j, const std::string& path);

/// A finite number >= 0.
double ReadNonNegative(const nlohmann::json& j, const std::string& path);

/// A finite number > 0.
double ReadPositive(const nlohmann::json& j, const std::string& path);

/// A finite number in [min, max]; `why` (may be empty) says where the bounds come from, e.g.
/// "expected a number of seconds in [0.001, 10000] (WHY); found 1e-300".
double ReadInRange(const nlohmann::json& j, const std::string& path, double min, double max,
                   const std::string& unit, const std::string& why);

/// An integer in [min, max]; `what` names it in messages ("a state index of van_der_pol").
/// JSON does not distinguish 20 from 20.0, so integral floats up to 2^53 are accepted; 20.5 is
/// not.
std::int64_t ReadInteger(const nlohmann::json& j, const std::string& path, std::int64_t min,
                         std::int64_t max, const std::string& what = "an integer");

/// ReadInteger() into an int.
int ReadInt(const nlohmann::json& j, const std::string& path, int min, int max,
            const std::string& what = "an integer");

/// Any unsigned 64-bit integer, as seeds are.
std::uint64_t ReadUnsigned64(const nlohmann::json& j, const std::string& path);

/// true or false.
bool ReadBool(const nlohmann::json& j, const std::string& path);

/// A string.
std::string ReadString(const nlohmann::json& j, const std::string& path);

/// A string from a fixed set: "expected one of "a", "b"; found "c"".
std::string ReadChoice(const nlohmann::json& j, const std::string& path,
                       const std::vector<std::string>& choices);

/// An array of exactly `size` finite numbers; `why` explains the size in messages:
/// "expected 2 numbers (one per state of van_der_pol); found 3".
std::vector<double> ReadNumbers(const nlohmann::json& j, const std::string& path,
                                std::size_t size, const std::string& why);

}  // namespace hion::model

#endif  // HION_MODEL_JSON_READER_H_
