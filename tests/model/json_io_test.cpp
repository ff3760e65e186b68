// Tests of the training-config and weights-file formats (model/include/hion/model/formats.h).
//
// Oracles: bit patterns for number round trips, byte equality for re-serialisation, the
// runtime's fixed-size TMano generator types for parameter counts, the file system itself for
// the atomic write, and docs/formats.md, whose examples must be accepted as they are.
#include "hion/model/formats.h"
#include "hion/model/json_reader.h"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cfloat>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hion/systems/damped_pendulum.h"
#include "hion/systems/double_integrator.h"
#include "hion/systems/van_der_pol.h"
#include "hion/tmano.h"

namespace hion::model {
namespace {

using Json = nlohmann::json;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// ---------------------------------------------------------------------------------------------
// Fixtures

// A valid config with every field given (double integrator, paper §4.1).
const char* const kConfigText = R"({
  "format": "hion-config",
  "version": 1,
  "problem": {
    "system": "double_integrator",
    "constants": {},
    "cost": {"referenced": [0], "state_weight": [0, 1], "error_weight": [0],
             "control_weight": [0.5]},
    "horizon": 2,
    "invariant": [true],
    "sampling": {"observed": [{"uniform": [-5, 5]}, {"normal": [0, 1]}],
                 "reference_noise": [{"normal": [0, 1]}]}
  },
  "state_network": {"width": 20, "depth": 2, "blocks": 1},
  "costate_network": {"width": 16, "depth": 1, "blocks": 2},
  "residual_weights": {"terminal_state": 1, "costate": 1, "terminal_costate": 1,
                       "stationarity": 1},
  "schedule": [{"solver": "lbfgs", "rounds": 1, "iterations": 200, "points": 1000},
               {"solver": "lm", "rounds": 4, "iterations": 50, "points": 2000, "time_power": 2}],
  "seed": 7,
  "threads": 2,
  "checkpoint_seconds": 60
})";

Json ConfigJson() { return Json::parse(kConfigText); }

// `j` with the value at `pointer` replaced (or added).
Json With(Json j, const std::string& pointer, Json value) {
  j[Json::json_pointer(pointer)] = std::move(value);
  return j;
}

// `j` without the field at `pointer`.
Json Without(Json j, const std::string& pointer) {
  const Json::json_pointer p(pointer);
  j[p.parent_pointer()].erase(p.back());
  return j;
}

TrainingConfig Config(const Json& j) {
  TrainingConfig config;
  std::string error;
  EXPECT_TRUE(ParseTrainingConfig(j, &config, &error)) << error;
  return config;
}

// The reader's message for an invalid config, or a marker that fails every HasSubstr below.
std::string ConfigError(const Json& j) {
  TrainingConfig config;
  std::string error;
  if (ParseTrainingConfig(j, &config, &error)) return "<accepted>";
  return error;
}

std::string WeightsError(const Json& j) {
  WeightsFile weights;
  std::string error;
  if (ParseWeightsFile(j, &weights, &error)) return "<accepted>";
  return error;
}

std::string TextError(const std::string& text) {
  Json j;
  std::string error;
  if (ParseJsonText(text, &j, &error)) return "<accepted>";
  return error;
}

std::string Format(const Json& j) {
  std::string text, error;
  EXPECT_TRUE(FormatJson(j, &text, &error)) << error;
  return text;
}

Json Reparse(const std::string& text) {
  Json j;
  std::string error;
  EXPECT_TRUE(ParseJsonText(text, &j, &error)) << error;
  return j;
}

std::uint64_t Bits(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return bits;
}

std::vector<std::uint64_t> Bits(const std::vector<double>& xs) {
  std::vector<std::uint64_t> out;
  for (double x : xs) out.push_back(Bits(x));
  return out;
}

