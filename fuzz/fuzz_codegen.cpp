// Fuzz target: hion-codegen's input path. Weights text -> ParseJsonText -> ParseWeightsFile ->
// GenerateHeader (codegen/include/hion/codegen/generator.h), as the tool runs it. A text the
// reader rejects never reaches the generator (the tool stops there), so for those there is no
// header and nothing more to check; fuzz_weights checks the rejection itself.
//
// The generator's options come from the file, so the fuzzer explores them too:
//   - provenance.parent (any string) is the source name shown in the header: a comment and a
//     string literal, where injected text (newlines, quotes, backslashes, '#error', bytes >= 0x80)
//     must come out escaped;
//   - provenance.iterations = i chooses the rest: bit 0 float (else double), bit 1 --costate,
//     (i >> 2) % 11 the degree (0: the default -1, else i - 1, so 0 and 9 are out of range),
//     (i >> 2) / 11 % 16 the namespace from kNamespaces (valid and invalid ones, and once the
//     source name itself), (i >> 2) / 176 % 2 the form (0 host, 1 cortex-m).
//
// Invariants: with valid options (ValidateNamespace, degree -1 or in [k, kMaxDegree]) and every
// number the header writes in the chosen scalar finite, the header is generated; with invalid
// options it is not. A generated header is printable ASCII; its only preprocessor lines are the
// include guard and the four standard includes; no comment line ends in a backslash (which would
// continue it); the source name and SHA-256 read back from their string literals exactly and the
// comment shows the name with non-printable bytes as '?'; it opens the requested namespace; every
// hexadecimal literal is finite (and within float range in a float header); and the weights read
// back from their re-serialised text give the same bytes again.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "fuzz_common.h"
#include "hion/codegen/generator.h"

