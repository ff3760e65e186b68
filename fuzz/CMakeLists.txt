# Fuzzing (issue #6; fuzz/README.md, scripts/fuzz.sh).
#
# The targets are fuzz_<name>.cpp, each one LLVMFuzzerTestOneInput:
#   weights  the weights-file reader (ParseJsonText + ParseWeightsFile)
#   config   the training-config reader (ParseJsonText + ParseTrainingConfig)
#   codegen  hion-codegen's input path (weights text -> ParseWeightsFile -> GenerateHeader)
#
# With the tests (any compiler): fuzz_regressions, the same sources with their entries renamed and
# a main() that replays files, runs the seed corpus (corpus/<name>/) and every saved crash input
# (regressions/<name>/) as the CTest tests fuzz_regressions_<name>.
#
# With HION_FUZZ=ON (clang only, checked at the top level): the libFuzzer binaries fuzz_<name>,
# built with -fsanitize=fuzzer,address,undefined. The code under test (the model's formats and the
# generator) is compiled here, into hion_fuzz_parsers, with the same instrumentation (the regular
# hion::model and hion::codegen_library are not instrumented).
set(HION_FUZZ_TARGETS weights config codegen)

if(HION_BUILD_TESTS AND TARGET hion::codegen_library)
  add_executable(fuzz_regressions replay_main.cpp)
  target_compile_options(fuzz_regressions PRIVATE -Wall -Wextra)
  foreach(name IN LISTS HION_FUZZ_TARGETS)
    string(SUBSTRING ${name} 0 1 _first)
    string(TOUPPER ${_first} _first)
    string(SUBSTRING ${name} 1 -1 _rest)
    add_library(fuzz_${name}_replay OBJECT fuzz_${name}.cpp)
    target_compile_definitions(fuzz_${name}_replay PRIVATE HION_FUZZ_ENTRY=HionFuzz${_first}${_rest})
    target_link_libraries(fuzz_${name}_replay PRIVATE hion::codegen_library)
    target_compile_options(fuzz_${name}_replay PRIVATE -Wall -Wextra)
    target_link_libraries(fuzz_regressions PRIVATE fuzz_${name}_replay)
    add_test(NAME fuzz_regressions_${name}
             COMMAND fuzz_regressions ${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                     ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    set_tests_properties(fuzz_regressions_${name} PROPERTIES LABELS fuzz TIMEOUT 120)
  endforeach()
  target_link_libraries(fuzz_regressions PRIVATE hion::codegen_library)
endif()

if(HION_FUZZ)
  find_package(nlohmann_json 3.11 REQUIRED)
  # -UNDEBUG: assertions (nlohmann's, Eigen's) stay on in every build type.
  set(_fuzz_compile -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer -g -UNDEBUG)
  add_library(hion_fuzz_parsers STATIC
    ${PROJECT_SOURCE_DIR}/model/src/formats.cpp
    ${PROJECT_SOURCE_DIR}/codegen/src/generator.cpp
    ${PROJECT_SOURCE_DIR}/codegen/src/expression.cpp)
  target_include_directories(hion_fuzz_parsers PUBLIC
    ${PROJECT_SOURCE_DIR}/model/include ${PROJECT_SOURCE_DIR}/codegen/include)
  target_link_libraries(hion_fuzz_parsers PUBLIC hion::runtime nlohmann_json::nlohmann_json)
  target_compile_options(hion_fuzz_parsers PUBLIC ${_fuzz_compile})
  foreach(name IN LISTS HION_FUZZ_TARGETS)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE hion_fuzz_parsers)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_compile_options(fuzz_${name} PRIVATE -Wall -Wextra)
  endforeach()
  list(TRANSFORM HION_FUZZ_TARGETS PREPEND fuzz_ OUTPUT_VARIABLE _binaries)
  add_custom_target(fuzz_all)  # what scripts/fuzz.sh builds
  add_dependencies(fuzz_all ${_binaries})
endif()
