# hion::model: JSON text and the shared reader, the config and weights formats, the file helpers
# (format_fixtures.h: what the format tests share).
set_property(DIRECTORY PROPERTY LABELS model)  # ctest -L model (tests/README.md)
foreach(t json_reader_test config_format_test weights_format_test files_test)
  hion_add_test(${t} hion::model GTest::gmock)
endforeach()
# docs/formats.md's examples (not found through __FILE__, which a compiler cache or
# -ffile-prefix-map may make relative).
target_compile_definitions(weights_format_test PRIVATE HION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Outputs written all or none, without following planted links, permissions kept (issue #14)
# and taken from nothing planted (issue #27).
hion_add_test(atomic_outputs_test hion::model GTest::gmock)
target_compile_definitions(atomic_outputs_test PRIVATE HION_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}")

# Where tools find what Hion ships: the recorded directory only, files no other user controls;
# paths with a NUL byte refused (issue #27).
hion_add_test(shipped_files_test hion::model GTest::gmock)
target_compile_definitions(shipped_files_test PRIVATE HION_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}")

# Resources checked before work: the memory limit and documents too large to parse (issue #14).
hion_add_test(resources_test hion::model)