namespace {

using namespace hion;
using hion::fuzz::Json;

const char* const kSourceNameItself = "(source name)";
const char* const kNamespaces[16] = {
    "hion_controller", "vdp", "app::vdp", "a::b::c", kSourceNameItself, "", "std", "int",
    "a::", "::a", "_X", "a__b", "9x", "a b", "namespace", "x::y_z9"};

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    lines.push_back(text.substr(start, end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return lines;
}

// The body of a C++ string literal as the generator writes it (\" \\ \ooo) back to bytes; false
// on anything else.
bool Unescape(const std::string& body, std::string* out) {
  out->clear();
  for (std::size_t i = 0; i < body.size(); ++i) {
    const char c = body[i];
    if (c == '"') return false;  // an unescaped quote would end the literal
    if (c != '\\') {
      *out += c;
      continue;
    }
    if (i + 1 >= body.size()) return false;
    const char next = body[i + 1];
    if (next == '"' || next == '\\') {
      *out += next;
      ++i;
    } else if (i + 3 < body.size() && next >= '0' && next <= '3' && body[i + 2] >= '0' &&
               body[i + 2] <= '7' && body[i + 3] >= '0' && body[i + 3] <= '7') {
      *out += static_cast<char>((next - '0') * 64 + (body[i + 2] - '0') * 8 + (body[i + 3] - '0'));
      i += 3;
    } else {
      return false;
    }
  }
  return true;
}

// The string literal on the line that starts with `prefix` ("inline constexpr char kX[] = \""),
// decoded. Aborts if absent or malformed.
std::string LiteralAfter(const std::vector<std::string>& lines, const std::string& prefix) {
  for (const std::string& line : lines) {
    if (line.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string suffix = "\";";
    HION_FUZZ_CHECK(line.size() >= prefix.size() + suffix.size() &&
                        line.compare(line.size() - suffix.size(), suffix.size(), suffix) == 0,
                    "the literal line does not end the literal: " + line);
    std::string decoded;
    HION_FUZZ_CHECK(Unescape(line.substr(prefix.size(), line.size() - prefix.size() - 2), &decoded),
                    "malformed literal: " + line);
    return decoded;
  }
  fuzz::Violation("literal present", __FILE__, __LINE__, "no line starts with " + prefix);
}

std::string CommentSafe(const std::string& s) {
  std::string out = s;
  for (char& ch : out) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c >= 0x7f) ch = '?';
  }
  return out;
}

bool IdentifierChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

// Every hexadecimal floating literal (0x...p...) in the code of `lines` (not in comments, not in
// the source name's literal, which may spell anything): finite, and within float range when
// followed by the suffix f.
void CheckHexLiterals(const std::vector<std::string>& lines) {
  for (const std::string& line : lines) {
    if (line.find("kSourceName[]") != std::string::npos) continue;
    const std::string code = line.substr(0, line.find("//"));
    for (std::size_t at = code.find("0x"); at != std::string::npos; at = code.find("0x", at + 2)) {
      if (at > 0 && (IdentifierChar(code[at - 1]) || code[at - 1] == '.')) continue;
      const char* begin = code.c_str() + at;
      char* end = nullptr;
      const double value = std::strtod(begin, &end);
      const std::string literal(begin, static_cast<std::size_t>(end - begin));
      if (literal.find('p') == std::string::npos) continue;  // not a floating literal
      HION_FUZZ_CHECK(std::isfinite(value), "a literal out of double range: " + literal +
                                                "\n  in: " + line);
      if (*end == 'f') {
        HION_FUZZ_CHECK(std::fabs(value) <= FLT_MAX,
                        "a float literal out of range: " + literal + "f\n  in: " + line);
      }
    }
  }
}

// Whether every number the header writes in the generated scalar is finite in it: the state
// generator's parameters (and the co-state generator's when generated), the horizon, the system's
// constants and the constants folded into F_u (all of them: a conservative "may fail").
bool Representable(const model::WeightsFile& w, const codegen::SystemModel& model,
                   const codegen::Options& options) {
  const auto ok = [&](double v) {
    return options.scalar == codegen::ScalarType::kFloat ? std::fabs(v) <= FLT_MAX
                                                         : std::isfinite(v);
  };
  for (const double v : w.state_params) if (!ok(v)) return false;
  if (options.costate)
    for (const double v : w.costate_params) if (!ok(v)) return false;
  if (!ok(w.problem.horizon)) return false;
  for (const auto& constant : model.constants) if (!std::isfinite(constant.second)) return false;
  for (const codegen::Node& node : model.tape.nodes())
    if (node.op == codegen::Op::kConstant && !ok(node.value)) return false;
  return true;
}

}  // namespace

