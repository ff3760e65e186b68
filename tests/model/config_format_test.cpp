// Tests of the training-config format (model/include/hion/model/formats.h, docs/formats.md):
// round trips, the documented defaults, parameter counts, and every rejected config.
//
// Oracles: bit patterns and byte equality for re-serialisation, the runtime's fixed-size TMano
// generator types for parameter counts, the messages docs/formats.md documents.
#include "hion/model/formats.h"

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "hion/systems/damped_pendulum.h"
#include "hion/systems/double_integrator.h"
#include "hion/systems/van_der_pol.h"
#include "hion/tmano.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "format_fixtures.h"

namespace hion::model::format_test {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

TEST(JsonIoRoundTrip, ConfigIsExactAndReserialisesToTheSameBytes) {
  TrainingConfig config = Config(ConfigJson());
  // Non-default values everywhere, hard doubles where doubles go.
  config.problem.system = "damped_pendulum";
  config.problem.constants = {
      {"damping", 0.1}, {"gravity", 9.80665}, {"length", 1.0 / 3.0}, {"mass", 5e-324}};
  config.problem.cost.state_weight = {0.1, -0.0};
  config.problem.cost.error_weight = {1.0 / 3.0};
  config.problem.cost.control_weight = {DBL_MAX};
  config.problem.cost.control_origin = CostSpec::ControlOrigin::kEquilibrium;
  config.problem.horizon = std::nextafter(2.0, 3.0);
  config.problem.invariant = {false};
  config.problem.sampling.observed = {{Distribution::Kind::kUniform, -0.1, 0.30000000000000004},
                                      {Distribution::Kind::kNormal, -0.0, DBL_MIN}};
  config.problem.sampling.reference_noise = {{Distribution::Kind::kNormal, 1e-300, 0.0}};
  config.weights = {0.1, 1.0 / 3.0, 0.0, 7.0, 1.0 / 7.0};
  config.seed = std::numeric_limits<std::uint64_t>::max();
  config.threads = 3;
  config.checkpoint_seconds = 0.1;
  StageSpec blas_mixed;
  blas_mixed.solver = StageSpec::Solver::kLevenbergMarquardtBlas;
  blas_mixed.precision = StageSpec::Precision::kMixed;
  StageSpec blas_double = blas_mixed;
  blas_double.precision = StageSpec::Precision::kDouble;
  blas_double.toward_rest.fraction = 0.3;
  blas_double.toward_rest.down_to = 1.0 / 3e4;
  config.schedule.push_back(blas_mixed);
  config.schedule.push_back(blas_double);
  config.bars.terminal_error_median = 1e-3;
  config.bars.cost_ratio_median = 1.0 + 1.0 / 3.0;

  const std::string text = Format(TrainingConfigToJson(config));
  TrainingConfig read;
  std::string error;
  ASSERT_TRUE(ParseTrainingConfig(Reparse(text), &read, &error)) << error;
  ExpectSameConfig(config, read);
  EXPECT_EQ(Format(TrainingConfigToJson(read)), text);
}

TEST(JsonIoRoundTrip, OutputIsDeterministicSortedAndIndented) {
  const std::string text = Format(TrainingConfigToJson(Config(ConfigJson())));
  EXPECT_EQ(text, Format(TrainingConfigToJson(Config(ConfigJson()))));
  EXPECT_THAT(text, StartsWith("{\n  \"format\": \"hion-config\",\n  \"version\": 1,\n"
                               "  \"checkpoint_seconds\": 60.0,\n  \"costate_network\": {\n"
                               "    \"blocks\": 2,\n"));
  EXPECT_THAT(text, HasSubstr("\n      \"state_weight\": [0.0, 1.0]\n"));
  EXPECT_EQ(text.back(), '\n');
}

TEST(JsonIoRoundTrip, SaveAndLoadTrainingConfig) {
  const TempDir dir;
  const TrainingConfig config = Config(ConfigJson());
  std::string error;
  ASSERT_TRUE(SaveTrainingConfig(dir.File("config.json"), config, &error)) << error;
  TrainingConfig read;
  ASSERT_TRUE(LoadTrainingConfig(dir.File("config.json"), &read, &error)) << error;
  ExpectSameConfig(config, read);
}

// ---------------------------------------------------------------------------------------------
// Defaults

TEST(JsonIoDefaults, MinimalConfigGetsTheDocumentedDefaults) {
  const TrainingConfig c = Config(Json::parse(R"({
    "format": "hion-config", "version": 1,
    "problem": {"system": "van_der_pol", "cost": {"referenced": [0], "state_weight": [0, 1]}}
  })"));
  EXPECT_EQ(c.problem.constants, (std::map<std::string, double>{{"mu", 1.0}}));
  EXPECT_EQ(c.problem.cost.error_weight, std::vector<double>{0.0});
  EXPECT_EQ(c.problem.cost.control_weight, std::vector<double>{0.0});
  EXPECT_EQ(c.problem.horizon, 1.0);
  EXPECT_EQ(c.problem.invariant, std::vector<bool>{false});  // van der Pol depends on q
  ASSERT_EQ(c.problem.sampling.observed.size(), 2u);
  EXPECT_EQ(c.problem.sampling.observed[0].kind, Distribution::Kind::kUniform);
  EXPECT_EQ(c.problem.sampling.observed[0].a, -5.0);
  EXPECT_EQ(c.problem.sampling.observed[0].b, 5.0);
  EXPECT_EQ(c.problem.sampling.observed[1].kind, Distribution::Kind::kNormal);
  EXPECT_EQ(c.problem.sampling.observed[1].a, 0.0);
  EXPECT_EQ(c.problem.sampling.observed[1].b, 1.0);
  ASSERT_EQ(c.problem.sampling.reference_noise.size(), 1u);
  EXPECT_EQ(c.problem.sampling.reference_noise[0].kind, Distribution::Kind::kNormal);
  ExpectSameNetwork(c.state_network, NetworkSpec{20, 2, 1});
  ExpectSameNetwork(c.costate_network, NetworkSpec{20, 2, 1});
  EXPECT_EQ(c.weights.terminal_state, 1.0);
  EXPECT_EQ(c.weights.stationarity, 1.0);
  ASSERT_EQ(c.schedule.size(), 1u);
  EXPECT_EQ(c.schedule[0].solver, StageSpec::Solver::kLevenbergMarquardt);
  EXPECT_EQ(c.schedule[0].rounds, 1);
  EXPECT_EQ(c.schedule[0].iterations, 50);
  EXPECT_EQ(c.schedule[0].points, 1000);
  EXPECT_EQ(c.schedule[0].time_power, 1.0);
  EXPECT_EQ(c.seed, 1u);
  EXPECT_EQ(c.threads, 2);
  EXPECT_EQ(c.checkpoint_seconds, 60.0);
}

TEST(JsonIoDefaults, InvariantMaskIsOnWhereDynamicsAndCostAllowIt) {
  const Json base = Without(ConfigJson(), "/problem/invariant");
  EXPECT_EQ(Config(base).problem.invariant, std::vector<bool>{true});
  // A cost on the position itself is not shift-invariant: the default mask turns off.
  const Json penalised = With(base, "/problem/cost/state_weight", {1, 1});
  EXPECT_EQ(Config(penalised).problem.invariant, std::vector<bool>{false});
}

TEST(JsonIoDefaults, ConstantsAreCompletedWithTheSystemsDefaults) {
  Json j = With(ConfigJson(), "/problem/system", "damped_pendulum");
  j = With(j, "/problem/invariant", {false});
  j = With(j, "/problem/constants", {{"mass", 2.0}});
  const std::map<std::string, double> expected = {
      {"damping", 0.1}, {"gravity", 9.81}, {"length", 1.0}, {"mass", 2.0}};
  EXPECT_EQ(Config(j).problem.constants, expected);
}

TEST(JsonIoDefaults, IntegralFloatsAreIntegers) {
  EXPECT_EQ(Config(With(ConfigJson(), "/state_network/width", 20.0)).state_network.width, 20);
}

// ---------------------------------------------------------------------------------------------
// Parameter counts, against the runtime's fixed-size generator types

TEST(JsonIoParamCounts, MatchTheRuntimesFixedSizeNetworks) {
  ProblemSpec problem;
  problem.system = "van_der_pol";
  problem.cost.referenced = {0};
  using VdP = TMano<VanDerPol, 1, 20>;
  EXPECT_EQ(StateGeneratorParams(problem, NetworkSpec{20, 2, 1}),
            VdP::StateGenerator(2, 1).num_params());
  EXPECT_EQ(CostateGeneratorParams(problem, NetworkSpec{20, 2, 1}),
            VdP::CostateGenerator(2, 1).num_params());
  problem.system = "damped_pendulum";
  problem.cost.referenced = {0, 1};
  using Pendulum = TMano<DampedPendulum, 2, 8>;
  EXPECT_EQ(StateGeneratorParams(problem, NetworkSpec{8, 3, 2}),
            Pendulum::StateGenerator(3, 2).num_params());
  EXPECT_EQ(CostateGeneratorParams(problem, NetworkSpec{8, 3, 2}),
            Pendulum::CostateGenerator(3, 2).num_params());
}

TEST(JsonIoParamCounts, AreMinusOneWhenTheyCannotBeComputed) {
  ProblemSpec problem;
  problem.system = "double_integrator";
  problem.cost.referenced = {0};
  EXPECT_EQ(StateGeneratorParams(problem, NetworkSpec{1, 2, 1}), -1);       // width < 2
  EXPECT_EQ(StateGeneratorParams(problem, NetworkSpec{4096, 64, 64}), -1);  // > kMaxNetworkParams
  problem.cost.referenced = {0, 1, 0};                                      // R > n
  EXPECT_EQ(StateGeneratorParams(problem, NetworkSpec{}), -1);
  problem.system = "foo";
  problem.cost.referenced = {0};
  EXPECT_EQ(CostateGeneratorParams(problem, NetworkSpec{}), -1);
}

// ---------------------------------------------------------------------------------------------
// Rejected configs: document structure

TEST(JsonIoRejectsConfig, TopLevelNotAnObject) {
  EXPECT_EQ(ConfigError(Json::array()),
            "(top level): expected an object; found an array of 0 elements");
}

TEST(JsonIoRejectsConfig, MissingFormat) {
  EXPECT_EQ(ConfigError(Without(ConfigJson(), "/format")),
            "format: required field is missing; expected \"hion-config\"");
}

TEST(JsonIoRejectsConfig, WrongFormat) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/format", "hion-conf")),
            "format: expected \"hion-config\"; found \"hion-conf\"");
  EXPECT_THAT(ConfigError(With(ConfigJson(), "/format", "hion-weights")),
              HasSubstr("(this is a weights file, not a training config)"));
}