double FromBits(std::uint64_t bits) {
  double x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

// Doubles that printing gets wrong most easily, then random bit patterns (a quarter of them
// subnormal), all finite.
std::vector<double> HardDoubles(std::size_t count, std::uint64_t seed) {
  std::vector<double> out = {0.1,
                             1.0 / 3.0,
                             -0.0,
                             0.0,
                             -1.0 / 3.0,
                             std::numeric_limits<double>::denorm_min(),
                             -std::numeric_limits<double>::denorm_min(),
                             std::nextafter(DBL_MIN, 0.0),  // largest subnormal
                             DBL_MIN,
                             DBL_MAX,
                             -DBL_MAX,
                             std::nextafter(1.0, 2.0),
                             9007199254740993.0,  // 2^53 + 1 rounds to 2^53
                             1e17,
                             123456789.0,
                             5e-324,
                             2.2250738585072009e-308,
                             0.30000000000000004};
  std::mt19937_64 random(seed);
  while (out.size() < count) {
    std::uint64_t bits = random();
    if (out.size() % 4 == 0) bits &= 0x800FFFFFFFFFFFFFull;  // exponent 0: subnormal
    const double x = FromBits(bits);
    if (std::isfinite(x)) out.push_back(x);
  }
  out.resize(count);
  return out;
}

// A valid weights file for the fixture config, with hard doubles everywhere a double goes.
WeightsFile MakeWeights() {
  WeightsFile w;
  w.provenance.config = Config(ConfigJson());
  w.problem = w.provenance.config.problem;
  w.state_network = w.provenance.config.state_network;
  w.costate_network = w.provenance.config.costate_network;
  w.state_params = HardDoubles(StateGeneratorParams(w.problem, w.state_network), 1);
  w.costate_params = HardDoubles(CostateGeneratorParams(w.problem, w.costate_network), 2);
  w.provenance.parent = "weights/double_integrator_lbfgs.json";
  w.provenance.iterations = 250;
  w.provenance.residuals = {std::numeric_limits<double>::denorm_min(), 0.1, 1e-300, 2.5e-7};
  return w;
}

Json WeightsJson() { return WeightsFileToJson(MakeWeights()); }

void ExpectSameProblem(const ProblemSpec& a, const ProblemSpec& b) {
  EXPECT_EQ(a.system, b.system);
  ASSERT_EQ(a.constants.size(), b.constants.size());
  for (const auto& [name, value] : a.constants) {
    ASSERT_EQ(b.constants.count(name), 1u) << name;
    EXPECT_EQ(Bits(value), Bits(b.constants.at(name))) << name;
  }
  EXPECT_EQ(a.cost.referenced, b.cost.referenced);
  EXPECT_EQ(Bits(a.cost.state_weight), Bits(b.cost.state_weight));
  EXPECT_EQ(Bits(a.cost.error_weight), Bits(b.cost.error_weight));
  EXPECT_EQ(Bits(a.cost.control_weight), Bits(b.cost.control_weight));
  EXPECT_EQ(Bits(a.horizon), Bits(b.horizon));
  EXPECT_EQ(a.invariant, b.invariant);
  const auto same = [](const std::vector<Distribution>& x, const std::vector<Distribution>& y) {
    ASSERT_EQ(x.size(), y.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      EXPECT_EQ(x[i].kind, y[i].kind) << i;
      EXPECT_EQ(Bits(x[i].a), Bits(y[i].a)) << i;
      EXPECT_EQ(Bits(x[i].b), Bits(y[i].b)) << i;
    }
  };
  same(a.sampling.observed, b.sampling.observed);
  same(a.sampling.reference_noise, b.sampling.reference_noise);
}

void ExpectSameNetwork(const NetworkSpec& a, const NetworkSpec& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(a.blocks, b.blocks);
}

void ExpectSameConfig(const TrainingConfig& a, const TrainingConfig& b) {
  ExpectSameProblem(a.problem, b.problem);
  ExpectSameNetwork(a.state_network, b.state_network);
  ExpectSameNetwork(a.costate_network, b.costate_network);
  EXPECT_EQ(Bits(a.weights.terminal_state), Bits(b.weights.terminal_state));
  EXPECT_EQ(Bits(a.weights.costate), Bits(b.weights.costate));
  EXPECT_EQ(Bits(a.weights.terminal_costate), Bits(b.weights.terminal_costate));
  EXPECT_EQ(Bits(a.weights.stationarity), Bits(b.weights.stationarity));
  ASSERT_EQ(a.schedule.size(), b.schedule.size());
  for (std::size_t i = 0; i < a.schedule.size(); ++i) {
    EXPECT_EQ(a.schedule[i].solver, b.schedule[i].solver) << i;
    EXPECT_EQ(a.schedule[i].rounds, b.schedule[i].rounds) << i;
    EXPECT_EQ(a.schedule[i].iterations, b.schedule[i].iterations) << i;
    EXPECT_EQ(a.schedule[i].points, b.schedule[i].points) << i;
    EXPECT_EQ(Bits(a.schedule[i].time_power), Bits(b.schedule[i].time_power)) << i;
  }
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.threads, b.threads);
  EXPECT_EQ(Bits(a.checkpoint_seconds), Bits(b.checkpoint_seconds));
}