extern "C" int HION_FUZZ_ENTRY(const std::uint8_t* data, std::size_t size) {
  const std::string text = fuzz::Text(data, size);
  Json document;
  std::string error;
  if (!model::ParseJsonText(text, &document, &error)) return 0;
  model::WeightsFile weights;
  if (!model::ParseWeightsFile(document, &weights, &error)) return 0;  // hion-codegen stops here

  const int knob = weights.provenance.iterations;
  codegen::Options options;
  options.scalar = (knob & 1) != 0 ? codegen::ScalarType::kFloat : codegen::ScalarType::kDouble;
  options.costate = (knob & 2) != 0;
  const int degree_choice = (knob >> 2) % 11;
  options.degree = degree_choice == 0 ? -1 : degree_choice - 1;
  const std::string name_space = kNamespaces[(knob >> 2) / 11 % 16];
  options.name_space = name_space == kSourceNameItself ? weights.provenance.parent : name_space;
  options.target = (knob >> 2) / 176 % 2 == 0 ? codegen::TargetForm::kHost
                                               : codegen::TargetForm::kCortexM;
  options.source_name = weights.provenance.parent;
  options.source_sha256 = codegen::Sha256Hex(text);

  codegen::SystemModel model;
  const bool known = model::DispatchSystem(weights.problem.system, [&](auto system) {
    model::ApplyConstants(weights.problem.constants, &system);
    model = codegen::DescribeSystem(system);
  });
  HION_FUZZ_CHECK(known, "the reader accepted a system the generator does not know");
  const bool valid_degree = options.degree == -1 || (options.degree >= model.order &&
                                                      options.degree <= codegen::kMaxDegree);
  const bool valid_options =
      codegen::ValidateNamespace(options.name_space, nullptr) && valid_degree;

  std::string header;
  const bool generated = codegen::GenerateHeader(weights, options, &header, &error);
  if (!generated) {
    HION_FUZZ_CHECK(!error.empty(), "GenerateHeader failed without a message");
    HION_FUZZ_CHECK(!valid_options || !Representable(weights, model, options),
                    "a valid weights file with valid options is rejected: " + error);
    return 0;
  }
  HION_FUZZ_CHECK(valid_options, "a header was generated for invalid options (namespace '" +
                                     CommentSafe(options.name_space) + "', degree " +
                                     std::to_string(options.degree) + ")");

  // The text itself.
  HION_FUZZ_CHECK(!header.empty() && header.back() == '\n', "no final newline");
  for (const char ch : header) {
    const auto c = static_cast<unsigned char>(ch);
    HION_FUZZ_CHECK(c == '\n' || (c >= 0x20 && c < 0x7f),
                    "a byte that is not printable ASCII: " + std::to_string(c));
  }
  const std::vector<std::string> lines = Lines(header);
  std::string guard;
  for (const std::string& line : lines) {
    HION_FUZZ_CHECK(line.empty() || line.back() != '\\', "a line continues: " + line);
    const std::size_t first = line.find_first_not_of(' ');
    if (first == std::string::npos || line[first] != '#') continue;
    const std::string directive = line.substr(first);
    const bool include = directive == "#include <array>" || directive == "#include <cmath>" ||
                         directive == "#include <cstddef>" || directive == "#include <cstdint>" ||
                         directive == "#include <cstring>";
    bool guard_line = false;
    for (const char* d : {"#ifndef ", "#define ", "#endif  // "}) {
      const std::string prefix = d;
      if (directive.compare(0, prefix.size(), prefix) != 0) continue;
      const std::string name = directive.substr(prefix.size());
      if (guard.empty()) guard = name;
      guard_line = name == guard && name.compare(0, 15, "HION_GENERATED_") == 0 &&
                   std::all_of(name.begin(), name.end(), IdentifierChar);
    }
    // One form per header: no conditional code, nothing a macro could switch.
    HION_FUZZ_CHECK(include || guard_line, "an unexpected preprocessor line: " + line);
  }

  // What came from outside the weights' numbers.
  const std::string shown =
      options.source_name.empty() ? "(in-memory weights)" : options.source_name;
  const std::string first_line = "// Generated by hion-codegen " +
                                 std::string(codegen::kGeneratorVersion) + " from " +
                                 CommentSafe(shown) + ". Do not edit: regenerate.";
  HION_FUZZ_CHECK(lines[0] == first_line,
                  "first line: " + lines[0]);
  HION_FUZZ_CHECK(LiteralAfter(lines, "inline constexpr char kSourceName[] = \"") ==
                      options.source_name,
                  "kSourceName does not read back as the source name");
  HION_FUZZ_CHECK(LiteralAfter(lines, "inline constexpr char kSourceSha256[] = \"") ==
                      options.source_sha256,
                  "kSourceSha256 does not read back");
  HION_FUZZ_CHECK(header.find("\nnamespace " + options.name_space + " {\n") != std::string::npos,
                  "the namespace is not opened");
  CheckHexLiterals(lines);

  // The same weights, read back from the writer's text, give the same bytes.
  std::string written;
  HION_FUZZ_CHECK(model::FormatJson(model::WeightsFileToJson(weights), &written, &error), error);
  Json reread;
  model::WeightsFile back;
  HION_FUZZ_CHECK(model::ParseJsonText(written, &reread, &error) &&
                      model::ParseWeightsFile(reread, &back, &error),
                  "the written weights are rejected: " + error);
  std::string again;
  HION_FUZZ_CHECK(codegen::GenerateHeader(back, options, &again, &error), error);
  HION_FUZZ_CHECK(again == header, "the same weights give another header");
  return 0;
}
