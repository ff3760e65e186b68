// Hion fuzzing — what the fuzz targets share (fuzz/README.md).
//
// Each target is one LLVMFuzzerTestOneInput. Built with -fsanitize=fuzzer it is a libFuzzer
// binary; built with the regular compiler and HION_FUZZ_ENTRY renamed (fuzz/CMakeLists.txt) it is
// one entry of `fuzz_regressions`, which replays the seed corpus and every saved crash input as a
// CTest test. The targets do not only wait for crashes: they check invariants of the readers
// (a file that is accepted re-serialises and reads back to the same value, bit for bit; every
// field the input gave is in the re-serialised document with the same value; a rejected input
// has a message and leaves the output untouched) and HION_FUZZ_CHECK aborts when one fails, so
// libFuzzer saves the input like any crash.
#ifndef HION_FUZZ_FUZZ_COMMON_H_
#define HION_FUZZ_FUZZ_COMMON_H_

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hion/model/formats.h"
#include "hion/model/spec.h"
#include "hion/model/systems.h"

// The entry point's name: LLVMFuzzerTestOneInput for libFuzzer; fuzz_regressions compiles each
// target with its own name so that all of them fit in one executable.
#ifndef HION_FUZZ_ENTRY
#define HION_FUZZ_ENTRY LLVMFuzzerTestOneInput
#endif