void ExpectSameWeights(const WeightsFile& a, const WeightsFile& b) {
  ExpectSameProblem(a.problem, b.problem);
  ExpectSameNetwork(a.state_network, b.state_network);
  ExpectSameNetwork(a.costate_network, b.costate_network);
  EXPECT_EQ(Bits(a.state_params), Bits(b.state_params));
  EXPECT_EQ(Bits(a.costate_params), Bits(b.costate_params));
  ExpectSameConfig(a.provenance.config, b.provenance.config);
  EXPECT_EQ(a.provenance.parent, b.provenance.parent);
  EXPECT_EQ(a.provenance.iterations, b.provenance.iterations);
  const ResidualReport &x = a.provenance.residuals, &y = b.provenance.residuals;
  EXPECT_EQ(Bits(x.terminal_state), Bits(y.terminal_state));
  EXPECT_EQ(Bits(x.costate), Bits(y.costate));
  EXPECT_EQ(Bits(x.terminal_costate), Bits(y.terminal_costate));
  EXPECT_EQ(Bits(x.stationarity), Bits(y.stationarity));
}

// A fresh directory under the test temp dir, removed (permissions restored) at scope exit.
class TempDir {
 public:
  TempDir() {
    std::string pattern = ::testing::TempDir() + "hion_json_io_XXXXXX";
    path_ = ::mkdtemp(pattern.data());
    EXPECT_FALSE(path_.empty()) << std::strerror(errno);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::permissions(path_, std::filesystem::perms::owner_all,
                                 std::filesystem::perm_options::add, ignored);
    std::filesystem::remove_all(path_, ignored);
  }
  const std::string& path() const { return path_; }
  std::string File(const std::string& name) const { return path_ + "/" + name; }

  std::set<std::string> Entries() const {
    std::set<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(path_)) {
      names.insert(entry.path().filename().string());
    }
    return names;
  }

 private:
  std::string path_;
};

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// ---------------------------------------------------------------------------------------------
// Round trips

