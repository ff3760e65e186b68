# Issue #14 class 7: every class of name `hion-codegen --namespace` accepts gives a header that
# compiles next to the standard headers (their macros included) and the whole Hion runtime, in
# GNU and strict ISO modes; and the names of each class it rejects really break such a header
# (a namespace of that name, after the same includes, does not compile), so the rejections are
# not arbitrary. The rejection messages are checked by codegen_namespace_test.
#
#   cmake -DCODEGEN=<hion-codegen> -DCXX=<c++ compiler> -DWEIGHTS=<weights.json>
#         -DRUNTIME_INCLUDE=<runtime/include> -DEIGEN_INCLUDE=<eigen3> -DWORK=<scratch dir>
#         [-DCLANGXX=<clang++>] -P codegen_namespace_compile.cmake
cmake_minimum_required(VERSION 3.25)

# One name per accepted class, and names next to the rejected ones.
set(long63 "a23456789012345678901234567890123456789012345678901234567890123")
set(deep16 "n000000000000")
foreach(i RANGE 10 24)
  string(APPEND deep16 "::n00000000${i}_")
endforeach()
string(LENGTH "${deep16}" deep16_length)
if(deep16_length GREATER 255)
  message(FATAL_ERROR "the 16-level name has ${deep16_length} characters; the limit is 255")
endif()
set(accepted
  ctrl                        # one identifier
  a::b::c                     # nested
  My_Ctrl2                    # capitals, digits, underscores
  x_                          # a trailing underscore
  ${long63}                   # the longest identifier (63 characters)
  ${deep16}                   # 16 levels of 13 characters
  hion::controllers           # a new lower-case namespace inside the runtime's
  a::hion                     # hion below the top level
  Nan nul eof m_pi Assert     # the macros' names in another case
  e Eb Sig SIGa               # E, SIG not followed by a capital or digit
  Linux i386x                 # near the compilers' predefined macros
  Exp a::exp a::size_t        # C library names below the top level
  class_ int8 kalman          # near keywords, <cstdint> types and the k-constants
  a::std_ stdx                # near std
  E a_b a::b a_Nb             # one guard each: e/E, a_b/a::b/a_Nb once gave the same guard
  mains systems state a::main # near main and the C library's global names (issue #27)
)

# A translation unit with every standard header whose macros a name could meet, then the runtime.
set(prelude "")
foreach(h cassert cerrno cfloat cinttypes climits clocale cmath csetjmp csignal cstdarg cstddef
          cstdint cstdio cstdlib cstring ctime cwchar cfenv math.h string.h stdint.h stddef.h)
  string(APPEND prelude "#include <${h}>\n")
endforeach()
set(standard_prelude "${prelude}")  # the rejected names are shown to break with these alone
file(GLOB runtime_headers RELATIVE "${RUNTIME_INCLUDE}" "${RUNTIME_INCLUDE}/hion/*.h")
list(SORT runtime_headers)
foreach(h ${runtime_headers})
  string(APPEND prelude "#include \"${h}\"\n")
endforeach()

file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(tu "${prelude}")
set(uses "")
set(index 0)
foreach(ns ${accepted})
  math(EXPR index "${index} + 1")
  set(header "${WORK}/h${index}.hpp")
  execute_process(COMMAND "${CODEGEN}" "${WEIGHTS}" -o "${header}" --namespace "${ns}"
                  RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "hion-codegen --namespace '${ns}' was refused (${rc}): ${err}")
  endif()
  string(APPEND tu "#include \"h${index}.hpp\"\n")
  string(APPEND uses "  (void)&${ns}::Evaluate; (void)${ns}::kStates;\n")
endforeach()
file(WRITE "${WORK}/accepted.cpp" "${tu}\nint main() {\n${uses}  return 0;\n}\n")

set(compilers "${CXX}")
if(CLANGXX)
  list(APPEND compilers "${CLANGXX}")
endif()
foreach(compiler ${compilers})
  foreach(mode "-std=gnu++17" "-std=c++17" "-std=c++20")
    execute_process(COMMAND "${compiler}" ${mode} -fsyntax-only -Wall -Wextra -Werror -fno-exceptions
                            -fno-rtti -I "${RUNTIME_INCLUDE}" -isystem "${EIGEN_INCLUDE}" -I "${WORK}"
                            "${WORK}/accepted.cpp"
                    RESULT_VARIABLE rc ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "the headers of the accepted namespaces do not compile (${compiler} ${mode}):\n${err}")
    endif()
  endforeach()
endforeach()
list(LENGTH accepted count)
message("${count} accepted namespaces: their headers compile together (${compilers}; gnu++17, c++17, c++20)")

# One name per rejected class that can be shown to break: a namespace of that name using std::,
# as the header does, after the same includes, must fail to compile (in GNU mode, the compilers'
# default). Not shown here, rejected by policy: function-like macros (assert, offsetof: only
# `NAME(` expands), std::x and hion (they compile, but belong to others), generated names.
set(breaking
  class                       # keyword
  NULL NAN M_PI EOF errno stdout   # standard and POSIX macros
  linux unix                  # predefined by the compiler in GNU mode
  EDOM SIGINT PRId64 INT32_MAX FLT_MAX     # the reserved macro families
  exp size_t memcpy sqrtf     # C library names at global scope
  a::std                      # std below the top level hides ::std from the header
)
foreach(ns ${breaking})
  file(WRITE "${WORK}/rejected.cpp" "${standard_prelude}\nnamespace ${ns} { inline std::size_t x = 0; }\nint main() { return static_cast<int>(${ns}::x); }\n")
  execute_process(COMMAND "${CXX}" -std=gnu++17 -fsyntax-only -I "${RUNTIME_INCLUDE}" -isystem "${EIGEN_INCLUDE}"
                          "${WORK}/rejected.cpp"
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(rc EQUAL 0)
    message(FATAL_ERROR "namespace '${ns}' compiles: its rejection is not needed (or the test is wrong)")
  endif()
  execute_process(COMMAND "${CODEGEN}" "${WEIGHTS}" -o "${WORK}/r.hpp" --namespace "${ns}"
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT rc EQUAL 2 OR NOT err MATCHES "--namespace: '")
    message(FATAL_ERROR "hion-codegen --namespace '${ns}' was not refused with a message (${rc}): ${err}")
  endif()
endforeach()
list(LENGTH breaking count)
message("${count} rejected namespaces break a header and are refused")