// An invariant of the code under test. Aborts (libFuzzer saves the input as a crash; the replay
// test fails) with the condition, the place and `what` (a std::string expression).
#define HION_FUZZ_CHECK(condition, what)                                                        \
  do {                                                                                          \
    if (!(condition)) ::hion::fuzz::Violation(#condition, __FILE__, __LINE__, (what));          \
  } while (false)

namespace hion::fuzz {

using Json = nlohmann::json;

[[noreturn]] inline void Violation(const char* condition, const char* file, int line,
                                   const std::string& what) {
  std::fprintf(stderr, "%s:%d: invariant violated: %s\n  %s\n", file, line, condition,
               what.c_str());
  std::fflush(stderr);
  std::abort();
}

inline std::string Text(const std::uint8_t* data, std::size_t size) {
  return size == 0 ? std::string() : std::string(reinterpret_cast<const char*>(data), size);
}

// ---------------------------------------------------------------------------------------------
// What an accepted problem, config or weights file must satisfy whatever the text said
// (docs/formats.md), checked against the system's own sizes and the runtime's parameter counts.

inline bool Finite(double v) { return std::isfinite(v); }

inline void CheckDistribution(const model::Distribution& d, const std::string& where) {
  HION_FUZZ_CHECK(Finite(d.a) && Finite(d.b), where + ": non-finite distribution");
  if (d.kind == model::Distribution::Kind::kUniform) {
    HION_FUZZ_CHECK(d.a < d.b && Finite(d.b - d.a), where + ": uniform with lo >= hi");
  } else {
    HION_FUZZ_CHECK(d.b >= 0, where + ": normal with a negative deviation");
  }
}

inline void CheckWeights(const std::vector<double>& w, std::size_t count,
                         const std::string& where) {
  HION_FUZZ_CHECK(w.size() == count, where + ": wrong length " + std::to_string(w.size()));
  for (const double v : w) HION_FUZZ_CHECK(Finite(v) && v >= 0, where + ": bad weight");
}

inline void CheckProblem(const model::ProblemSpec& problem) {
  const bool known = model::DispatchSystem(problem.system, [&](auto system) {
    using System = decltype(system);
    const std::size_t n = System::kStates, p = System::kPrimitives, m = System::kControls;
    const auto defaults = model::DefaultConstants(system);
    HION_FUZZ_CHECK(problem.constants.size() == defaults.size(), "constants: wrong set");
    for (const auto& [name, value] : problem.constants) {
      HION_FUZZ_CHECK(defaults.count(name) == 1, "constants: unknown name " + name);
      HION_FUZZ_CHECK(Finite(value), "constants." + name + ": not finite");
    }
    const model::CostSpec& cost = problem.cost;
    HION_FUZZ_CHECK(cost.referenced.size() == 1, "this build: exactly one referenced state");
    for (const int index : cost.referenced)
      HION_FUZZ_CHECK(index >= 0 && static_cast<std::size_t>(index) < n, "referenced: range");
    CheckWeights(cost.state_weight, n, "state_weight");
    CheckWeights(cost.error_weight, cost.referenced.size(), "error_weight");
    CheckWeights(cost.control_weight, m, "control_weight");
    HION_FUZZ_CHECK(Finite(problem.horizon) && problem.horizon > 0, "horizon");
    HION_FUZZ_CHECK(problem.invariant.size() == p, "invariant: wrong length");
    for (std::size_t i = 0; i < p; ++i) {
      // Theorem 2 needs both: dynamics and cost unchanged by the shift.
      if (problem.invariant[i]) {
        HION_FUZZ_CHECK(System::kInvariant[i], "invariant primitive the dynamics depend on");
        HION_FUZZ_CHECK(cost.state_weight[i] == 0.0, "invariant primitive the cost penalises");
      }
    }
    HION_FUZZ_CHECK(problem.sampling.observed.size() == n, "sampling.observed: wrong length");
    HION_FUZZ_CHECK(problem.sampling.reference_noise.size() == cost.referenced.size(),
                    "sampling.reference_noise: wrong length");
    for (const auto& d : problem.sampling.observed) CheckDistribution(d, "sampling.observed");
    for (const auto& d : problem.sampling.reference_noise)
      CheckDistribution(d, "sampling.reference_noise");
  });
  HION_FUZZ_CHECK(known, "accepted an unknown system \"" + problem.system + "\"");
}

inline void CheckNetworks(const model::ProblemSpec& problem, const model::NetworkSpec& state,
                          const model::NetworkSpec& costate) {
  HION_FUZZ_CHECK(model::StateGeneratorParams(problem, state) > 0, "state network: no count");
  HION_FUZZ_CHECK(model::CostateGeneratorParams(problem, costate) > 0,
                  "co-state network: no count");
}

inline void CheckConfig(const model::TrainingConfig& config) {
  CheckProblem(config.problem);
  CheckNetworks(config.problem, config.state_network, config.costate_network);
  const model::ResidualWeights& w = config.weights;
  for (const double v : {w.terminal_state, w.costate, w.terminal_costate, w.stationarity,
                         w.relative_to_rest})
    HION_FUZZ_CHECK(Finite(v) && v >= 0, "residual_weights");
  HION_FUZZ_CHECK(!config.schedule.empty(), "empty schedule");
  for (const model::StageSpec& s : config.schedule) {
    HION_FUZZ_CHECK(s.rounds >= 1 && s.rounds <= model::kMaxRounds, "rounds");
    HION_FUZZ_CHECK(s.iterations >= 1 && s.iterations <= model::kMaxIterations, "iterations");
    HION_FUZZ_CHECK(s.points >= 1 && s.points <= model::kMaxPoints, "points");
    HION_FUZZ_CHECK(s.time_power >= 1 && s.time_power <= 10, "time_power");
    HION_FUZZ_CHECK(s.precision == model::StageSpec::Precision::kDouble ||
                        s.solver == model::StageSpec::Solver::kLevenbergMarquardtBlas,
                    "precision");
  }
  for (const auto* bar : {&config.bars.terminal_error_median, &config.bars.terminal_error_p95,
                          &config.bars.cost_ratio_median})
    HION_FUZZ_CHECK(!*bar || (Finite(**bar) && **bar > 0), "bars");
  HION_FUZZ_CHECK(config.threads >= 1 && config.threads <= model::kMaxThreads, "threads");
  HION_FUZZ_CHECK(Finite(config.checkpoint_seconds) && config.checkpoint_seconds > 0,
                  "checkpoint_seconds");
}

inline void CheckWeightsFile(const model::WeightsFile& w) {
  CheckProblem(w.problem);
  CheckConfig(w.provenance.config);
  const int state = model::StateGeneratorParams(w.problem, w.state_network);
  const int costate = model::CostateGeneratorParams(w.problem, w.costate_network);
  HION_FUZZ_CHECK(state > 0 && w.state_params.size() == static_cast<std::size_t>(state),
                  "state_generator.params: " + std::to_string(w.state_params.size()) +
                      " numbers for a count of " + std::to_string(state));
  HION_FUZZ_CHECK(costate > 0 && w.costate_params.size() == static_cast<std::size_t>(costate),
                  "costate_generator.params: wrong count");
  for (const double v : w.state_params) HION_FUZZ_CHECK(Finite(v), "state param not finite");
  for (const double v : w.costate_params) HION_FUZZ_CHECK(Finite(v), "co-state param not finite");
  HION_FUZZ_CHECK(w.problem.system == w.provenance.config.problem.system,
                  "provenance names another system");
  const auto same_net = [](const model::NetworkSpec& a, const model::NetworkSpec& b) {
    return a.width == b.width && a.depth == b.depth && a.blocks == b.blocks;
  };
  HION_FUZZ_CHECK(same_net(w.state_network, w.provenance.config.state_network) &&
                      same_net(w.costate_network, w.provenance.config.costate_network),
                  "provenance records other architectures");
  HION_FUZZ_CHECK(w.provenance.iterations >= 0, "iterations < 0");
  const model::ResidualReport& r = w.provenance.residuals;
  for (const double v : {r.terminal_state, r.costate, r.terminal_costate, r.stationarity})
    HION_FUZZ_CHECK(Finite(v) && v >= 0, "residuals");
}

// ---------------------------------------------------------------------------------------------
// Exact equality: doubles by their bits (so -0.0 differs from 0.0), JSON values by type.

inline bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

inline bool Same(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!SameBits(a[i], b[i])) return false;
  }
  return true;
}