TEST(JsonIoRejectsConfig, UnsupportedVersion) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/version", 2)),
            "version: unsupported version 2 (this build reads version 1)");
  EXPECT_THAT(ConfigError(Without(ConfigJson(), "/version")),
              HasSubstr("version: required field is missing"));
  EXPECT_THAT(ConfigError(With(ConfigJson(), "/version", "1")),
              HasSubstr("version: expected an integer"));
}

TEST(JsonIoRejectsConfig, UnknownTopLevelField) {
  EXPECT_THAT(ConfigError(With(ConfigJson(), "/seeds", 3)),
              HasSubstr("seeds: unknown field (known: format, version, problem,"));
}

TEST(JsonIoRejectsConfig, UnknownNestedField) {
  EXPECT_THAT(ConfigError(With(ConfigJson(), "/problem/cost/state_weigth", {0, 1})),
              HasSubstr("problem.cost.state_weigth: unknown field (known: referenced, "
                        "state_weight, error_weight, control_weight, control_origin)"));
  EXPECT_THAT(ConfigError(With(ConfigJson(), "/schedule/1/iteration", 5)),
              HasSubstr("schedule[1].iteration: unknown field"));
  EXPECT_THAT(ConfigError(With(ConfigJson(), "/problem/sampling/noise", Json::array())),
              HasSubstr("problem.sampling.noise: unknown field"));
  EXPECT_THAT(ConfigError(With(ConfigJson(), "/state_network/with", 3)),
              HasSubstr("state_network.with: unknown field"));
}

