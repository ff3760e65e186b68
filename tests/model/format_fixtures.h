// What the format tests of tests/model/ share: a valid config with every field given, a weights
// file with hard-to-print doubles everywhere, the round-trip comparisons (bit for bit) and a
// temporary directory.
#ifndef HION_TESTS_MODEL_FORMAT_FIXTURES_H_
#define HION_TESTS_MODEL_FORMAT_FIXTURES_H_

#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hion/model/formats.h"

namespace hion::model::format_test {

using Json = nlohmann::json;

// A valid config with every field given (double integrator, paper §4.1).
inline const char* const kConfigText = R"({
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

inline Json ConfigJson() { return Json::parse(kConfigText); }

// `j` with the value at `pointer` replaced (or added).
inline Json With(Json j, const std::string& pointer, Json value) {
  j[Json::json_pointer(pointer)] = std::move(value);
  return j;
}

// `j` without the field at `pointer`.
inline Json Without(Json j, const std::string& pointer) {
  const Json::json_pointer p(pointer);
  j[p.parent_pointer()].erase(p.back());
  return j;
}

inline TrainingConfig Config(const Json& j) {
  TrainingConfig config;
  std::string error;
  EXPECT_TRUE(ParseTrainingConfig(j, &config, &error)) << error;
  return config;
}

// The reader's message for an invalid config, or a marker that fails every HasSubstr below.
inline std::string ConfigError(const Json& j) {
  TrainingConfig config;
  std::string error;
  if (ParseTrainingConfig(j, &config, &error)) return "<accepted>";
  return error;
}

inline std::string WeightsError(const Json& j) {
  WeightsFile weights;
  std::string error;
  if (ParseWeightsFile(j, &weights, &error)) return "<accepted>";
  return error;
}

inline std::string TextError(const std::string& text) {
  Json j;
  std::string error;
  if (ParseJsonText(text, &j, &error)) return "<accepted>";
  return error;
}

inline std::string Format(const Json& j) {
  std::string text, error;
  EXPECT_TRUE(FormatJson(j, &text, &error)) << error;
  return text;
}

inline Json Reparse(const std::string& text) {
  Json j;
  std::string error;
  EXPECT_TRUE(ParseJsonText(text, &j, &error)) << error;
  return j;
}

inline std::uint64_t Bits(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return bits;
}

inline std::vector<std::uint64_t> Bits(const std::vector<double>& xs) {
  std::vector<std::uint64_t> out;
  for (double x : xs) out.push_back(Bits(x));
  return out;
}

inline double FromBits(std::uint64_t bits) {
  double x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

// Doubles that printing gets wrong most easily, then random bit patterns (a quarter of them
// subnormal), all finite.
inline std::vector<double> HardDoubles(std::size_t count, std::uint64_t seed) {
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
inline WeightsFile MakeWeights() {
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

inline Json WeightsJson() { return WeightsFileToJson(MakeWeights()); }

inline void ExpectSameProblem(const ProblemSpec& a, const ProblemSpec& b) {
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
  EXPECT_EQ(a.cost.control_origin, b.cost.control_origin);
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
  EXPECT_EQ(Bits(a.control_min), Bits(b.control_min));
  EXPECT_EQ(Bits(a.control_max), Bits(b.control_max));
}

inline void ExpectSameNetwork(const NetworkSpec& a, const NetworkSpec& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(a.blocks, b.blocks);
}

inline void ExpectSameConfig(const TrainingConfig& a, const TrainingConfig& b) {
  ExpectSameProblem(a.problem, b.problem);
  ExpectSameNetwork(a.state_network, b.state_network);
  ExpectSameNetwork(a.costate_network, b.costate_network);
  EXPECT_EQ(Bits(a.weights.terminal_state), Bits(b.weights.terminal_state));
  EXPECT_EQ(Bits(a.weights.costate), Bits(b.weights.costate));
  EXPECT_EQ(Bits(a.weights.terminal_costate), Bits(b.weights.terminal_costate));
  EXPECT_EQ(Bits(a.weights.relative_to_rest), Bits(b.weights.relative_to_rest));
  EXPECT_EQ(Bits(a.weights.stationarity), Bits(b.weights.stationarity));
  ASSERT_EQ(a.schedule.size(), b.schedule.size());
  for (std::size_t i = 0; i < a.schedule.size(); ++i) {
    EXPECT_EQ(a.schedule[i].solver, b.schedule[i].solver) << i;
    EXPECT_EQ(a.schedule[i].rounds, b.schedule[i].rounds) << i;
    EXPECT_EQ(a.schedule[i].iterations, b.schedule[i].iterations) << i;
    EXPECT_EQ(a.schedule[i].points, b.schedule[i].points) << i;
    EXPECT_EQ(Bits(a.schedule[i].time_power), Bits(b.schedule[i].time_power)) << i;
    EXPECT_EQ(a.schedule[i].precision, b.schedule[i].precision) << i;
    EXPECT_EQ(Bits(a.schedule[i].toward_rest.fraction), Bits(b.schedule[i].toward_rest.fraction)) << i;
    EXPECT_EQ(Bits(a.schedule[i].toward_rest.down_to), Bits(b.schedule[i].toward_rest.down_to)) << i;
  }
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.threads, b.threads);
  EXPECT_EQ(Bits(a.checkpoint_seconds), Bits(b.checkpoint_seconds));
  EXPECT_EQ(a.bars.terminal_error_median, b.bars.terminal_error_median);
  EXPECT_EQ(a.bars.terminal_error_p95, b.bars.terminal_error_p95);
  EXPECT_EQ(a.bars.cost_ratio_median, b.bars.cost_ratio_median);
}

inline void ExpectSameWeights(const WeightsFile& a, const WeightsFile& b) {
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

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

}  // namespace hion::model::format_test

#endif  // HION_TESTS_MODEL_FORMAT_FIXTURES_H_