inline bool Same(const model::Distribution& a, const model::Distribution& b) {
  return a.kind == b.kind && SameBits(a.a, b.a) && SameBits(a.b, b.b);
}

inline bool Same(const std::vector<model::Distribution>& a,
                 const std::vector<model::Distribution>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!Same(a[i], b[i])) return false;
  }
  return true;
}

inline bool Same(const model::ProblemSpec& a, const model::ProblemSpec& b) {
  if (a.system != b.system || a.constants.size() != b.constants.size()) return false;
  for (auto i = a.constants.begin(), j = b.constants.begin(); i != a.constants.end(); ++i, ++j) {
    if (i->first != j->first || !SameBits(i->second, j->second)) return false;
  }
  return a.cost.referenced == b.cost.referenced && Same(a.cost.state_weight, b.cost.state_weight) &&
         Same(a.cost.error_weight, b.cost.error_weight) &&
         Same(a.cost.control_weight, b.cost.control_weight) &&
         a.cost.control_origin == b.cost.control_origin && SameBits(a.horizon, b.horizon) &&
         a.invariant == b.invariant && Same(a.sampling.observed, b.sampling.observed) &&
         Same(a.sampling.reference_noise, b.sampling.reference_noise);
}

inline bool Same(const model::NetworkSpec& a, const model::NetworkSpec& b) {
  return a.width == b.width && a.depth == b.depth && a.blocks == b.blocks;
}

/// Two schedules stage by stage, time powers bit for bit (both trainers' configs).
inline bool SameSchedule(const std::vector<model::StageSpec>& a,
                         const std::vector<model::StageSpec>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const model::StageSpec &s = a[i], &t = b[i];
    if (s.solver != t.solver || s.rounds != t.rounds || s.iterations != t.iterations ||
        s.points != t.points || !SameBits(s.time_power, t.time_power) ||
        s.precision != t.precision ||
        !SameBits(s.toward_rest.fraction, t.toward_rest.fraction) ||
        !SameBits(s.toward_rest.down_to, t.toward_rest.down_to))
      return false;
  }
  return true;
}

inline bool Same(const model::TrainingConfig& a, const model::TrainingConfig& b) {
  if (!SameSchedule(a.schedule, b.schedule)) return false;
  const model::ResidualWeights &w = a.weights, &v = b.weights;
  return Same(a.problem, b.problem) && Same(a.state_network, b.state_network) &&
         Same(a.costate_network, b.costate_network) &&
         SameBits(w.terminal_state, v.terminal_state) && SameBits(w.costate, v.costate) &&
         SameBits(w.terminal_costate, v.terminal_costate) &&
         SameBits(w.stationarity, v.stationarity) &&
         SameBits(w.relative_to_rest, v.relative_to_rest) && a.seed == b.seed &&
         a.threads == b.threads &&
         SameBits(a.checkpoint_seconds, b.checkpoint_seconds);
}

