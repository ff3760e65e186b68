// Hion model — strict JSON text and the deterministic file layout (hion/model/json_text.h).
#include "hion/model/json_text.h"

#include <algorithm>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "hion/model/json_reader.h"
#include "hion/model/resources.h"

namespace hion::model {
namespace {

using Json = nlohmann::json;

// Builds the document from nlohmann's SAX events, rejecting what its DOM parser lets through
// (duplicate keys) and knowing, at any moment, the path of the field being read, so syntax
// errors can say where they are.
class StrictDomBuilder {
 public:
  static constexpr std::size_t kMaxNesting = 64;

  explicit StrictDomBuilder(Json* root) : root_(root) {}
  const std::string& error() const { return error_; }
  /// Where the syntax error was (nlohmann's byte count) and the path being read there; 0 and ""
  /// when the parse failed for another reason or did not fail.
  std::size_t error_position() const { return error_position_; }
  const std::string& error_path() const { return error_path_; }

  bool null() { return Insert(Json(nullptr)); }
  bool boolean(bool value) { return Insert(Json(value)); }
  bool number_integer(Json::number_integer_t value) { return Insert(Json(value)); }
  bool number_unsigned(Json::number_unsigned_t value) { return Insert(Json(value)); }
  bool number_float(Json::number_float_t value, const Json::string_t& /*text*/) {
    return Insert(Json(value));
  }
  bool string(Json::string_t& value) { return Insert(Json(std::move(value))); }
  bool binary(Json::binary_t& value) { return Insert(Json(Json::binary_t(std::move(value)))); }

  bool start_object(std::size_t /*elements*/) { return Open(Json::object()); }
  bool start_array(std::size_t /*elements*/) { return Open(Json::array()); }
  bool end_object() { return Close(); }
  bool end_array() { return Close(); }

  bool key(Json::string_t& key) {
    Frame& frame = frames_.back();
    if (frame.node->contains(key)) {
      error_ = Where(FieldPath(frame.path, key)) + ": duplicate field";
      return false;
    }
    frame.key = std::move(key);
    frame.has_key = true;
    return true;
  }

  bool parse_error(std::size_t position, const std::string& /*last_token*/,
                   const Json::exception& e) {
    // Drop nlohmann's "[json.exception.parse_error.101] " tag; keep its line and column.
    std::string what = e.what();
    const std::size_t tag_end = what.find("] ");
    if (what.rfind("[json.exception.", 0) == 0 && tag_end != std::string::npos) {
      what.erase(0, tag_end + 2);
    }
    const char* kind = e.id == 406 ? "number out of range" : "not valid JSON";
    error_position_ = position;
    error_path_ = NextPath();
    error_ = Where(NextPath()) + ": " + kind + " at byte " + std::to_string(position) + ": " + what;
    return false;
  }

 private:
  struct Frame {
    Json* node = nullptr;
    std::string path;
    std::size_t next_index = 0;
    std::string key;
    bool has_key = false;
  };

  // Path of the value about to be read.
  std::string NextPath() const {
    if (frames_.empty()) return "";
    const Frame& frame = frames_.back();
    if (frame.node->is_array()) return ElementPath(frame.path, frame.next_index);
    return frame.has_key ? FieldPath(frame.path, frame.key) : frame.path;
  }

  // Places `value` where the next value goes and returns it. Pointers to open containers stay
  // valid: a container only grows while it is the innermost open one.
  Json* Place(Json&& value) {
    if (frames_.empty()) {
      *root_ = std::move(value);
      return root_;
    }
    Frame& frame = frames_.back();
    if (frame.node->is_array()) {
      ++frame.next_index;
      frame.node->push_back(std::move(value));
      return &frame.node->back();
    }
    frame.has_key = false;
    Json& slot = (*frame.node)[frame.key];
    slot = std::move(value);
    return &slot;
  }

  bool Insert(Json&& value) {
    Place(std::move(value));
    return true;
  }

  bool Open(Json&& container) {
    std::string path = NextPath();
    if (frames_.size() >= kMaxNesting) {
      error_ = Where(path) + ": nested deeper than " + std::to_string(kMaxNesting) + " levels";
      return false;
    }
    Frame frame;
    frame.node = Place(std::move(container));
    frame.path = std::move(path);
    frames_.push_back(std::move(frame));
    return true;
  }

  bool Close() {
    frames_.pop_back();
    return true;
  }