TEST(JsonIoRoundTrip, DoublesSurviveWriteAndReadBitForBit) {
  const std::vector<double> values = HardDoubles(20000, 42);
  const Json read = Reparse(Format(Json(values)));
  ASSERT_EQ(read.size(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    ASSERT_EQ(Bits(read[i].get<double>()), Bits(values[i])) << i << ": " << values[i];
  }
}

TEST(JsonIoRoundTrip, ConfigIsExactAndReserialisesToTheSameBytes) {
  TrainingConfig config = Config(ConfigJson());
  // Non-default values everywhere, hard doubles where doubles go.
  config.problem.system = "damped_pendulum";
  config.problem.constants = {
      {"damping", 0.1}, {"gravity", 9.80665}, {"length", 1.0 / 3.0}, {"mass", 5e-324}};
  config.problem.cost.state_weight = {0.1, -0.0};
  config.problem.cost.error_weight = {1.0 / 3.0};
  config.problem.cost.control_weight = {DBL_MAX};
  config.problem.horizon = std::nextafter(2.0, 3.0);
  config.problem.invariant = {false};
  config.problem.sampling.observed = {{Distribution::Kind::kUniform, -0.1, 0.30000000000000004},
                                      {Distribution::Kind::kNormal, -0.0, DBL_MIN}};
  config.problem.sampling.reference_noise = {{Distribution::Kind::kNormal, 1e-300, 0.0}};
  config.weights = {0.1, 1.0 / 3.0, 0.0, 7.0};
  config.seed = std::numeric_limits<std::uint64_t>::max();
  config.threads = 3;
  config.checkpoint_seconds = 0.1;

  const std::string text = Format(TrainingConfigToJson(config));
  TrainingConfig read;
  std::string error;
  ASSERT_TRUE(ParseTrainingConfig(Reparse(text), &read, &error)) << error;
  ExpectSameConfig(config, read);
  EXPECT_EQ(Format(TrainingConfigToJson(read)), text);
}

TEST(JsonIoRoundTrip, WeightsAreExactAndReserialiseToTheSameBytes) {
  const WeightsFile weights = MakeWeights();
  const std::string text = Format(WeightsFileToJson(weights));
  WeightsFile read;
  std::string error;
  ASSERT_TRUE(ParseWeightsFile(Reparse(text), &read, &error)) << error;
  ExpectSameWeights(weights, read);
  EXPECT_EQ(Format(WeightsFileToJson(read)), text);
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

TEST(JsonIoRoundTrip, LongArraysArePackedIntoLinesOf100Columns) {
  const std::string text = Format(WeightsJson());
  std::istringstream lines(text);
  std::size_t count = 0;
  for (std::string line; std::getline(lines, line); ++count) {
    EXPECT_LE(line.size(), 100u) << line;
  }
  // Over 2,000 parameters of up to 24 characters each: hundreds of lines, not thousands.
  EXPECT_LT(count, 1000u);
  EXPECT_EQ(Reparse(text), WeightsJson());
  EXPECT_EQ(Format(Json::array()), "[]\n");
  EXPECT_EQ(Format(Json::object()), "{}\n");
  EXPECT_EQ(
      Format(Json::parse(R"({"a": [[], {}, [1]], "b": {"c": null}})")),
      "{\n  \"a\": [\n    [],\n    {},\n    [1]\n  ],\n  \"b\": {\n    \"c\": null\n  }\n}\n");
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

TEST(JsonIoDefaults, SmallLiteralsUnderflowToZeroOrSubnormal) {
  const Json j = Reparse(R"([1e-999, 4.9406564584124654e-324])");
  EXPECT_EQ(Bits(j[0].get<double>()), Bits(0.0));
  EXPECT_EQ(j[1].get<double>(), std::numeric_limits<double>::denorm_min());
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
// Rejected text

TEST(JsonIoRejectsText, NotJson) {
  const std::string error = TextError("format: hion-config");
  EXPECT_THAT(error, StartsWith("(top level): not valid JSON at byte 2: parse error at line 1, "
                                "column 2: syntax error while parsing value - invalid literal"));
}

TEST(JsonIoRejectsText, TruncatedDocumentNamesByteAndField) {
  const std::string text = kConfigText;
  const std::string truncated = text.substr(0, text.find("\"control_weight\""));
  const std::string error = TextError(truncated);
  // nlohmann counts bytes from 1 and the end of the input as one more.
  EXPECT_THAT(error, StartsWith("problem.cost: not valid JSON at byte " +
                                std::to_string(truncated.size() + 1)));
  EXPECT_THAT(error, HasSubstr("unexpected end of input"));
}

TEST(JsonIoRejectsText, TrailingContent) {
  EXPECT_THAT(TextError("{} {}"), HasSubstr("not valid JSON at byte 4"));
}

TEST(JsonIoRejectsText, EmptyFile) {
  EXPECT_THAT(TextError(""), HasSubstr("(top level): not valid JSON at byte 1"));
}

TEST(JsonIoRejectsText, LiteralThatOverflowsADouble) {
  std::string text = kConfigText;
  text.replace(text.find("\"horizon\": 2"), 12, "\"horizon\": 1e999");
  EXPECT_THAT(TextError(text), HasSubstr("problem.horizon: number out of range at byte"));
  EXPECT_THAT(TextError("[0, -1e400]"), HasSubstr("[1]: number out of range"));
}

TEST(JsonIoRejectsText, DuplicateKey) {
  std::string text = kConfigText;
  text.replace(text.find("\"error_weight\""), 14, "\"state_weight\"");
  EXPECT_EQ(TextError(text), "problem.cost.state_weight: duplicate field");
}

TEST(JsonIoRejectsText, AbsurdNesting) {
  EXPECT_THAT(TextError(std::string(100000, '[') + std::string(100000, ']')),
              HasSubstr("nested deeper than 64 levels"));
}

TEST(JsonIoRejectsText, FailedParseLeavesOutputUnchanged) {
  Json j = 5;
  std::string error;
  EXPECT_FALSE(ParseJsonText("[1,", &j, &error));
  EXPECT_EQ(j, Json(5));
}

TEST(JsonIoRejectsText, LoadMessagesStartWithThePath) {
  const TempDir dir;
  TrainingConfig config;
  std::string error;
  EXPECT_FALSE(LoadTrainingConfig(dir.File("missing.json"), &config, &error));
  EXPECT_EQ(error, dir.File("missing.json") + ": cannot open: No such file or directory");
  WriteText(dir.File("bad.json"), "{\"format\": \"hion-config\", \"version\": 1}");
  EXPECT_FALSE(LoadTrainingConfig(dir.File("bad.json"), &config, &error));
  EXPECT_EQ(error, dir.File("bad.json") + ": problem: required field is missing");
  EXPECT_FALSE(LoadTrainingConfig(dir.path(), &config, &error));
  EXPECT_EQ(error, dir.path() + ": is a directory");
  WeightsFile weights;
  WriteText(dir.File("truncated.json"), Format(WeightsJson()).substr(0, 5000));
  EXPECT_FALSE(LoadWeightsFile(dir.File("truncated.json"), &weights, &error));
  EXPECT_THAT(error, StartsWith(dir.File("truncated.json") + ": "));
  EXPECT_THAT(error, HasSubstr("not valid JSON at byte 5001"));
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
                        "state_weight, error_weight, control_weight)"));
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
            "double_integrator, van_der_pol, damped_pendulum)");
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
            "damped_pendulum)");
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

TEST(JsonIoRejectsConfig, AllCostWeightsZero) {
  Json j = With(ConfigJson(), "/problem/cost/state_weight", {0, 0});
  j = With(j, "/problem/cost/control_weight", {0});
  EXPECT_EQ(ConfigError(j),
            "problem.cost: every weight is zero, so the problem has nothing to "
            "minimise");
}

TEST(JsonIoRejectsConfig, HorizonNotPositive) {
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/horizon", 0)),
            "problem.horizon: expected a number > 0; found 0");
  EXPECT_EQ(ConfigError(With(ConfigJson(), "/problem/horizon", -2.5)),
            "problem.horizon: expected a number > 0; found -2.5");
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
            "schedule[0].solver: unknown solver \"bfgs\" (known: lbfgs, lm)");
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
            "double_integrator, van_der_pol, damped_pendulum)");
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
// Atomic write

