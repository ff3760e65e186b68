// Text helpers of the code generator: literals of the generated scalar type, escaping for
// string literals and comments, and line wrapping at 100 columns. Internal to codegen/src.
#ifndef HION_CODEGEN_SRC_TEXT_H_
#define HION_CODEGEN_SRC_TEXT_H_

#include <cstdint>
#include <string>
#include <vector>

#include "hion/codegen/generator.h"

namespace hion::codegen::text {

/// The bits of a double.
std::uint64_t DoubleBits(double v);
/// Shortest decimal that reads back to `v` (for comments).
std::string ShortestDecimal(double v);
/// The literal suffix of the scalar type: "f" or "".
const char* Suffix(ScalarType scalar);
/// Whether `v` is finite in the generated scalar type (float: |v| <= FLT_MAX).
bool FitsScalar(double v, ScalarType scalar);
/// `v` rounded once to the generated scalar type.
double ToScalar(double v, ScalarType scalar);
/// A literal of the generated scalar type with the value of `v` rounded once to that type:
/// small integers in decimal ("2.0f"), everything else as an exact hexadecimal literal.
std::string Literal(double v, ScalarType scalar);
/// `s` as the body of a C++ string literal (octal escapes for all but printable ASCII).
std::string EscapeString(const std::string& s);
/// `s` safe inside a // comment: non-printable bytes become '?'.
std::string CommentSafe(const std::string& s);
/// `v` in decimal.
std::string Str(long long v);
/// Items joined by ", " and wrapped into lines of at most 100 columns with `indent`.
std::string Wrap(const std::vector<std::string>& items, const std::string& indent);
/// Statements on lines of at most 100 columns, each line starting with `indent`.
std::string Statements(const std::string& indent, const std::vector<std::string>& items);
/// `head` items joined by `sep` and `tail`, wrapped before an item where a line would pass
/// 100 columns (continuation lines indented two more than `head`'s leading blanks).
std::string SumLine(const std::string& head, const std::vector<std::string>& items,
                    const std::string& sep, const std::string& tail);
/// "lhs t0 + t1 + ...;" wrapped before a " + " where a line would pass 100 columns.
std::string SumStatement(const std::string& lhs, const std::vector<std::string>& terms);

}  // namespace hion::codegen::text

#endif  // HION_CODEGEN_SRC_TEXT_H_
