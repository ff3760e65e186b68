# Makes a generated controller header count its floating-point operations:
#
#   cmake -DIN=gen.hpp -DOUT=gen_counting.hpp -DNAMESPACE=gen -P counting_header.cmake
#
# The generated header is not templated on its scalar (`using Scalar = float;`), so this copies
# it with these textual changes and nothing else, keeping the generated arithmetic as it is:
#   - `using Scalar = float|double;`  ->  `using Scalar = ::hion::bench::CountingScalar;`
#     (bench/include/hion/bench/flop_counter.h, included first);
#   - in float headers, every other `float` -> Scalar too (code the header writes in float, such
#     as an exp without libm, is counted like the rest);
#   - `std::exp(`, `std::fabs(`, ... -> unqualified calls, found by argument-dependent lookup;
#   - the namespace NAMESPACE and the include guard get a `_counting` suffix, so the counting
#     copy and the original can live in one program.
# It fails when a change finds nothing to change, so a generator update cannot silently leave
# a float in the counting copy.
cmake_minimum_required(VERSION 3.25)
foreach(v IN ITEMS IN OUT NAMESPACE)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "counting_header.cmake: -D${v}=... is required")
  endif()
endforeach()
file(READ "${IN}" text)

string(REGEX MATCHALL "using Scalar = (float|double)" found "${text}")  # no ";": a list separator
list(LENGTH found n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "counting_header.cmake: ${IN}: expected one 'using Scalar = float|double;', found ${n}")
endif()
string(REGEX MATCH "using Scalar = (float|double)" scalar_line "${text}")
string(REGEX REPLACE "using Scalar = (float|double);" "using Scalar = ::hion::bench::CountingScalar;" text "${text}")
# Code a float header writes in `float` itself (e.g. an exp without libm) is arithmetic of the
# header too: every remaining `float` becomes Scalar, so that it is counted as well. (Double
# headers keep `double`: there it only types metadata, not arithmetic.)
if(scalar_line MATCHES "float")
  string(REGEX REPLACE "([^A-Za-z0-9_])float([^A-Za-z0-9_])" "\\1Scalar\\2" text "${text}")
  string(REGEX REPLACE "([^A-Za-z0-9_])float([^A-Za-z0-9_])" "\\1Scalar\\2" text "${text}")  # adjacent ones
endif()

string(REGEX REPLACE "std::(exp|expm1|log|log1p|tanh|sqrt|sin|cos|pow|fabs|abs|atan2)\\(" "\\1(" text "${text}")
if(text MATCHES "std::[a-z0-9_]+\\(")
  string(REGEX MATCH "std::[a-z0-9_]+\\(" call "${text}")
  if(NOT call MATCHES "^std::(array|size_t)")
    message(FATAL_ERROR "counting_header.cmake: ${IN}: a call the counting scalar does not provide: ${call}")
  endif()
endif()

string(REGEX MATCHALL "#(ifndef|define) HION_GENERATED_" guards "${text}")
list(LENGTH guards n)
if(NOT n EQUAL 2)
  message(FATAL_ERROR "counting_header.cmake: ${IN}: include guard not found")
endif()
string(REGEX REPLACE "#(ifndef|define) HION_GENERATED_" "#\\1 HION_COUNTING_GENERATED_" text "${text}")

# The namespace as a whole identifier (delimited by characters that cannot be in one).
set(before "${text}")
string(REGEX REPLACE "([^A-Za-z0-9_])${NAMESPACE}([^A-Za-z0-9_])" "\\1${NAMESPACE}_counting\\2" text "${text}")
if(text STREQUAL before)
  message(FATAL_ERROR "counting_header.cmake: ${IN}: namespace ${NAMESPACE} not found")
endif()

set(text "// Counting copy of ${IN} made by bench/cmake/counting_header.cmake: same arithmetic,\n// on hion::bench::CountingScalar. Do not edit.\n#include \"hion/bench/flop_counter.h\"\n${text}")
file(WRITE "${OUT}.tmp" "${text}")
file(RENAME "${OUT}.tmp" "${OUT}")