TEST(JsonIoRejectsConfig, MissingRequiredFields) {
  EXPECT_EQ(ConfigError(Without(ConfigJson(), "/problem")), "problem: required field is missing");
  EXPECT_EQ(ConfigError(Without(ConfigJson(), "/problem/system")),
            "problem.system: required field is missing; a problem must name its system (known: "
            "double_integrator, van_der_pol, damped_pendulum, rate_limited_van_der_pol)");
  EXPECT_EQ(ConfigError(Without(ConfigJson(), "/problem/cost")),
            "problem.cost: required field is missing");
  EXPECT_EQ(ConfigError(Without(ConfigJson(), "/problem/cost/referenced")),
            "problem.cost.referenced: required field is missing");
  EXPECT_THAT(ConfigError(Without(ConfigJson(), "/schedule/0/solver")),
              HasSubstr("schedule[0].solver: required field is missing"));
}

TEST(JsonIoRejectsConfig, WrongTypes) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/horizon", "2")),
            "problem.horizon: expected a number; found \"2\"");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/system", 3)),
            "problem.system: expected a string; found 3");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/invariant", {1})),
            "problem.invariant[0]: expected true or false; found 1");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/cost", Json::array())),
            "problem.cost: expected an object; found an array of 0 elements");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/cost/state_weight", 1)),
            "problem.cost.state_weight: expected an array; found 1");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/cost/control_weight/0", nullptr)),
            "problem.cost.control_weight[0]: expected a number; found null");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/state_network/width", "20")),
            "state_network.width: expected an integer in [2, 4096]; found \"20\"");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/residual_weights", 1)),
            "residual_weights: expected an object; found 1");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/schedule", Json::object())),
            "schedule: expected an array; found an object");
}