TEST(JsonIoAtomicWrite, WritesAndReplacesExactly) {
  const TempDir dir;
  const std::string path = dir.File("out.json");
  const std::string binary("a\0b\n\xff", 5);
  std::string error;
  ASSERT_TRUE(WriteFileAtomically(path, binary, &error)) << error;
  EXPECT_EQ(ReadText(path), binary);
  ASSERT_TRUE(WriteFileAtomically(path, "second", &error)) << error;
  EXPECT_EQ(ReadText(path), "second");
  ASSERT_TRUE(WriteFileAtomically(path, "", &error)) << error;
  EXPECT_EQ(ReadText(path), "");
  EXPECT_EQ(dir.Entries(), std::set<std::string>{"out.json"});
}

TEST(JsonIoAtomicWrite, MissingDirectoryFailsAndCreatesNothing) {
  const TempDir dir;
  const std::string path = dir.File("missing/out.json");
  std::string error;
  EXPECT_FALSE(WriteFileAtomically(path, "x", &error));
  EXPECT_THAT(error, StartsWith(path + ": cannot create a temporary file in "));
  EXPECT_THAT(error, HasSubstr("No such file or directory"));
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(JsonIoAtomicWrite, ParentThatIsAFileFailsAndCreatesNothing) {
  const TempDir dir;
  WriteText(dir.File("plain"), "old");
  std::string error;
  EXPECT_FALSE(WriteFileAtomically(dir.File("plain/out.json"), "x", &error));
  EXPECT_THAT(error, HasSubstr("Not a directory"));
  EXPECT_EQ(dir.Entries(), std::set<std::string>{"plain"});
  EXPECT_EQ(ReadText(dir.File("plain")), "old");
}

TEST(JsonIoAtomicWrite, ReadOnlyDirectoryFailsAndCreatesNothing) {
  const TempDir dir;
  ASSERT_EQ(::chmod(dir.path().c_str(), 0555), 0);
  const std::string probe = dir.File("probe");
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd >= 0) {
    ::close(fd);
    ::unlink(probe.c_str());
    GTEST_SKIP() << "this process may write to a mode-0555 directory (root); see "
                    "UnwritableSystemDirectoryFailsAndCreatesNothing";
  }
  std::string error;
  EXPECT_FALSE(WriteFileAtomically(dir.File("out.json"), "x", &error));
  EXPECT_THAT(error, HasSubstr("Permission denied"));
  EXPECT_TRUE(dir.Entries().empty());
}

