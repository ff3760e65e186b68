// Hion model — JSON text, strictly parsed and deterministically formatted. Every Hion file
// (configs, weights, checkpoints, PINC files, scenarios, hion-sim outputs) is read with
// ParseJsonText() and written with FormatJson(). Host only; neither function throws.
#ifndef HION_MODEL_JSON_TEXT_H_
#define HION_MODEL_JSON_TEXT_H_

#include <string>

#include <nlohmann/json.hpp>

namespace hion::model {

/// Parses JSON text strictly: rejects duplicate keys (nlohmann would silently keep the last),
/// nesting deeper than 64 levels, trailing content (a NUL byte included: nlohmann alone would
/// stop reading there) and numbers that overflow a double. The
/// message names the byte position and the field being read, e.g.
///   problem.cost: not valid JSON at byte 412: ... unexpected end of input; expected '}'
/// A failed parse leaves `*out` unchanged; `error` may be null.
/// Before parsing, the memory the document's tree will need (EstimateParseBytes) is checked
/// against what the process may use (resources.h): "(top level): reading this 60 MB document
/// needs about 2.9 GB of memory, more than the 1 GB this process may use (ulimit -v)".
bool ParseJsonText(const std::string& text, nlohmann::json* out, std::string* error);

/// An upper estimate of the bytes nlohmann's tree of `text` takes, from one pass over it that
/// counts values, arrays and objects outside strings.
double EstimateParseBytes(const std::string& text);

/// Formats `j` as a file, deterministically: two-space indentation; in objects "format" and
/// "version" first, then the other keys sorted; arrays of scalars packed into lines of at most
/// 100 columns; a final newline. Doubles are written as nlohmann writes them (Grisu2: at most
/// 17 significant digits, usually the shortest), which reads back to the same bits. Fails
/// (instead of throwing) on strings that are not valid UTF-8.
bool FormatJson(const nlohmann::json& j, std::string* text, std::string* error);

/// `s` with each byte that does not belong to valid UTF-8 replaced by U+FFFD: for a path or a
/// name that a tool records as text in a file (a provenance's parent, a report's input), so that
/// a file name in another encoding is recorded legibly instead of failing the write after the
/// work is done.
std::string ValidUtf8(const std::string& s);

}  // namespace hion::model

#endif  // HION_MODEL_JSON_TEXT_H_