// ---------------------------------------------------------------------------------------------
// Rejected configs: the problem against its system

TEST(JsonIoRejectsConfig, UnknownSystem) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/system", "foo")),
            "problem.system: unknown system \"foo\" (known: double_integrator, van_der_pol, "
            "damped_pendulum, rate_limited_van_der_pol)");
}

TEST(JsonIoRejectsConfig, UnknownConstant) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/constants/mu", 1)),
            "problem.constants.mu: unknown constant of double_integrator (it has none)");
  Json j = With(ConfigJson(), "/problem/system", "damped_pendulum");
  j = With(j, "/problem/invariant", {false});
  EXPECT_EQ(ConfigError(With(j, "/problem/constants/Mass", 1)),
            "problem.constants.Mass: unknown constant of damped_pendulum (known: damping, "
            "gravity, length, mass)");
}

TEST(JsonIoRejectsConfig, StateWeightLength) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/cost/state_weight", {0, 1, 2})),
            "problem.cost.state_weight: expected 2 numbers (one per state of "
            "double_integrator); found 3");
}

TEST(JsonIoRejectsConfig, ControlWeightLength) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/cost/control_weight", Json::array())),
            "problem.cost.control_weight: expected 1 number (one per control of "
            "double_integrator); found 0");
}

TEST(JsonIoRejectsConfig, ErrorWeightLength) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/cost/error_weight", {1, 1})),
            "problem.cost.error_weight: expected 1 number (one per referenced state); found 2");
}

TEST(JsonIoRejectsConfig, ReferencedIndexOutOfRange) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/cost/referenced", {2})),
            "problem.cost.referenced[0]: expected a state index of double_integrator in [0, 1]; "
            "found 2");
  EXPECT_THAT(ConfigError(With(ConfigJson(), "/problem/cost/referenced", {-1})),
              HasSubstr("problem.cost.referenced[0]: expected a state index"));
}

TEST(JsonIoRejectsConfig, ReferencedTwice) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/cost/referenced", {0, 0})),
            "problem.cost.referenced[1]: state 0 is referenced twice");
}

TEST(JsonIoRejectsConfig, OnlyOneReferencedStateInThisBuild) {
  Json j = With(ConfigJson(), "/problem/cost/referenced", {0, 1});
  j = With(j, "/problem/cost/error_weight", {1, 1});
  j = With(j, "/problem/sampling/reference_noise", {{{"normal", {0, 1}}}, {{"normal", {0, 1}}}});
  EXPECT_EQ(ConfigError(j),
            "problem.cost.referenced: this build supports exactly 1 referenced state; found 2");
  EXPECT_THAT(ConfigError(With(ConfigJson(), "/problem/cost/referenced", Json::array())),
              HasSubstr("this build supports exactly 1 referenced state; found 0"));
}

TEST(JsonIoRejectsConfig, ObservedLength) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/sampling/observed", {{{"uniform", {-5, 5}}}})),
            "problem.sampling.observed: expected 2 distributions (one per state of "
            "double_integrator); found 1");
}

