# Benchmarks (Google Benchmark) and the FLOP counter. Not part of the test suite: timings are
# reported, never asserted. Every target here is EXCLUDE_FROM_ALL, so the default build (and
# scripts/test.sh) does not pay for them; `cmake --build <dir> --target hion_bench` builds them
# all, and bench/run.sh builds and runs them (bench/README.md).
find_package(benchmark REQUIRED)

add_library(hion_bench_support INTERFACE)
target_include_directories(hion_bench_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The tools find weights/vdp-compare.json in the source tree they were built from (below) and
# parse their command lines with hion::cli (--help, --version).
target_link_libraries(hion_bench_support INTERFACE hion::trainer hion::cli)

# ---- generated headers of vdp-compare: every variant of bench/include/hion/bench/variants.h ----
# and a counting copy of each (bench/cmake/counting_header.cmake) for hion-flop-count.
set(_vdp_weights ${PROJECT_SOURCE_DIR}/weights/vdp-compare.json)
# The host form for the benchmarks and hion-flop-count; the counting copies also in the
# cortex-m form (counting-cortex-m/, the same names) for hion-flop-count-cortex-m.
add_library(hion_bench_generated INTERFACE)
set(_counting_headers)
foreach(_form IN ITEMS host cortex-m)
  if(_form STREQUAL "host")
    set(_counting_dir ${CMAKE_CURRENT_BINARY_DIR}/counting)
    set(_library hion_bench_counting)
    set(_suffix "")
  else()
    set(_counting_dir ${CMAKE_CURRENT_BINARY_DIR}/counting-cortex-m)
    set(_library hion_bench_counting_cortex_m)
    set(_suffix _cortex_m)
  endif()
  add_library(${_library} INTERFACE)
  target_include_directories(${_library} INTERFACE ${_counting_dir})
  add_dependencies(${_library} hion_bench_counting_headers)
  foreach(_variant IN ITEMS k2 k2_costate k3 k3_costate)
    set(_args)
    if(_variant MATCHES "^k3")
      list(APPEND _args DERIVATIVES 3)
    endif()
    if(_variant MATCHES "costate")
      list(APPEND _args COSTATE)
    endif()
    foreach(_scalar IN ITEMS double float)
      string(SUBSTRING ${_scalar} 0 1 _s)
      set(_namespace bench_vdp_${_variant}_${_s})
      set(_target ${_namespace}${_suffix})
      hion_add_controller(${_target} WEIGHTS ${_vdp_weights} SCALAR ${_scalar} ${_args}
                          NAMESPACE ${_namespace} HEADER ${_namespace}.hpp TARGET_FORM ${_form})
      if(_form STREQUAL "host")
        target_link_libraries(hion_bench_generated INTERFACE ${_target})
      endif()
      get_target_property(_header ${_target} HION_CONTROLLER_HEADER)
      set(_counting ${_counting_dir}/${_namespace}_counting.hpp)
      add_custom_command(
        OUTPUT ${_counting}
        COMMAND ${CMAKE_COMMAND} -E make_directory ${_counting_dir}
        COMMAND ${CMAKE_COMMAND} -DIN=${_header} -DOUT=${_counting} -DNAMESPACE=${_namespace}
                -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/counting_header.cmake
        DEPENDS ${_header} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/counting_header.cmake
        COMMENT "counting copy of ${_target} (${_form} form)"
        VERBATIM)
      list(APPEND _counting_headers ${_counting})
    endforeach()
  endforeach()
endforeach()
add_custom_target(hion_bench_counting_headers DEPENDS ${_counting_headers})

# ---- targets -------------------------------------------------------------------------------
add_executable(jacobian_bench EXCLUDE_FROM_ALL jacobian_bench.cpp)
target_link_libraries(jacobian_bench PRIVATE hion::trainer benchmark::benchmark)

add_executable(hion-flop-count EXCLUDE_FROM_ALL flop_count.cpp)
target_link_libraries(hion-flop-count PRIVATE hion_bench_support hion_bench_counting)
# The same counts for the generated headers' Cortex-M form (blocked rows, no padding to SIMD
# widths), which the firmware runs: bench/cortex-m/run.sh divides instructions by these.
add_executable(hion-flop-count-cortex-m EXCLUDE_FROM_ALL flop_count.cpp)
target_link_libraries(hion-flop-count-cortex-m PRIVATE hion_bench_support
                      hion_bench_counting_cortex_m)

add_executable(inference_bench EXCLUDE_FROM_ALL inference_bench.cpp)
target_link_libraries(inference_bench PRIVATE hion_bench_support hion_bench_generated
                      hion_bench_counting benchmark::benchmark)

add_executable(hion-eval-loop EXCLUDE_FROM_ALL eval_loop.cpp)
target_link_libraries(hion-eval-loop PRIVATE hion_bench_support hion_bench_generated)

add_executable(hion-normal-equations EXCLUDE_FROM_ALL normal_equations.cpp)
target_link_libraries(hion-normal-equations PRIVATE hion_bench_support)

add_executable(hion-lm-iteration EXCLUDE_FROM_ALL lm_iteration.cpp)
target_link_libraries(hion-lm-iteration PRIVATE hion_bench_support)

# The largest input each reader accepts, its peak memory and time (docs/rejected-inputs.md).
add_executable(hion-reader-limits EXCLUDE_FROM_ALL reader_limits.cpp)
target_link_libraries(hion-reader-limits PRIVATE hion::experiments hion::trainer hion::cli)

# Their default weights and config: weights/ of the source tree they are built from, recorded
# relative to each executable (no path built in, no directory above them searched).
foreach(_tool hion-flop-count hion-flop-count-cortex-m inference_bench hion-eval-loop
              hion-normal-equations hion-lm-iteration)
  hion_record_locations(${_tool})
endforeach()

add_custom_target(hion_bench)
add_dependencies(hion_bench jacobian_bench hion-flop-count hion-flop-count-cortex-m inference_bench hion-eval-loop
                 hion-lm-iteration hion-normal-equations hion-reader-limits)

# Cortex-M benchmark: bench/cortex-m is a cross project (bench/cortex-m/run.sh builds and runs
# it); its host side adds nothing unless -DHION_BENCH_CORTEX_M_TESTS=ON (bench/README.md).
add_subdirectory(cortex-m)
