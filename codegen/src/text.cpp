// Text helpers of the code generator (text.h).
#include "text.h"

#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstring>

namespace hion::codegen::text {

std::uint64_t DoubleBits(double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  return bits;
}

// Shortest decimal that reads back to `v` (for comments).
std::string ShortestDecimal(double v) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

const char* Suffix(ScalarType scalar) { return scalar == ScalarType::kFloat ? "f" : ""; }

// Whether `v` is finite in the generated scalar type (float: |v| <= FLT_MAX, so that the rounding
// below never overflows).
bool FitsScalar(double v, ScalarType scalar) {
  return scalar == ScalarType::kFloat ? std::fabs(v) <= FLT_MAX : std::isfinite(v);
}

// `v` rounded once to the generated scalar type.
double ToScalar(double v, ScalarType scalar) {
  return scalar == ScalarType::kFloat ? static_cast<double>(static_cast<float>(v)) : v;
}

// A literal of the generated scalar type with the value of `v` rounded once to that type:
// small integers in decimal ("2.0f"), everything else as an exact hexadecimal literal.
std::string Literal(double v, ScalarType scalar) {
  const double s = ToScalar(v, scalar);
  if (s == std::floor(s) && std::fabs(s) < 16777216.0) {
    std::string digits = std::to_string(static_cast<long long>(std::fabs(s)));
    return (std::signbit(s) ? "-" : "") + digits + ".0" + Suffix(scalar);
  }
  return HexFloat(s) + Suffix(scalar);
}

// `s` as the body of a C++ string literal: printable ASCII kept, `"` and `\` escaped, every
// other byte as a three-digit octal escape (which, unlike \x, cannot swallow a following digit).
std::string EscapeString(const std::string& s) {
  std::string out;
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c >= 0x20 && c < 0x7f) {
      out += ch;
    } else {
      const char octal[] = {'\\', static_cast<char>('0' + (c >> 6)),
                            static_cast<char>('0' + ((c >> 3) & 7)),
                            static_cast<char>('0' + (c & 7)), '\0'};
      out += octal;
    }
  }
  return out;
}

// `s` safe inside a // comment: non-printable bytes become '?'.
std::string CommentSafe(const std::string& s) {
  std::string out = s;
  for (char& ch : out) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c >= 0x7f) ch = '?';
  }
  return out;
}

std::string Str(long long v) { return std::to_string(v); }

// Items joined by ", " and wrapped into lines of at most 100 columns with `indent`.
std::string Wrap(const std::vector<std::string>& items, const std::string& indent) {
  std::string out, line = indent;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string item = items[i] + (i + 1 < items.size() ? "," : "");
    if (line.size() > indent.size() && line.size() + 1 + item.size() > 100) {
      out += line + "\n";
      line = indent;
    }
    if (line.size() > indent.size()) line += " ";
    line += item;
  }
  if (line.size() > indent.size()) out += line + "\n";
  return out;
}

// Statements on lines of at most 100 columns, each line starting with `indent`.
std::string Statements(const std::string& indent, const std::vector<std::string>& items) {
  std::string out, line = indent;
  for (const std::string& item : items) {
    if (line.size() > indent.size() && line.size() + 1 + item.size() > 100) {
      out += line + "\n";
      line = indent;
    }
    line += (line.size() > indent.size() ? " " : "") + item;
  }
  return line.size() > indent.size() ? out + line + "\n" : out;
}

// `head` items joined by `sep` and `tail`, wrapped before an item where a line would pass
// 100 columns (continuation lines indented two more than `head`'s leading blanks).
std::string SumLine(const std::string& head, const std::vector<std::string>& items,
                           const std::string& sep, const std::string& tail) {
  const std::string indent(head.find_first_not_of(' ') + 4, ' ');
  std::string out, line = head;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string piece = items[i] + (i + 1 < items.size() ? (sep == " " ? "" : ",") : tail);
    const std::string gap = i == 0 ? "" : " ";
    if (i > 0 && line.size() + gap.size() + piece.size() > 100) {
      out += line + "\n";
      line = indent + piece;
    } else {
      line += gap + piece;
    }
  }
  return out + line + "\n";
}

// "lhs t0 + t1 + ...;" wrapped before a " + " where a line would pass 100 columns.
std::string SumStatement(const std::string& lhs, const std::vector<std::string>& terms) {
  std::string out, line = lhs;
  for (std::size_t t = 0; t < terms.size(); ++t) {
    const std::string piece = (t ? " + " : "") + terms[t];
    if (t && line.size() + piece.size() + 1 > 100) {
      out += line + "\n";
      line = "      +" + piece.substr(2);
    } else {
      line += piece;
    }
  }
  return out + line + ";\n";
}

}  // namespace hion::codegen::text

namespace hion::codegen {

std::string HexFloat(double value) {
  const std::uint64_t bits = text::DoubleBits(value);
  const bool negative = (bits >> 63) != 0;
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  std::uint64_t mantissa = bits & ((std::uint64_t{1} << 52) - 1);
  std::string out = negative ? "-0x" : "0x";
  if (biased == 0 && mantissa == 0) return out + "0p+0";
  out += biased == 0 ? "0" : "1";  // subnormal: 0x0.<m>p-1022
  static const char* const kHex = "0123456789abcdef";
  std::string digits;
  for (int shift = 48; shift >= 0; shift -= 4) digits += kHex[(mantissa >> shift) & 0xf];
  while (!digits.empty() && digits.back() == '0') digits.pop_back();
  if (!digits.empty()) out += "." + digits;
  const int exponent = biased == 0 ? -1022 : biased - 1023;
  out += "p";
  out += exponent < 0 ? "-" : "+";
  out += std::to_string(exponent < 0 ? -exponent : exponent);
  return out;
}

}  // namespace hion::codegen