TEST(JsonIoRejectsConfig, ReferenceNoiseLength) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/sampling/reference_noise", Json::array())),
            "problem.sampling.reference_noise: expected 1 distribution (one per referenced "
            "state); found 0");
}

TEST(JsonIoRejectsConfig, InvariantLength) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/invariant", {true, false})),
            "problem.invariant: expected 1 boolean (one per primitive of double_integrator); "
            "found 2");
}

TEST(JsonIoRejectsConfig, InvariantPrimitiveTheDynamicsDependOn) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/system", "van_der_pol")),
            "problem.invariant[0]: the dynamics of van_der_pol depend on primitive 0, so it "
            "cannot be invariant");
}

TEST(JsonIoRejectsConfig, InvariantPrimitiveTheCostPenalises) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/cost/state_weight", {0.5, 1})),
            "problem.invariant[0]: the cost penalises state 0 (problem.cost.state_weight[0] = "
            "0.5), so shifting it would change the optimal solution; set this to false or that "
            "weight to 0");
}

// ---------------------------------------------------------------------------------------------
// Rejected configs: values

TEST(JsonIoRejectsConfig, NonFiniteNumbersInADocumentBuiltInMemory) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/cost/state_weight/1", inf)),
            "problem.cost.state_weight[1]: expected a finite number; found inf");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/horizon", nan)),
            "problem.horizon: expected a finite number; found NaN");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/sampling/observed/0/uniform/0", -inf)),
            "problem.sampling.observed[0].uniform[0]: expected a finite number; found -inf");
  Json j = With(ConfigJson(), "/problem/system", "van_der_pol");
  j = With(j, "/problem/invariant", {false});
  EXPECT_EQ(ConfigError(With(j, "/problem/constants/mu", nan)),
            "problem.constants.mu: expected a finite number; found NaN");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/checkpoint_seconds", inf)),
            "checkpoint_seconds: expected a finite number; found inf");
}

TEST(JsonIoRejectsConfig, NegativeWeights) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/cost/state_weight/1", -1)),
            "problem.cost.state_weight[1]: expected a number >= 0; found -1");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/cost/control_weight/0", -0.5)),
            "problem.cost.control_weight[0]: expected a number >= 0; found -0.5");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/cost/error_weight/0", -1e-300)),
            "problem.cost.error_weight[0]: expected a number >= 0; found -1e-300");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/residual_weights/costate", -1)),
            "residual_weights.costate: expected a number >= 0; found -1");
}

TEST(JsonIoRejectsConfig, ControlOriginNotZeroOrEquilibrium) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/cost/control_origin", "rest")),
            "problem.cost.control_origin: expected \"zero\" or \"equilibrium\"; found \"rest\"");
  EXPECT_THAT(ConfigError(With(ConfigJson(), "/problem/cost/control_origin", 0)),
              HasSubstr("problem.cost.control_origin: expected a string"));
}

// The default origin is not written, so files of the paper's costs keep their bytes; "zero"
// written out reads as the default.
TEST(JsonIoDefaults, ControlOriginIsWrittenOnlyWhenEquilibrium) {
  const TrainingConfig plain = Config(ConfigJson());
  EXPECT_EQ(plain.problem.cost.control_origin, CostSpec::ControlOrigin::kZero);
  EXPECT_THAT(Format(TrainingConfigToJson(plain)), Not(HasSubstr("control_origin")));
  const TrainingConfig zero = Config(With(ConfigJson(), "/problem/cost/control_origin", "zero"));
  EXPECT_EQ(Format(TrainingConfigToJson(zero)), Format(TrainingConfigToJson(plain)));
  const TrainingConfig equilibrium =
      Config(With(ConfigJson(), "/problem/cost/control_origin", "equilibrium"));
  EXPECT_EQ(equilibrium.problem.cost.control_origin, CostSpec::ControlOrigin::kEquilibrium);
  EXPECT_THAT(Format(TrainingConfigToJson(equilibrium)),
              HasSubstr("\"control_origin\": \"equilibrium\""));
}

