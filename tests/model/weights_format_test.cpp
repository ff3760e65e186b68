// Tests of the weights-file format (model/include/hion/model/formats.h, docs/formats.md): round
// trips, every rejected weights file, and the examples of docs/formats.md (configs and weights
// files), which must be accepted as they are.
//
// Oracles: bit patterns and byte equality for re-serialisation, docs/formats.md itself.
#include "hion/model/formats.h"

#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "hion/systems/double_integrator.h"
#include "hion/tmano.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "format_fixtures.h"

namespace hion::model::format_test {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(JsonIoRoundTrip, WeightsAreExactAndReserialiseToTheSameBytes) {
  const WeightsFile weights = MakeWeights();
  const std::string text = Format(WeightsFileToJson(weights));
  WeightsFile read;
  std::string error;
  ASSERT_TRUE(ParseWeightsFile(Reparse(text), &read, &error)) << error;
  ExpectSameWeights(weights, read);
  EXPECT_EQ(Format(WeightsFileToJson(read)), text);
}

TEST(JsonIoRoundTrip, SaveAndLoadWeightsFile) {
  const TempDir dir;
  const WeightsFile weights = MakeWeights();
  std::string error;
  ASSERT_TRUE(SaveWeightsFile(dir.File("model.json"), weights, &error)) << error;
  WeightsFile read;
  ASSERT_TRUE(LoadWeightsFile(dir.File("model.json"), &read, &error)) << error;
  ExpectSameWeights(weights, read);
  EXPECT_EQ(dir.Entries(), std::set<std::string>{"model.json"});
}

// ---------------------------------------------------------------------------------------------
// Rejected weights files

TEST(JsonIoRejectsWeights, WrongFormat) {
  EXPECT_EQ(WeightsError(ConfigJson()),
            "format: expected \"hion-weights\"; found \"hion-config\" (this is a training "
            "config, not a weights file)");
  EXPECT_EQ(WeightsError(With(WeightsJson(), "/version", 0)),
            "version: unsupported version 0 (this build reads version 1)");
}

TEST(JsonIoRejectsWeights, UnknownField) {
  EXPECT_THAT(WeightsError(With(WeightsJson(), "/state_generator/bias", 0)),
              HasSubstr("state_generator.bias: unknown field (known: width, depth, blocks, "
                        "params)"));
  EXPECT_THAT(WeightsError(With(WeightsJson(), "/provenance/commit", "abc")),
              HasSubstr("provenance.commit: unknown field"));
}

TEST(JsonIoRejectsWeights, ParamsCountDoesNotMatchTheArchitecture) {
  Json j = WeightsJson();
  j["state_generator"]["params"].erase(0);
  using Model = TMano<DoubleIntegrator, 1, 20>;
  const int expected = Model::StateGenerator(2, 1).num_params();
  EXPECT_EQ(WeightsError(j), "state_generator.params: expected " + std::to_string(expected) +
                                 " numbers for width 20, depth 2, blocks 1; found " +
                                 std::to_string(expected - 1));
  j = WeightsJson();
  j["costate_generator"]["params"].push_back(0.0);
  EXPECT_THAT(WeightsError(j), HasSubstr("costate_generator.params: expected "));
}

TEST(JsonIoRejectsWeights, ArchitectureIsRequired) {
  EXPECT_EQ(WeightsError(Without(WeightsJson(), "/costate_generator/depth")),
            "costate_generator.depth: required field is missing");
  EXPECT_EQ(WeightsError(Without(WeightsJson(), "/state_generator/params")),
            "state_generator.params: required field is missing");
  EXPECT_EQ(WeightsError(Without(WeightsJson(), "/state_generator")),
            "state_generator: required field is missing");
}

TEST(JsonIoRejectsWeights, ParamNotAFiniteNumber) {
  EXPECT_EQ(WeightsError(With(WeightsJson(), "/state_generator/params/17", "0.5")),
            "state_generator.params[17]: expected a number; found \"0.5\"");
  EXPECT_EQ(WeightsError(With(WeightsJson(), "/costate_generator/params/3",
                              std::numeric_limits<double>::quiet_NaN())),
            "costate_generator.params[3]: expected a finite number; found NaN");
}

TEST(JsonIoRejectsWeights, ProvenanceRequired) {
  EXPECT_EQ(WeightsError(Without(WeightsJson(), "/provenance")),
            "provenance: required field is missing");
  EXPECT_EQ(WeightsError(Without(WeightsJson(), "/provenance/config")),
            "provenance.config: required field is missing; the config of the run that wrote "
            "the file");
}

TEST(JsonIoRejectsWeights, InvalidProvenanceConfigNamesItsPath) {
  EXPECT_EQ(WeightsError(With(WeightsJson(), "/provenance/config/problem/system", "foo")),
            "provenance.config.problem.system: unknown system \"foo\" (known: "
            "double_integrator, van_der_pol, damped_pendulum, rate_limited_van_der_pol)");
  EXPECT_EQ(WeightsError(With(WeightsJson(), "/provenance/config/threads", 0)),
            "provenance.config.threads: expected an integer in [1, 1024]; found 0");
}

TEST(JsonIoRejectsWeights, ProvenanceValues) {
  EXPECT_THAT(WeightsError(With(WeightsJson(), "/provenance/seconds", 1.5)),
              ::testing::HasSubstr("provenance.seconds: unknown field"));
  EXPECT_EQ(WeightsError(With(WeightsJson(), "/provenance/iterations", -1)),
            "provenance.iterations: expected an integer in [0, 2147483647]; found -1");
  EXPECT_EQ(WeightsError(With(WeightsJson(), "/provenance/residuals/costate", -0.1)),
            "provenance.residuals.costate: expected a number >= 0; found -0.1");
  EXPECT_EQ(WeightsError(With(WeightsJson(), "/provenance/parent", 3)),
            "provenance.parent: expected a string; found 3");
}

TEST(JsonIoRejectsWeights, ProblemDiffersFromItsConfig) {
  EXPECT_EQ(WeightsError(With(WeightsJson(), "/problem/horizon", 5)),
            "provenance.config.problem.horizon: is 2.0 but problem.horizon is 5.0; a weights "
            "file must record the config of the run that trained it");
  EXPECT_THAT(WeightsError(With(WeightsJson(), "/problem/cost/state_weight/1", 2)),
              HasSubstr("provenance.config.problem.cost.state_weight[1]: is 1.0 but "
                        "problem.cost.state_weight[1] is 2.0"));
}

TEST(JsonIoRejectsWeights, ArchitectureDiffersFromItsConfig) {
  Json j = With(WeightsJson(), "/provenance/config/costate_network/width", 18);
  EXPECT_EQ(WeightsError(j),
            "provenance.config.costate_network: width 18, depth 1, blocks 2 differs from "
            "costate_generator (width 16, depth 1, blocks 2)");
}

TEST(JsonIoRejectsWeights, SaveRefusesAnInvalidFile) {
  const TempDir dir;
  WeightsFile weights = MakeWeights();
  weights.state_params[5] = std::numeric_limits<double>::infinity();
  std::string error;
  EXPECT_FALSE(SaveWeightsFile(dir.File("model.json"), weights, &error));
  EXPECT_EQ(error, dir.File("model.json") +
                       ": not saved: state_generator.params[5]: expected a finite number; found "
                       "inf");
  EXPECT_TRUE(dir.Entries().empty());
  weights = MakeWeights();
  weights.costate_params.back() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(SaveWeightsFile(dir.File("model.json"), weights, &error));
  EXPECT_EQ(error, dir.File("model.json") + ": not saved: costate_generator.params[" +
                       std::to_string(weights.costate_params.size() - 1) +
                       "]: expected a finite number; found NaN");
  EXPECT_TRUE(dir.Entries().empty());
  weights = MakeWeights();
  weights.provenance.parent = "\xff\xfe";  // not UTF-8: JSON cannot hold it
  EXPECT_FALSE(SaveWeightsFile(dir.File("model.json"), weights, &error));
  EXPECT_THAT(error, HasSubstr("not saved: cannot format:"));
  EXPECT_TRUE(dir.Entries().empty());
}

// ---------------------------------------------------------------------------------------------
// Documentation

// Every ```json block of docs/formats.md is a complete document of its format and is valid.
TEST(JsonIoDocumentation, ExamplesAreValid) {
  // From CMake, not __FILE__: ccache's base_dir makes __FILE__ relative to the build directory.
  const std::string doc = std::string(HION_DOCS_DIR) + "/formats.md";
  const std::string text = ReadText(doc);
  ASSERT_FALSE(text.empty()) << "cannot read " << doc;
  int examples = 0;
  for (std::size_t start = text.find("```json\n"); start != std::string::npos;
       start = text.find("```json\n", start)) {
    start += 8;
    const std::size_t end = text.find("\n```", start);
    ASSERT_NE(end, std::string::npos);
    Json j;
    std::string error;
    ASSERT_TRUE(ParseJsonText(text.substr(start, end - start), &j, &error)) << error;
    const std::string format = j.value("format", "");
    if (format == kConfigFormat) {
      TrainingConfig config;
      EXPECT_TRUE(ParseTrainingConfig(j, &config, &error)) << error;
    } else {
      WeightsFile weights;
      EXPECT_EQ(format, kWeightsFormat);
      EXPECT_TRUE(ParseWeightsFile(j, &weights, &error)) << error;
    }
    ++examples;
  }
  EXPECT_GE(examples, 2);
}

}  // namespace
}  // namespace hion::model::format_test