inline bool Same(const model::WeightsFile& a, const model::WeightsFile& b) {
  const model::Provenance &p = a.provenance, &q = b.provenance;
  return Same(a.problem, b.problem) && Same(a.state_network, b.state_network) &&
         Same(a.costate_network, b.costate_network) && Same(a.state_params, b.state_params) &&
         Same(a.costate_params, b.costate_params) && Same(p.config, q.config) &&
         p.parent == q.parent && p.iterations == q.iterations &&
         SameBits(p.residuals.terminal_state, q.residuals.terminal_state) &&
         SameBits(p.residuals.costate, q.residuals.costate) &&
         SameBits(p.residuals.terminal_costate, q.residuals.terminal_costate) &&
         SameBits(p.residuals.stationarity, q.residuals.stationarity);
}

// Two JSON integers with the same value. nlohmann keeps signed and unsigned integers apart
// ("-0" is a signed 0, "0" an unsigned one), but JSON and the readers do not; and its own ==
// wraps unsigned values above 2^63 (18446744073709551615 == -1), so compare here.
inline bool SameInteger(const Json& a, const Json& b) {
  const bool a_negative = !a.is_number_unsigned() && a.get<std::int64_t>() < 0;
  const bool b_negative = !b.is_number_unsigned() && b.get<std::int64_t>() < 0;
  if (a_negative != b_negative) return false;
  return a_negative ? a.get<std::int64_t>() == b.get<std::int64_t>()
                    : a.get<std::uint64_t>() == b.get<std::uint64_t>();
}

inline bool IsInteger(const Json& j) { return j.is_number_integer(); }  // signed or unsigned

// Same type and value; floats by bits (integers and floats stay apart: FormatJson writes 2 and
// 2.0 differently), integers by value, objects by keys.
inline bool SameJson(const Json& a, const Json& b) {
  if (IsInteger(a) || IsInteger(b)) return IsInteger(a) && IsInteger(b) && SameInteger(a, b);
  if (a.type() != b.type()) return false;
  switch (a.type()) {
    case Json::value_t::object: {
      if (a.size() != b.size()) return false;
      for (auto it = a.begin(); it != a.end(); ++it) {
        const auto other = b.find(it.key());
        if (other == b.end() || !SameJson(*it, *other)) return false;
      }
      return true;
    }
    case Json::value_t::array: {
      if (a.size() != b.size()) return false;
      for (std::size_t i = 0; i < a.size(); ++i) {
        if (!SameJson(a[i], b[i])) return false;
      }
      return true;
    }
    case Json::value_t::number_float:
      return SameBits(a.get<double>(), b.get<double>());
    default:
      return a == b;
  }
}

// ---------------------------------------------------------------------------------------------
// "Nothing the input said is lost": every field of `given` (a document a reader accepted) is in
// `written` (what the writer made of the result) with the same value. Numbers compare by value
// (the input may write 2 where the writer writes 2.0). `omitted(path, value)` names the fields
// the writer leaves out on purpose. Returns the first difference, or "".
template <class Omitted>
std::string Uncovered(const Json& written, const Json& given, const std::string& path,
                      Omitted&& omitted) {
  if (given.is_object()) {
    if (!written.is_object()) return path + ": an object became " + written.dump();
    for (auto it = given.begin(); it != given.end(); ++it) {
      const std::string field = path + "." + it.key();
      const auto w = written.find(it.key());
      if (w == written.end()) {
        if (omitted(field, *it)) continue;
        return field + ": given as " + it->dump() + ", missing from the written document";
      }
      std::string why = Uncovered(*w, *it, field, omitted);
      if (!why.empty()) return why;
    }
    return "";
  }
  if (given.is_array()) {
    if (!written.is_array() || written.size() != given.size())
      return path + ": array " + given.dump() + " written as " + written.dump();
    for (std::size_t i = 0; i < given.size(); ++i) {
      std::string why = Uncovered(written[i], given[i], path + "[" + std::to_string(i) + "]",
                                  omitted);
      if (!why.empty()) return why;
    }
    return "";
  }
  if (given.is_number() && written.is_number()) {
    const bool integers = IsInteger(given) && IsInteger(written);
    const bool same = integers ? SameInteger(given, written)
                               : given.get<double>() == written.get<double>();
    return same ? "" : path + ": given " + given.dump() + ", written " + written.dump();
  }
  return given == written ? "" : path + ": given " + given.dump() + ", written " + written.dump();
}