TEST(JsonIoDefaults, RelativeToRestIsWrittenOnlyWhenOn) {
  const TrainingConfig plain = Config(ConfigJson());
  EXPECT_EQ(plain.weights.relative_to_rest, 0.0);
  EXPECT_THAT(Format(TrainingConfigToJson(plain)), Not(HasSubstr("relative_to_rest")));
  const TrainingConfig on = Config(With(ConfigJson(), "/residual_weights/relative_to_rest", 0.05));
  EXPECT_EQ(on.weights.relative_to_rest, 0.05);
  EXPECT_THAT(Format(TrainingConfigToJson(on)), HasSubstr("\"relative_to_rest\": 0.05"));
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/residual_weights/relative_to_rest", -0.1)),
            "residual_weights.relative_to_rest: expected a number >= 0; found -0.1");
}

TEST(JsonIoRejectsConfig, TowardRestOutOfRange) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/schedule/0/toward_rest", {{"fraction", 0}})),
            "schedule[0].toward_rest.fraction: expected a number in (0, 1]; found 0");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/schedule/0/toward_rest",
                             {{"fraction", 0.5}, {"down_to", 1}})),
            "schedule[0].toward_rest.down_to: expected a number in [1e-9, 1); found 1");
  EXPECT_THAT(ConfigError(With(ConfigJson(), "/schedule/0/toward_rest", {{"down_to", 0.1}})),
              HasSubstr("schedule[0].toward_rest.fraction"));
}

TEST(JsonIoRejectsConfig, AllCostWeightsZero) {
  Json j = With(ConfigJson(), "/problem/cost/state_weight", {0, 0});
  j = With(j, "/problem/cost/control_weight", {0});
  EXPECT_EQ(ConfigError(j),
            "problem.cost: every weight is zero, so the problem has nothing to "
            "minimise");
}

TEST(JsonIoRejectsConfig, HorizonNotPositive) {
  const std::string bounds =
      "problem.horizon: expected a number of seconds in [0.001, 10000] (from the firmware's 1 ms "
      "tick to 10^4 s); found ";
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/horizon", 0)), bounds + "0");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/horizon", -2.5)), bounds + "-2.5");
}

TEST(JsonIoRejectsConfig, UniformWithHiNotAboveLo) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/sampling/observed/0/uniform", {5, -5})),
            "problem.sampling.observed[0].uniform: expected lo < hi; found [5.0, -5.0]");
  EXPECT_THAT(ConfigError(With(ConfigJson(), "/problem/sampling/observed/0/uniform", {1, 1})),
              HasSubstr("expected lo < hi"));
  EXPECT_EQ(
      ConfigError(With(ConfigJson(), "/problem/sampling/observed/0/uniform", {-DBL_MAX, DBL_MAX})),
      "problem.sampling.observed[0].uniform: the interval is wider than a double can hold");
}

TEST(JsonIoRejectsConfig, NormalWithNegativeStd) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/sampling/reference_noise/0/normal/1", -1)),
            "problem.sampling.reference_noise[0].normal[1]: expected a standard deviation >= 0; "
            "found -1.0");
}

TEST(JsonIoRejectsConfig, MalformedDistribution) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/sampling/observed/1", {{"gauss", {0, 1}}})),
            "problem.sampling.observed[1].gauss: unknown distribution (known: uniform, normal)");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/sampling/observed/1",
                             {{"normal", {0, 1}}, {"uniform", {0, 1}}})),
            "problem.sampling.observed[1]: expected one field, \"uniform\" or \"normal\"; found "
            "2 fields");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/sampling/observed/1/normal", {0})),
            "problem.sampling.observed[1].normal: expected 2 numbers [mean, std]; found 1");
}

TEST(JsonIoRejectsConfig, ArchitectureOutOfBounds) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/state_network/width", 1)),
            "state_network.width: expected an integer in [2, 4096]; found 1");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/state_network/width", 4097)),
            "state_network.width: expected an integer in [2, 4096]; found 4097");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/costate_network/depth", 0)),
            "costate_network.depth: expected an integer in [1, 64]; found 0");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/costate_network/depth", 65)),
            "costate_network.depth: expected an integer in [1, 64]; found 65");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/state_network/blocks", -1)),
            "state_network.blocks: expected an integer in [0, 64]; found -1");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/state_network/blocks", 65)),
            "state_network.blocks: expected an integer in [0, 64]; found 65");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/state_network/width", 1e300)),
            "state_network.width: expected an integer in [2, 4096]; found 1e+300");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/state_network/width",
                             std::numeric_limits<std::uint64_t>::max())),
            "state_network.width: expected an integer in [2, 4096]; found 18446744073709551615");
}