  Json* root_;
  std::vector<Frame> frames_;
  std::string error_;
  std::size_t error_position_ = 0;
  std::string error_path_;
};

// A scalar as nlohmann writes it: doubles by Grisu2 (at most 17 significant digits, reads back
// to the same bits), strings escaped. Throws type_error on invalid UTF-8.
std::string ScalarText(const Json& j) {
  return j.dump(-1, ' ', /*ensure_ascii=*/false, Json::error_handler_t::strict);
}

constexpr std::size_t kLineWidth = 100;

// Appends `j` to `*out`, whose last line holds what precedes the value. Objects: one field a
// line, "format" and "version" first, the rest in sorted order. Arrays of scalars: packed into
// lines of at most kLineWidth columns (a default model's 2,413 parameters take a few hundred
// lines, not 2,413). Other arrays: one element a line.
void AppendFormatted(const Json& j, std::size_t indent, std::string* out) {
  const std::string inner(indent + 2, ' ');
  const std::string outer(indent, ' ');
  if (j.is_object()) {
    if (j.empty()) {
      *out += "{}";
      return;
    }
    std::vector<std::string> keys;
    for (const char* first : {"format", "version"}) {
      if (j.contains(first)) keys.emplace_back(first);
    }
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it.key() != "format" && it.key() != "version") keys.push_back(it.key());
    }
    *out += "{";
    for (std::size_t i = 0; i < keys.size(); ++i) {
      *out += (i == 0 ? "\n" : ",\n") + inner + ScalarText(Json(keys[i])) + ": ";
      AppendFormatted(j.at(keys[i]), indent + 2, out);
    }
    *out += "\n" + outer + "}";
  } else if (j.is_array()) {
    if (j.empty()) {
      *out += "[]";
      return;
    }
    const bool scalars =
        std::none_of(j.begin(), j.end(), [](const Json& e) { return e.is_structured(); });
    if (!scalars) {
      *out += "[";
      for (std::size_t i = 0; i < j.size(); ++i) {
        *out += (i == 0 ? "\n" : ",\n") + inner;
        AppendFormatted(j[i], indent + 2, out);
      }
      *out += "\n" + outer + "]";
      return;
    }
    std::vector<std::string> items;
    std::size_t one_line = 2;  // "[" and "]"
    for (const Json& e : j) {
      items.push_back(ScalarText(e));
      one_line += items.back().size() + 2;
    }
    const std::size_t column = out->size() - (out->rfind('\n') + 1);
    if (column + one_line + 1 <= kLineWidth) {  // + 1: a following comma
      *out += "[";
      for (std::size_t i = 0; i < items.size(); ++i) *out += (i == 0 ? "" : ", ") + items[i];
      *out += "]";
      return;
    }
    *out += "[\n" + inner;
    std::size_t line = inner.size();
    for (std::size_t i = 0; i < items.size(); ++i) {
      const bool last = i + 1 == items.size();
      const std::size_t needed = items[i].size() + (last ? 0 : 1);
      if (line > inner.size() && line + 1 + needed > kLineWidth) {
        *out += "\n" + inner;
        line = inner.size();
      } else if (line > inner.size()) {
        *out += " ";
        ++line;
      }
      *out += items[i] + (last ? "" : ",");
      line += needed;
    }
    *out += "\n" + outer + "]";
  } else {
    *out += ScalarText(j);
  }
}

}  // namespace

double EstimateParseBytes(const std::string& text) {
  // Per value of the document (a comma separates two) nlohmann keeps a 16-byte json in a vector
  // that grows by doubling; an array adds its vector, an object its std::map. Calibrated on
  // 60 MB documents (peak RSS of hion-evaluate): 3e6 numbers 190 MB, 9e6 nested arrays 716 MB,
  // 2e7 empty objects 2.0 GB; this estimate gives 185 MB, 870 MB and 2.9 GB.
  double values = 1, arrays = 0, objects = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == ',') {
      ++values;
    } else if (c == '[') {
      ++arrays;
    } else if (c == '{') {
      ++objects;
    }
  }
  return double(text.size()) + 40.0 * values + 80.0 * arrays + 100.0 * objects;
}

bool ParseJsonText(const std::string& text, nlohmann::json* out, std::string* error) {
  // Before building anything: a document whose tree would not fit fails with a message, not
  // with std::bad_alloc half way (or thrown again from the tree's destructor: an abort).
  std::string memory;
  if (!CheckMemory(EstimateParseBytes(text),
                   "(top level): reading this " + MemoryText(double(text.size())) + " document",
                   &memory)) {
    SetError(error, memory);
    return false;
  }
  Json j;
  std::string message;
  // nlohmann's lexer takes a NUL byte for the end of the input, so "{}\0anything" would pass:
  // parse up to the first NUL and refuse the NUL itself (JSON text has none: in a string it
  // must be written \u0000), whether it ends a whole document or cuts one short.
  const std::size_t nul = text.find('\0');
  const std::size_t length = nul == std::string::npos ? text.size() : nul;
  const std::string nul_problem = "not valid JSON at byte " + std::to_string(length + 1) +
                                  ": a NUL byte (JSON text holds none; in a string write \\u0000)";
  const bool ok = ReportErrors(&message, [&] {
    StrictDomBuilder builder(&j);
    if (!Json::sax_parse(text.data(), text.data() + length, &builder, Json::input_format_t::json,
                         /*strict=*/true, /*ignore_comments=*/false)) {
      // nlohmann counts the end of the input as one more byte read.
      if (nul != std::string::npos && builder.error_position() > length)
        throw InvalidDocument{"", Where(builder.error_path()) + ": " + nul_problem};
      throw InvalidDocument{"", builder.error().empty() ? "(top level): not valid JSON"
                                                    : builder.error()};
    }
    if (nul != std::string::npos)
      throw InvalidDocument{"", "(top level): " + nul_problem + " after the document; nothing but "
                                "white space may follow it"};
  });
  if (!ok) {
    SetError(error, message);
    return false;
  }
  *out = std::move(j);
  return true;
}

bool FormatJson(const nlohmann::json& j, std::string* text, std::string* error) {
  std::string out;
  const bool ok = ReportErrors(error, [&] {
    try {
      AppendFormatted(j, 0, &out);
    } catch (const Json::type_error& e) {
      throw InvalidDocument{"", std::string("cannot format: ") + e.what()};
    }
    out.push_back('\n');
  });
  if (ok) *text = std::move(out);
  return ok;
}

std::string ValidUtf8(const std::string& s) {
  // nlohmann's replacing serialiser does the decoding; reading its output back undoes the
  // escaping of quotes, backslashes and control characters.
  const std::string quoted = Json(s).dump(-1, ' ', false, Json::error_handler_t::replace);
  return Json::parse(quoted).get<std::string>();
}

}  // namespace hion::model