// ---------------------------------------------------------------------------------------------
// The JSON layer (ParseJsonText, FormatJson), for any text: a rejected text has a message and
// leaves the output alone; an accepted document formats, and the formatted text reads back to the
// same document (types and bits) and formats to the same bytes. Returns whether `text` parsed.
inline bool CheckJsonText(const std::string& text, Json* document) {
  Json j = Json::array({"untouched"});
  std::string error;
  if (!model::ParseJsonText(text, &j, &error)) {
    HION_FUZZ_CHECK(!error.empty(), "ParseJsonText failed without a message");
    HION_FUZZ_CHECK(SameJson(j, Json::array({"untouched"})),
                    "a failed ParseJsonText changed its output to " + j.dump());
    return false;
  }
  std::string formatted;
  HION_FUZZ_CHECK(model::FormatJson(j, &formatted, &error),
                  "a parsed document does not format: " + error);
  HION_FUZZ_CHECK(!formatted.empty() && formatted.back() == '\n', "no final newline");
  Json again;
  HION_FUZZ_CHECK(model::ParseJsonText(formatted, &again, &error),
                  "FormatJson's output does not parse: " + error + "\n" + formatted);
  HION_FUZZ_CHECK(SameJson(j, again), "formatted text reads back differently:\n" + formatted);
  std::string twice;
  HION_FUZZ_CHECK(model::FormatJson(again, &twice, &error), error);
  HION_FUZZ_CHECK(twice == formatted, "formatting is not a fixed point");
  *document = std::move(j);
  return true;
}

// The writer leaves a stage's time_power out when it is 1 and its precision when "double" (files
// from before the fields keep their bytes); everything else it writes.
inline bool WriterOmits(const std::string& path, const Json& value) {
  auto ends_with = [&](const std::string& suffix) {
    return path.size() > suffix.size() &&
           path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  return (ends_with(".time_power") && value.is_number() && value.get<double>() == 1.0) ||
         (ends_with(".precision") && value == "double");
}

// ---------------------------------------------------------------------------------------------
// A reader of the trainer's formats (ParseWeightsFile, ParseTrainingConfig) on `document`:
// true when it accepts, into *out. A rejection must carry a message naming a field ("path: ...")
// and leave *out as it was (it starts as `sentinel`).
template <class T, class Parse>
bool ReadOrCheckRejection(const Json& document, Parse parse, const T& sentinel, T* out,
                          std::string* error) {
  *out = sentinel;
  if (parse(document, out, error)) return true;
  HION_FUZZ_CHECK(!error->empty(), "rejected without a message");
  HION_FUZZ_CHECK(error->find(": ") != std::string::npos, "message names no field: " + *error);
  HION_FUZZ_CHECK(Same(*out, sentinel), "a rejected input changed the output");
  return false;
}

// What the writer makes of an accepted `value`: keeps every field `document` gave (but those
// WriterOmits names), and write -> format -> parse -> read gives `value` again bit for bit, and
// the same bytes when written once more.
template <class T, class Parse, class ToJson>
void CheckWriteReadWrite(const Json& document, const T& value, Parse parse, ToJson to_json) {
  std::string error;
  const Json written = to_json(value);
  const std::string lost = Uncovered(written, document, "", WriterOmits);
  HION_FUZZ_CHECK(lost.empty(), "the writer does not say what the file said: " + lost);
  std::string text;
  HION_FUZZ_CHECK(model::FormatJson(written, &text, &error), "cannot format: " + error);
  Json reread;
  HION_FUZZ_CHECK(model::ParseJsonText(text, &reread, &error), "written text: " + error);
  T back;
  HION_FUZZ_CHECK(parse(reread, &back, &error), "the written text is rejected: " + error + "\n" + text);
  HION_FUZZ_CHECK(Same(value, back), "write -> read changes the value:\n" + text);
  std::string again;
  HION_FUZZ_CHECK(model::FormatJson(to_json(back), &again, &error), error);
  HION_FUZZ_CHECK(again == text, "write -> read -> write changes the bytes");
}

}  // namespace hion::fuzz

#endif  // HION_FUZZ_FUZZ_COMMON_H_
