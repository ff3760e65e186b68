# hion::model: JSON text and the shared reader, the config and weights formats, the file helpers
# (format_fixtures.h: what the format tests share).
set_property(DIRECTORY PROPERTY LABELS model)  # ctest -L model (tests/README.md)
foreach(t json_reader_test config_format_test weights_format_test files_test)
  hion_add_test(${t} hion::model GTest::gmock)
endforeach()
target_compile_definitions(weights_format_test PRIVATE HION_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")

# Outputs written all or none, without following planted links, permissions kept (issue #14).
hion_add_test(atomic_outputs_test hion::model GTest::gmock)
target_compile_definitions(atomic_outputs_test PRIVATE HION_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}")

# Resources checked before work: the memory limit and documents too large to parse (issue #14).
hion_add_test(resources_test hion::model)