TEST(JsonIoRejectsConfig, TooManyParameters) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/costate_network",
                             {{"width", 4096}, {"depth", 64}, {"blocks", 64}})),
            "costate_network: width 4096, depth 64, blocks 64 give 68744685570 parameters for "
            "double_integrator; at most 100000000 are supported");
}

TEST(JsonIoRejectsConfig, NonIntegers) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/state_network/width", 20.5)),
            "state_network.width: expected an integer; found 20.5");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/schedule/0/rounds", 1.5)),
            "schedule[0].rounds: expected an integer; found 1.5");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/cost/referenced/0", 0.5)),
            "problem.cost.referenced[0]: expected a state index of double_integrator; found 0.5");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/seed", 1.5)),
            "seed: expected an integer in [0, 2^64 - 1]; found 1.5 (write large integers "
            "without a fraction or exponent)");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/seed", -1)),
            "seed: expected an integer in [0, 2^64 - 1]; found -1");
}

TEST(JsonIoRejectsConfig, ScheduleCountsBelowOne) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/schedule/0/rounds", 0)),
            "schedule[0].rounds: expected an integer in [1, 1000000]; found 0");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/schedule/1/iterations", 0)),
            "schedule[1].iterations: expected an integer in [1, 100000000]; found 0");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/schedule/1/points", -3)),
            "schedule[1].points: expected an integer in [1, 10000000]; found -3");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/schedule/1/points", 20000000)),
            "schedule[1].points: expected an integer in [1, 10000000]; found 20000000");
}

TEST(JsonIoRejectsConfig, TimePowerOutOfRange) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/schedule/1/time_power", 0.5)),
            "schedule[1].time_power: expected a number in [1, 10]; found 0.5");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/schedule/1/time_power", "2")),
            "schedule[1].time_power: expected a number; found \"2\"");
}

TEST(JsonIoRejectsConfig, BadSchedule) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/schedule", Json::array())),
            "schedule: expected at least one stage; found none");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/schedule/0/solver", "bfgs")),
            "schedule[0].solver: unknown solver \"bfgs\" (known: lbfgs, lm, lm_blas)");
  EXPECT_EQ(ConfigError(With(With(ConfigJson(), "/schedule/0/solver", "lm"), "/schedule/0/precision",
                             "mixed")),
            "schedule[0].precision: only the solver \"lm_blas\" takes a precision");
  EXPECT_EQ(ConfigError(With(With(ConfigJson(), "/schedule/0/solver", "lm_blas"),
                             "/schedule/0/precision", "half")),
            "schedule[0].precision: unknown precision \"half\" (known: double, mixed)");
}

// Bars are written only when one is set (files of configs without them keep their bytes) and
// only those set; a bar must be a positive number, and the block holds only the known bars.
TEST(JsonIoRoundTrip, BarsAreWrittenOnlyWhenSet) {
  TrainingConfig config = Config(ConfigJson());
  EXPECT_EQ(Format(TrainingConfigToJson(config)).find("bars"), std::string::npos);
  config.bars.terminal_error_p95 = 0.01;
  const std::string text = Format(TrainingConfigToJson(config));
  EXPECT_THAT(text, HasSubstr("\"terminal_error_p95\": 0.01"));
  EXPECT_EQ(text.find("cost_ratio_median"), std::string::npos);
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/bars", Json{{"cost_ratio_median", 0}})),
            "bars.cost_ratio_median: expected a number > 0; found 0");
  EXPECT_THAT(ConfigError(With(ConfigJson(), "/bars", Json{{"j_over_jstar", 1.1}})),
              StartsWith("bars.j_over_jstar: unknown field (known: "));
}

