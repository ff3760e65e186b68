// Hion codegen — the names a namespace cannot take at global scope because the C library
// declares them there (global_names.h).
//
// The generated header includes <array>, <cmath>, <cstddef>, <cstdint> and <cstring>; the
// runtime it runs with (hion/receding_controller.h, the systems) adds <limits>, <type_traits>
// and <utility>. Those reach the C library's <math.h>, <stdlib.h>, <string.h> (and, on glibc,
// <strings.h>, <sys/types.h>, <sys/select.h>), which declare functions, objects and types at
// global scope, where `namespace NAME` must not meet them. The lists below are what glibc (in
// GNU mode, the compilers' default) and newlib (arm-none-eabi) declare there, less what a rule
// below covers; tests/codegen/namespace_globals_test.py asks g++, clang++ and arm-none-eabi-g++
// which names break a header after exactly those includes and fails on any that is accepted,
// so a C library that grows a name shows up there.
#include "global_names.h"

#include <set>
#include <string>

namespace hion::codegen {
namespace {

bool EndsWith(const std::string& s, const std::string& end) {
  return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}

// <math.h>'s functions: each is declared for every floating type too, with the type's suffix.
const std::set<std::string>& MathFunctions() {
  static const std::set<std::string> names = {
      "acos", "acosh", "asin", "asinh", "atan", "atan2", "atanh", "canonicalize", "cbrt", "ceil",
      "copysign", "cos", "cosh", "drem", "erf", "erfc", "exp", "exp10", "exp2", "expm1", "fabs",
      "fadd", "fdim", "fdiv", "ffma", "finite", "floor", "fma", "fmax", "fmaximum", "fmaximum_mag",
      "fmaximum_mag_num", "fmaximum_num", "fmaxmag", "fmin", "fminimum", "fminimum_mag",
      "fminimum_mag_num", "fminimum_num", "fminmag", "fmod", "fmul", "frexp", "fromfp", "fromfpx",
      "fsqrt", "fsub", "gamma", "getpayload", "hypot", "ilogb", "infinity", "j0", "j1", "jn",
      "ldexp", "lgamma", "llogb", "llrint", "llround", "log", "log10", "log1p", "log2", "logb",
      "lrint", "lround", "modf", "nan", "nearbyint", "nextafter", "nextdown", "nexttoward",
      "nextup", "pow", "remainder", "remquo", "rint", "round", "roundeven", "scalb", "scalbln",
      "scalbn", "setpayload", "setpayloadsig", "significand", "sin", "sincos", "sinh", "sqrt",
      "tan", "tanh", "tgamma", "totalorder", "totalordermag", "trunc", "ufromfp", "ufromfpx", "y0",
      "y1", "yn",
  };
  return names;
}

// The other functions, objects and types of those headers (the variants _r, _l and _unlocked
// are matched by rule; so are the *_t types and ISO/IEC TS 18661's narrowing functions).
const std::set<std::string>& LibraryNames() {
  static const std::set<std::string> names = {
      "a64l", "abort", "abs", "aligned_alloc", "alloca", "arc4random", "arc4random_buf",
      "arc4random_uniform", "at_quick_exit", "atexit", "atof", "atoff", "atoi", "atol", "atoll",
      "basename", "bcmp", "bcopy", "bsearch", "bzero", "calloc", "canonicalize_file_name", "cfree",
      "clearenv", "div", "drand48", "drand48_data", "ecvt", "erand48", "exit", "explicit_bzero",
      "fcvt", "fd_mask", "fd_set", "ffs", "ffsl", "ffsll", "fls", "flsl", "flsll", "free",
      "gamma_r", "gcvt", "getenv", "getloadavg", "getpt", "getsubopt", "grantpt", "index",
      "initstate", "iscanonical", "iseqsig", "isinff", "isinfl", "isnanf", "isnanl", "issignaling",
      "iszero", "itoa", "jrand48", "l64a", "labs", "lcong48", "ldiv", "lgamma_r", "llabs", "lldiv",
      "lrand48", "malloc", "mblen", "mbstowcs", "mbtowc", "memccpy", "memchr", "memcmp", "memcpy",
      "memfrob", "memmem", "memmove", "mempcpy", "memrchr", "memset", "mkdtemp", "mkostemp",
      "mkostemp64", "mkostemps", "mkostemps64", "mkstemp", "mkstemp64", "mkstemps", "mkstemps64",
      "mktemp", "mrand48", "nrand48", "on_exit", "pselect", "ptsname", "putenv", "qecvt", "qfcvt",
      "qgcvt", "qsort", "quick_exit", "rand", "random", "random_data", "rawmemchr", "realloc",
      "reallocarray", "reallocf", "realpath", "rindex", "rpmatch", "secure_getenv", "seed48",
      "select", "setenv", "setstate", "sigabbrev_np", "sigdescr_np", "signgam", "srand", "srand48",
      "srandom", "stpcpy", "stpncpy", "strcasecmp", "strcasestr", "strcat", "strchr", "strchrnul",
      "strcmp", "strcoll", "strcpy", "strcspn", "strdup", "strerror", "strerrordesc_np",
      "strerrorname_np", "strfromd", "strfromf", "strfromf128", "strfromf32", "strfromf32x",
      "strfromf64", "strfromf64x", "strfroml", "strfry", "strlcat", "strlcpy", "strlen", "strlwr",
      "strncasecmp", "strncat", "strncmp", "strncpy", "strndup", "strnlen", "strnstr", "strpbrk",
      "strrchr", "strsep", "strsignal", "strspn", "strstr", "strtod", "strtof", "strtof128",
      "strtof32", "strtof32x", "strtof64", "strtof64x", "strtok", "strtol", "strtold", "strtoll",
      "strtoq", "strtoul", "strtoull", "strtouq", "strupr", "strverscmp", "strxfrm", "suboptarg",
      "system", "timespec", "timeval", "timingsafe_bcmp", "timingsafe_memcmp", "u_char", "u_int",
      "u_long", "u_short", "uint", "ulong", "unlockpt", "unsetenv", "ushort", "utoa", "valloc",
      "wcstombs", "wctomb",
  };
  return names;
}

// f32addf64, f64xsqrtf128, daddl, ...: the narrowing operations of ISO/IEC TS 18661-3.
bool NarrowingFunction(const std::string& id) {
  static const char* const kOperations[] = {"add", "sub", "mul", "div", "fma", "sqrt"};
  static const char* const kTypes[] = {"f16", "f32", "f64", "f128", "f16x", "f32x", "f64x", "f128x"};
  for (const char* op : kOperations) {
    if (id == std::string("d") + op + "l") return true;
    for (const char* from : kTypes)
      for (const char* to : kTypes)
        if (id == std::string(from) + op + to) return true;
  }
  return false;
}

}  // namespace

std::string GlobalLibraryName(const std::string& id) {
  if (EndsWith(id, "_t")) return "POSIX reserves the names ending in _t for them";
  for (const char* prefix : {"pthread_", "PTHREAD_", "posix_", "POSIX_"})
    if (id.rfind(prefix, 0) == 0) return std::string("POSIX reserves the prefix ") + prefix;
  const std::string headers = "<cmath>, <cstring>, <cstdlib>";
  if (NarrowingFunction(id)) return headers;
  for (const std::string suffix : {"", "f", "l", "f16", "f32", "f64", "f128", "f32x", "f64x",
                                   "f128x", "d32", "d64", "d128"}) {
    std::string base = id;
    if (EndsWith(base, "_r")) base.resize(base.size() - 2);
    if (EndsWith(base, suffix) && MathFunctions().count(base.substr(0, base.size() - suffix.size())))
      return headers;
  }
  if (LibraryNames().count(id)) return headers;
  for (const std::string variant : {"_r", "_l", "_unlocked"})
    if (EndsWith(id, variant) && LibraryNames().count(id.substr(0, id.size() - variant.size())))
      return headers;
  return "";
}

}  // namespace hion::codegen