// /proc accepts no new files whatever the permissions, so this runs as root too.
TEST(JsonIoAtomicWrite, UnwritableSystemDirectoryFailsAndCreatesNothing) {
  const std::string path = "/proc/hion_json_io_test.json";
  std::string error;
  EXPECT_FALSE(WriteFileAtomically(path, "x", &error));
  EXPECT_THAT(error, StartsWith(path + ": cannot create a temporary file in /proc/"));
  EXPECT_FALSE(std::filesystem::exists(path));
}

// Makes writes past `bytes` fail with EFBIG (instead of killing the process with SIGXFSZ), so a
// write fails half way through, even as root. Restores both at scope exit.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &saved_);
    rlimit limit = saved_;
    limit.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &limit);
    saved_handler_ = std::signal(SIGXFSZ, SIG_IGN);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, saved_handler_);
  }

 private:
  rlimit saved_{};
  void (*saved_handler_)(int) = nullptr;
};

TEST(JsonIoAtomicWrite, FailedWriteLeavesTheExistingFileIntact) {
  const TempDir dir;
  const std::string path = dir.File("model.json");
  WriteText(path, "old contents\n");
  bool ok = true;
  std::string error;
  {
    const FileSizeLimit limit(1024);
    ok = WriteFileAtomically(path, std::string(1 << 16, 'x'), &error);
  }
  EXPECT_FALSE(ok);
  EXPECT_THAT(error, StartsWith(path + ": cannot write "));
  EXPECT_THAT(error, HasSubstr("File too large"));
  EXPECT_EQ(ReadText(path), "old contents\n");
  EXPECT_EQ(dir.Entries(), std::set<std::string>{"model.json"});  // no temporary file left
}

// A directory at the target is refused before anything is written (a rename would fail only
// after the temporary file, and a tool's whole run, had been made).
TEST(JsonIoAtomicWrite, DirectoryTargetIsRefusedAndLeftIntact) {
  const TempDir dir;
  const std::string path = dir.File("target");
  ASSERT_EQ(::mkdir(path.c_str(), 0755), 0);
  WriteText(path + "/inside", "kept");
  std::string error;
  EXPECT_FALSE(WriteFileAtomically(path, "x", &error));
  EXPECT_EQ(error, path + ": is a directory");
  EXPECT_FALSE(CheckOutputPath(path, &error));
  EXPECT_EQ(error, path + ": is a directory");
  EXPECT_EQ(ReadText(path + "/inside"), "kept");
  EXPECT_EQ(dir.Entries(), std::set<std::string>{"target"});
}