// "precision" is written only where it is not the default, so files of configs without it
// keep their bytes; "lm_blas" with "double" reads back as written.
TEST(JsonIoRoundTrip, PrecisionIsWrittenOnlyWhenMixed) {
  TrainingConfig config = Config(ConfigJson());
  config.schedule.resize(1);
  config.schedule[0].solver = StageSpec::Solver::kLevenbergMarquardtBlas;
  const std::string plain = Format(TrainingConfigToJson(config));
  EXPECT_THAT(plain, HasSubstr("\"lm_blas\""));
  EXPECT_EQ(plain.find("precision"), std::string::npos);
  config.schedule[0].precision = StageSpec::Precision::kMixed;
  EXPECT_THAT(Format(TrainingConfigToJson(config)), HasSubstr("\"precision\": \"mixed\""));
}

TEST(JsonIoRejectsConfig, ThreadsOutOfRange) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/threads", 0)),
            "threads: expected an integer in [1, 1024]; found 0");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/threads", 5000)),
            "threads: expected an integer in [1, 1024]; found 5000");
}

TEST(JsonIoRejectsConfig, CheckpointSecondsNotPositive) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/checkpoint_seconds", 0)),
            "checkpoint_seconds: expected a number > 0; found 0");
}

TEST(JsonIoRejectsConfig, FailedParseLeavesOutputUnchanged) {
  TrainingConfig config;
  config.threads = 77;
  std::string error;
  EXPECT_FALSE(ParseTrainingConfig(With(ConfigJson(), "/seed", -1), &config, &error));
  EXPECT_EQ(config.threads, 77);
  EXPECT_FALSE(ParseTrainingConfig(ConfigJson(), &config, nullptr) &&
               ParseTrainingConfig(Json(), &config, nullptr));  // a null error is allowed
}


// ---------------------------------------------------------------------------------------------
// Control bounds (problem.control_bounds)

TEST(JsonIoControlBounds, AreReadWithNullForAnOpenSideAndWrittenBack) {
  const double inf = std::numeric_limits<double>::infinity();
  const Json j = With(ConfigJson(), "/problem/control_bounds",
                      Json{{"min", {-20}}, {"max", {nullptr}}});
  const TrainingConfig config = Config(j);
  EXPECT_TRUE(config.problem.HasControlBounds());
  EXPECT_EQ(config.problem.control_min, std::vector<double>{-20});
  EXPECT_EQ(config.problem.control_max, std::vector<double>{inf});
  // Written as read (null for infinity), and read again to the same values.
  const Json written = TrainingConfigToJson(config);
  EXPECT_EQ(written.at("problem").at("control_bounds"), (Json{{"min", {-20}}, {"max", {nullptr}}}));
  ExpectSameConfig(config, Config(Reparse(Format(written))));
}

TEST(JsonIoControlBounds, AnUnboundedProblemIsWrittenWithoutThem) {
  const TrainingConfig config = Config(ConfigJson());
  EXPECT_FALSE(config.problem.HasControlBounds());
  EXPECT_FALSE(TrainingConfigToJson(config).at("problem").contains("control_bounds"));
}

TEST(JsonIoRejectsConfig, ControlBounds) {
  auto error = [](Json bounds) {
    return ConfigError(With(ConfigJson(), "/problem/control_bounds", std::move(bounds)));
  };
  EXPECT_EQ(error(Json{{"min", {-1, -2}}, {"max", {1, 2}}}),
            "problem.control_bounds.min: expected 1 number or null (one per control of "
            "double_integrator); found 2");
  EXPECT_EQ(error(Json{{"min", {2}}, {"max", {1}}}),
            "problem.control_bounds.max[0]: the upper bound 1.0 of control 0 must be above its "
            "lower bound 2.0");
  EXPECT_EQ(error(Json{{"min", {1}}, {"max", {1}}}),
            "problem.control_bounds.max[0]: the upper bound 1.0 of control 0 must be above its "
            "lower bound 1.0");
  EXPECT_EQ(error(Json{{"min", {nullptr}}, {"max", {nullptr}}}),
            "problem.control_bounds: every bound is null; leave control_bounds out for an "
            "unbounded problem");
  EXPECT_THAT(error(Json{{"min", {"-1"}}, {"max", {1}}}),
              StartsWith("problem.control_bounds.min[0]: expected a number"));
  EXPECT_THAT(error(Json{{"max", {1}}}), StartsWith("problem.control_bounds.min: "));
  EXPECT_THAT(error(Json{{"min", {-1}}, {"max", {1}}, {"rate", {1}}}),
              HasSubstr("rate"));
}

}  // namespace
}  // namespace hion::model::format_test
