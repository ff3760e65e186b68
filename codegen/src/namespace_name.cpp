// Hion codegen — which names --namespace accepts (ValidateNamespace() of generator.h).
//
// The generated header opens `namespace NAME {` after including <array>, <cmath>, <cstddef>,
// <cstdint> and <cstring>, and users include it next to the Hion runtime and any other header.
// A component breaks it when it is a keyword, a reserved identifier, a macro of the C/C++
// standard library or of POSIX (expanded before the compiler sees the namespace). The first
// component, which lives at global scope, must also not be a name every program or those headers
// hold there: `main` (the program's own function), `std`, `std` and digits and `posix` (reserved
// by the C++ standard), a function, object or type the C library declares at global scope
// (global_names.cpp) or the runtime's namespace `hion`.
// tests/codegen/codegen_namespace_compile.cmake compiles a header for every class of name
// accepted here; tests/codegen/namespace_globals_test.py asks the compilers which names break a
// header after its includes and checks that every one is refused.
#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "global_names.h"
#include "hion/codegen/generator.h"
#include "text.h"

namespace hion::codegen {
namespace {

using text::CommentSafe;
using text::Str;

/// More components or characters than a namespace name needs (and than some tools handle:
/// the include guard repeats the name, MSVC truncates identifiers at 2048 characters).
constexpr std::size_t kMaxComponents = 16;
constexpr std::size_t kMaxComponentLength = 63;  // C's guaranteed significant characters
constexpr std::size_t kMaxNameLength = 255;

const std::set<std::string>& Keywords() {
  // C++20 keywords (a C++17 header must not use those either: users compile it as C++20 too),
  // alternative tokens, and identifiers with a special meaning that are poor namespace names.
  static const std::set<std::string> keywords = {
      "alignas", "alignof", "and", "and_eq", "asm", "atomic_cancel", "atomic_commit",
      "atomic_noexcept", "auto", "bitand", "bitor", "bool", "break", "case", "catch", "char",
      "char8_t", "char16_t", "char32_t", "class", "compl", "concept", "const", "consteval",
      "constexpr", "constinit", "const_cast", "continue", "co_await", "co_return", "co_yield",
      "decltype", "default", "delete", "do", "double", "dynamic_cast", "else", "enum",
      "explicit", "export", "extern", "false", "float", "for", "friend", "goto", "if", "inline",
      "int", "long", "mutable", "namespace", "new", "noexcept", "not", "not_eq", "nullptr",
      "operator", "or", "or_eq", "private", "protected", "public", "reflexpr", "register",
      "reinterpret_cast", "requires", "return", "short", "signed", "sizeof", "static",
      "static_assert", "static_cast", "struct", "switch", "synchronized", "template", "this",
      "thread_local", "throw", "true", "try", "typedef", "typeid", "typename", "union",
      "unsigned", "using", "virtual", "void", "volatile", "wchar_t", "while", "xor", "xor_eq",
      "final", "override", "import", "module"};
  return keywords;
}

// Macros of the C and C++ standard libraries and of POSIX <math.h>, and those GCC and Clang
// predefine in their GNU modes (`linux`, `unix`): each would be expanded in `namespace NAME`.
const std::set<std::string>& StandardMacros() {
  static const std::set<std::string> macros = {
      // <cstddef> <cstdlib> <cstdio> <cassert> <cerrno> <csetjmp> <cstdarg> <clocale> <ctime>
      "NULL", "offsetof", "EXIT_SUCCESS", "EXIT_FAILURE", "RAND_MAX", "MB_CUR_MAX", "EOF",
      "BUFSIZ", "FILENAME_MAX", "FOPEN_MAX", "L_tmpnam", "TMP_MAX", "SEEK_SET", "SEEK_CUR",
      "SEEK_END", "stdin", "stdout", "stderr", "assert", "static_assert", "errno", "setjmp",
      "va_arg", "va_start", "va_end", "va_copy", "CLOCKS_PER_SEC", "NDEBUG",
      // <cmath> / <math.h>
      "NAN", "INFINITY", "HUGE_VAL", "HUGE_VALF", "HUGE_VALL", "math_errhandling", "MATH_ERRNO",
      "MATH_ERREXCEPT", "FP_INFINITE", "FP_NAN", "FP_NORMAL", "FP_SUBNORMAL", "FP_ZERO",
      "FP_FAST_FMA", "FP_FAST_FMAF", "FP_FAST_FMAL", "FP_ILOGB0", "FP_ILOGBNAN", "fpclassify",
      "isfinite", "isinf", "isnan", "isnormal", "signbit", "isgreater", "isgreaterequal",
      "isless", "islessequal", "islessgreater", "isunordered", "MAXFLOAT", "DECIMAL_DIG",
      // <climits> (the <cfloat>, <cstdint> and POSIX M_ families are matched by prefix below)
      "CHAR_BIT", "CHAR_MIN", "CHAR_MAX", "SCHAR_MIN", "SCHAR_MAX", "UCHAR_MAX", "SHRT_MIN",
      "SHRT_MAX", "USHRT_MAX", "INT_MIN", "INT_MAX", "UINT_MAX", "LONG_MIN", "LONG_MAX",
      "ULONG_MAX", "LLONG_MIN", "LLONG_MAX", "ULLONG_MAX", "MB_LEN_MAX", "PTRDIFF_MIN",
      "PTRDIFF_MAX", "SIZE_MAX", "WCHAR_MIN", "WCHAR_MAX", "WINT_MIN", "WINT_MAX", "WEOF",
      // <stdlib.h>'s wait macros and <endian.h>'s, <sys/select.h>'s (glibc), newlib's own
      "WCONTINUED", "WEXITED", "WNOHANG", "WNOWAIT", "WSTOPPED", "WUNTRACED", "BIG_ENDIAN",
      "LITTLE_ENDIAN", "PDP_ENDIAN", "BYTE_ORDER", "FD_SETSIZE", "NFDBITS",
      "HAVE_INITFINI_ARRAY", "strtodf",
      // predefined by GCC and Clang outside strict ISO modes (-std=gnu++17, their default)
      "linux", "unix", "i386"};
  return macros;
}

// Prefixes the C standard reserves for macros its headers may add ("future library directions":
// E[0-9A-Z], FE_, LC_, SIG, SIG_, PRI, SCN, INT*_MAX/_MIN/_C, TIME_) and the families of <cfloat>
// (FLT_, DBL_, LDBL_) and POSIX <math.h> (M_PI, M_E, ...). Empty when `id` has none.
std::string ReservedMacroFamily(const std::string& id) {
  const auto starts = [&](const char* p) { return id.rfind(p, 0) == 0; };
  const auto upper = [](char c) { return c >= 'A' && c <= 'Z'; };
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  const auto ends = [&](const char* s) {
    const std::string t = s;
    return id.size() >= t.size() && id.compare(id.size() - t.size(), t.size(), t) == 0;
  };
  if (id.size() >= 2 && id[0] == 'E' && (upper(id[1]) || digit(id[1])))
    return "E followed by a digit or capital (<cerrno>'s error numbers)";
  for (const char* p : {"FE_", "LC_", "SIG_", "TIME_", "FLT_", "DBL_", "LDBL_", "M_", "HION_"}) {
    if (starts(p) && id.size() > std::string(p).size()) {
      if (std::string(p) == "HION_") return "HION_ (the generated headers' include guards)";
      return std::string(p) + " (macros of the standard library or POSIX <math.h>)";
    }
  }
  if (starts("SIG") && id.size() > 3 && upper(id[3])) return "SIG and a capital (<csignal>)";
  if (starts("FP_") && id.size() > 3 && upper(id[3])) return "FP_ and a capital (<cmath>)";
  for (const char* p : {"HUGE_VAL", "SNAN"})
    if (starts(p)) return std::string(p) + " and a type's suffix (<cmath>)";
  if (ends("_WIDTH") && std::all_of(id.begin(), id.end(), [&](char c) { return upper(c) || digit(c) || c == '_'; }))
    return "a capital name ending in _WIDTH (<cstdint>, <climits>)";
  if ((starts("PRI") || starts("SCN")) && id.size() > 3 && (id[3] == 'X' || (id[3] >= 'a' && id[3] <= 'z')))
    return "PRI or SCN and a lower-case letter (<cinttypes>)";
  if ((starts("INT") || starts("UINT")) && (ends("_MAX") || ends("_MIN") || ends("_C")))
    return "INT or UINT with _MAX, _MIN or _C (<cstdint>)";
  return "";
}

// Names the generated header declares in its own namespace (and `detail`, its namespace of
// helpers): a component of the same name would be shadowed by them inside the header.
bool GeneratedName(const std::string& id) {
  static const std::set<std::string> names = {
      "Scalar", "Output", "Evaluate", "Plan", "Model", "Horizon", "Distribution",
      "NamedConstant", "StateGenerator", "CostateGenerator", "detail"};
  return names.count(id) != 0 ||
         (id.size() >= 2 && id[0] == 'k' && id[1] >= 'A' && id[1] <= 'Z');  // kStates, ...
}

// The namespaces of hion::: the runtime's (hion::internal) and the host libraries'. Every other
// name the runtime declares in hion is CamelCase or kConstant.
const std::set<std::string>& HionNamespaces() {
  static const std::set<std::string> names = {
      "internal", "detail", "model", "train", "codegen", "sim", "baselines", "experiments",
      "cli", "ocp", "systems", "hion"};
  return names;
}

bool ValidIdentifier(const std::string& id, const std::string& whole, std::string* error) {
  const auto fail = [&](const std::string& why) {
    *error = "--namespace: '" + CommentSafe(whole) + "' is not a valid namespace name: " + why;
    return false;
  };
  if (id.empty()) return fail("empty identifier");
  for (std::size_t i = 0; i < id.size(); ++i) {
    const char c = id[i];
    const bool letter = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    const bool digit = c >= '0' && c <= '9';
    if (i == 0 && digit) return fail("'" + id + "' starts with a digit");
    if (!letter && !digit) {
      const auto u = static_cast<unsigned char>(c);
      std::string shown = (u >= 0x20 && u < 0x7f) ? std::string(1, c) : "byte " + Str(u);
      return fail("character '" + shown + "' is not allowed in a C++ identifier (letters, digits, _)");
    }
  }
  if (id.size() > kMaxComponentLength)
    return fail("'" + id.substr(0, 16) + "...' has " + Str(static_cast<long long>(id.size())) +
                " characters; at most " + Str(kMaxComponentLength) + " per identifier");
  if (Keywords().count(id) != 0) return fail("'" + id + "' is a C++ keyword");
  if (id.find("__") != std::string::npos || (id.size() >= 2 && id[0] == '_' && id[1] >= 'A' &&
                                             id[1] <= 'Z'))
    return fail("'" + id + "' is reserved for the implementation (contains __ or starts with _ "
                "and a capital letter)");
  if (id[0] == '_') return fail("'" + id + "' starts with _ (reserved in the global namespace)");
  if (StandardMacros().count(id) != 0)
    return fail("'" + id + "' is a macro of the standard library or the compiler (it would be "
                "expanded in the header)");
  if (const std::string family = ReservedMacroFamily(id); !family.empty())
    return fail("'" + id + "' is in a family of names reserved for macros: " + family);
  if (id == "std") return fail("'std' is the standard library's namespace");
  if (GeneratedName(id))
    return fail("'" + id + "' is a name the generated header declares in its namespace (Scalar, "
                "Output, Evaluate, detail, kStates and the other k-constants, ...)");
  return true;
}

}  // namespace

bool ValidateNamespace(const std::string& name, std::string* error) {
  std::string scratch;
  if (error == nullptr) error = &scratch;
  if (name.empty()) {
    *error = "--namespace: the name is empty";
    return false;
  }
  std::size_t start = 0;
  std::vector<std::string> parts;
  for (;;) {
    const std::size_t sep = name.find("::", start);
    parts.push_back(name.substr(start, sep == std::string::npos ? std::string::npos : sep - start));
    if (sep == std::string::npos) break;
    start = sep + 2;
    if (parts.size() > kMaxComponents) break;  // the message below; no need to split further
  }
  const std::string shown = "--namespace: '" + CommentSafe(name.substr(0, 64)) +
                            (name.size() > 64 ? "...'" : "'");
  if (parts.size() > kMaxComponents) {
    *error = shown + " nests more than " + Str(kMaxComponents) + " namespaces";
    return false;
  }
  if (name.size() > kMaxNameLength) {
    *error = shown + " has " + Str(static_cast<long long>(name.size())) + " characters; at most " +
             Str(kMaxNameLength);
    return false;
  }
  for (const std::string& part : parts)
    if (!ValidIdentifier(part, name, error)) return false;
  const std::string& first = parts.front();
  const bool std_digits = first.size() > 3 && first.compare(0, 3, "std") == 0 &&
                          std::all_of(first.begin() + 3, first.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (first == "posix" || std_digits) {
    *error = "--namespace: '" + name + "' is reserved for the standard library (posix, and std "
             "followed by digits)";
    return false;
  }
  if (first == "main") {
    *error = "--namespace: '" + name + "' is not a valid namespace name: 'main' is the program's "
             "own function at global scope (a namespace of that name breaks every program that "
             "includes the header)";
    return false;
  }
  if (const std::string where = GlobalLibraryName(first); !where.empty()) {
    *error = "--namespace: '" + name + "' is not a valid namespace name: '" + first +
             "' is a function or type the C library declares at global scope (" + where + ")";
    return false;
  }
  if (parts.front() == "hion") {
    if (parts.size() == 1) {
      *error = "--namespace: 'hion' is the runtime's namespace; the generated names (Scalar, "
               "Output, Evaluate, detail, ...) could clash with it (use e.g. hion_controller or "
               "hion::controllers)";
      return false;
    }
    const std::string& inner = parts[1];
    const bool lower = std::none_of(inner.begin(), inner.end(), [](char c) { return c >= 'A' && c <= 'Z'; });
    if (!lower || HionNamespaces().count(inner) != 0) {
      *error = "--namespace: '" + name + "' is not a valid namespace name: hion::" + inner +
               " could be a name of the runtime or of Hion's libraries (in hion, use a new "
               "lower-case name such as hion::controllers)";
      return false;
    }
  }
  return true;
}

}  // namespace hion::codegen