// A device, FIFO or socket is never replaced: as root, `-o /dev/null` used to rename a regular
// file over /dev/null. (Checked on a FIFO of our own: a regression must not touch /dev.)
TEST(JsonIoAtomicWrite, SpecialFileTargetIsRefused) {
  const TempDir dir;
  const std::string fifo = dir.File("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  std::string error;
  EXPECT_FALSE(WriteFileAtomically(fifo, "x", &error));
  EXPECT_THAT(error, StartsWith(fifo + ": not a regular file"));
  EXPECT_FALSE(CheckOutputPath(fifo, &error));
  EXPECT_THAT(error, StartsWith(fifo + ": not a regular file"));
  struct stat status {};
  ASSERT_EQ(::stat(fifo.c_str(), &status), 0);
  EXPECT_TRUE(S_ISFIFO(status.st_mode));
  EXPECT_EQ(dir.Entries(), std::set<std::string>{"fifo"});
}

TEST(JsonIoAtomicWrite, CheckOutputPathCreatesNothing) {
  const TempDir dir;
  std::string error;
  EXPECT_TRUE(CheckOutputPath(dir.File("out.json"), &error)) << error;
  EXPECT_TRUE(dir.Entries().empty());
  WriteText(dir.File("out.json"), "old");
  EXPECT_TRUE(CheckOutputPath(dir.File("out.json"), &error)) << error;
  EXPECT_EQ(ReadText(dir.File("out.json")), "old");
  EXPECT_FALSE(CheckOutputPath(dir.File("missing/out.json"), &error));
  EXPECT_EQ(error, dir.File("missing/out.json") + ": cannot create a temporary file in " +
                       dir.File("missing/") + ": No such file or directory");
  EXPECT_FALSE(CheckOutputPath("/proc/hion_json_io_test.json", &error));
  EXPECT_EQ(dir.Entries(), std::set<std::string>{"out.json"});
}

// A writer killed between creating its temporary file and the rename leaves the temporary file;
// the next successful write of the same file removes it, but not one of a live writer.
TEST(JsonIoAtomicWrite, StaleTemporaryFilesOfDeadWritersAreRemoved) {
  const TempDir dir;
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(0);
  ASSERT_EQ(::waitpid(child, nullptr, 0), child);  // now a pid no process has
  const std::string dead = ".out.json.tmp-" + std::to_string(child) + "-3";
  const std::string live = ".out.json.tmp-1-0";  // init: alive
  const std::string other = ".other.json.tmp-" + std::to_string(child) + "-0";
  for (const std::string& name : {dead, live, other}) WriteText(dir.File(name), "partial");
  std::string error;
  ASSERT_TRUE(WriteFileAtomically(dir.File("out.json"), "new", &error)) << error;
  EXPECT_EQ(dir.Entries(), (std::set<std::string>{"out.json", live, other}));
  EXPECT_EQ(ReadText(dir.File("out.json")), "new");
}

TEST(JsonIoAtomicWrite, SamePathSeesThroughSpellings) {
  const TempDir dir;
  WriteText(dir.File("a.json"), "x");
  EXPECT_TRUE(SamePath(dir.File("a.json"), dir.File("./a.json")));
  EXPECT_TRUE(SamePath(dir.File("new.json"), dir.File("sub/../new.json")));  // neither exists
  EXPECT_FALSE(SamePath(dir.File("a.json"), dir.File("b.json")));
  ASSERT_EQ(::symlink("a.json", dir.File("link.json").c_str()), 0);
  EXPECT_TRUE(SamePath(dir.File("a.json"), dir.File("link.json")));
}

TEST(JsonIoAtomicWrite, RejectsAPathWithoutAFileName) {
  std::string error;
  EXPECT_FALSE(WriteFileAtomically("/tmp/", "x", &error));
  EXPECT_EQ(error, "/tmp/: not a file name");
}

// ---------------------------------------------------------------------------------------------
// Documentation

// Every ```json block of docs/formats.md is a complete document of its format and is valid.
TEST(JsonIoDocumentation, ExamplesAreValid) {
  const std::string source = __FILE__;
  const std::string doc = source.substr(0, source.find_last_of('/')) + "/../../docs/formats.md";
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

// The shared reader (hion/model/json_reader.h) that the config, weights, PINC and scenario
// formats use. Oracles: the messages docs/formats.md documents, written out here by hand.

// The message ReportErrors() makes of what `body` throws; "" if it returns.
template <class Body>
std::string ReaderMessage(Body&& body) {
  std::string error;
  return ReportErrors(&error, body) ? "" : error;
}

TEST(JsonReader, ObjectReaderNamesUnknownFieldsWithEveryNameAskedFor) {
  const Json j = Json::parse(R"({"a": 1, "b": 2, "c\nd": 3})");
  EXPECT_EQ(ReaderMessage([&] {
              const ObjectReader fields(j, "top", {"a"});
              fields.Find("b");
              fields.Find("a");  // asked twice, listed once
              fields.RejectUnknownFields();
            }),
            "top.\"c\\nd\": unknown field (known: a, b)");
  EXPECT_EQ(ReaderMessage([&] { ObjectReader(j, "").Required("e", "it says why"); }),
            "e: required field is missing; it says why");
  EXPECT_EQ(ReaderMessage([&] { ObjectReader(Json::array({1}), "x"); }),
            "x: expected an object; found an array of 1 element");
  EXPECT_EQ(ReaderMessage([&] {
              const ObjectReader fields(j, "");
              fields.Allow("a");
              fields.Allow("b");
              fields.Allow("c\nd");
              fields.RejectUnknownFields();
            }),
            "");
}

TEST(JsonReader, TypedReadersCheckTypeAndRange) {
  EXPECT_EQ(ReaderMessage([] { ReadInteger(Json(2.5), "n", 0, 9); }), "n: expected an integer; found 2.5");
  EXPECT_EQ(ReaderMessage([] { ReadInteger(Json(10), "n", 0, 9); }),
            "n: expected an integer in [0, 9]; found 10");
  EXPECT_EQ(ReaderMessage([] { ReadInteger(Json("3"), "n", 0, 9); }),
            "n: expected an integer in [0, 9]; found \"3\"");
  EXPECT_EQ(ReadInteger(Json(3.0), "n", 0, 9), 3);
  EXPECT_EQ(ReaderMessage([] { ReadChoice(Json("mid"), "hold", {"midpoint", "none"}); }),
            "hold: expected one of \"midpoint\", \"none\"; found \"mid\"");
  EXPECT_EQ(ReaderMessage([] { ReadPositive(Json(0.0), "h"); }), "h: expected a number > 0; found 0.0");
  EXPECT_EQ(ReaderMessage([] { ReadNumber(Json(std::nan("")), "x"); }),
            "x: expected a finite number; found NaN");
  EXPECT_EQ(ReaderMessage([] { ReadBool(Json(nullptr), "b"); }), "b: expected true or false; found null");
  EXPECT_EQ(ReaderMessage([] { ReadNumber(Json(std::string(61, 'x')), "s"); }),
            "s: expected a number; found a string of 61 bytes");
  EXPECT_EQ(ReaderMessage([] { ReadUnsigned64(Json(-1), "seed"); }),
            "seed: expected an integer in [0, 2^64 - 1]; found -1");
  EXPECT_EQ(ReadUnsigned64(Json(std::uint64_t{18446744073709551615u}), "seed"),
            18446744073709551615u);
}

TEST(JsonReader, NumberArraysHaveTheirSizeExplained) {
  EXPECT_EQ(ReaderMessage([] { ReadNumbers(Json::array({1, 2, 3}), "x0", 2, "one per state"); }),
            "x0: expected 2 numbers (one per state); found 3");
  EXPECT_EQ(ReaderMessage([] { ReadNumbers(Json(1), "u", 1, "one per control"); }),
            "u: expected an array of 1 number (one per control); found 1");
  EXPECT_EQ(ReaderMessage([] { ReadNumbers(Json::array({1, "2"}), "x0", 2, "one per state"); }),
            "x0[1]: expected a number; found \"2\"");
  EXPECT_EQ(ReadNumbers(Json::array({1, 2.5}), "x0", 2, "one per state"), (std::vector<double>{1, 2.5}));
}

TEST(JsonReader, ReportErrorsTurnsEveryExceptionIntoAMessage) {
  std::string error;
  EXPECT_FALSE(ReportErrors(&error, [] { throw std::bad_alloc(); }));
  EXPECT_EQ(error, "internal error: std::bad_alloc");
  EXPECT_FALSE(ReportErrors(nullptr, [] { Fail("", "x"); }));  // a null error is allowed
  try {
    Fail("a.b", "bad");
    ADD_FAILURE() << "Fail returned";
  } catch (const InvalidDocument& e) {
    EXPECT_EQ(e.path, "a.b");
    EXPECT_EQ(e.message, "a.b: bad");
  }
}

TEST(JsonReader, CostBlockIsReadWithTheConfigRulesUnderItsOwnPath) {
  const Json good = Json::parse(R"({"referenced": [0], "state_weight": [0, 1], "error_weight": [1]})");
  CostSpec cost;
  EXPECT_EQ(ReaderMessage([&] { cost = ReadCostBlock(good, "runs[0].cost", "van_der_pol"); }), "");
  EXPECT_EQ(cost.referenced, std::vector<int>{0});
  EXPECT_EQ(cost.state_weight, (std::vector<double>{0, 1}));
  EXPECT_EQ(cost.control_weight, std::vector<double>{0});
  Json bad = good;
  bad["state_weight"] = {0, 1, 2};
  EXPECT_EQ(ReaderMessage([&] { ReadCostBlock(bad, "cost", "van_der_pol"); }),
            "cost.state_weight: expected 2 numbers (one per state of van_der_pol); found 3");
  // The same block inside a config gives the same message at the config's path.
  Json config = {{"format", kConfigFormat}, {"version", kFormatVersion},
                 {"problem", {{"system", "van_der_pol"}, {"cost", bad}}}};
  TrainingConfig parsed;
  std::string error;
  EXPECT_FALSE(ParseTrainingConfig(config, &parsed, &error));
  EXPECT_EQ(error, "problem.cost.state_weight: expected 2 numbers (one per state of van_der_pol); found 3");
  EXPECT_EQ(ReaderMessage([&] { ReadCostBlock(good, "cost", "pendulum"); }),
            "cost: unknown system \"pendulum\"");
}

}  // namespace
}  // namespace hion::model
