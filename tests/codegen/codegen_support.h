// What the code generator's tests share (generated_model_test.cpp, generator_test.cpp,
// codegen_cli_test.cpp, built together as codegen_test and codegen_cortex_m_test: see
// CMakeLists.txt): the weights fixtures written at build time, and reading files.
#ifndef HION_TESTS_CODEGEN_CODEGEN_SUPPORT_H_
#define HION_TESTS_CODEGEN_CODEGEN_SUPPORT_H_

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hion/model/formats.h"

namespace hion::codegen_test {

/// The folder of the random-weight fixtures (di.json, vdp.json, pend.json, ...).
inline const std::string kFixtures = HION_CODEGEN_FIXTURES;

/// The weights file at `path`; a file that does not load fails the test.
inline model::WeightsFile LoadPath(const std::string& path) {
  model::WeightsFile w;
  std::string error;
  EXPECT_TRUE(model::LoadWeightsFile(path, &w, &error)) << error;
  return w;
}
/// The fixture `name` (kFixtures).
inline model::WeightsFile Load(const std::string& name) { return LoadPath(kFixtures + "/" + name); }

/// The bytes of the file at `path` ("" when it cannot be read).
inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace hion::codegen_test

// What the test files use unqualified: they are written inside this (per translation unit)
// anonymous namespace too.
namespace hion {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using codegen_test::kFixtures;
using codegen_test::Load;
using codegen_test::LoadPath;
using codegen_test::ReadText;

}  // namespace
}  // namespace hion

#endif  // HION_TESTS_CODEGEN_CODEGEN_SUPPORT_H_
