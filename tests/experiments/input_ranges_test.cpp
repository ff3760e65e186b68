// Issue #14 classes 1 and 2, reader side: a real-valued input that becomes a count, an index or
// a number of steps is range-checked where it is read, with the field named. Before, a scenario
// `--check` called valid made hion-sim divide by a sampling count that had wrapped to 0
// (SIGFPE), loop for ever over a huge duration or a near-zero horizon, and PincMpc index its
// chain with an overflowed window number (a segfault). Each case has its neighbour that is
// still accepted, so the bounds are where the documents say.
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hion/baselines/pinc.h"
#include "hion/baselines/slmpc.h"
#include "hion/cost.h"
#include "hion/experiments/experiment.h"
#include "hion/experiments/scenario.h"
#include "hion/model/formats.h"
#include "hion/model/json_text.h"
#include "hion/systems/double_integrator.h"
#include "hion/systems/van_der_pol.h"

namespace {

using ::testing::HasSubstr;
using Json = nlohmann::json;

Json GoodScenario() {
  return Json::parse(R"({
    "format": "hion-scenario", "version": 1, "mode": "closed-loop",
    "plant": {"system": "double_integrator"}, "initial_state": [0.0, 0.0], "duration": 0.5,
    "references": [[0.0, 1.0]],
    "controller": {"kind": "hion", "weights": "good.weights.json"},
    "timing": {"tick": 0.01, "plant_substeps": 2, "sampling_period": 0.1}})");
}

// "" when the scenario reads and prepares (every controller built), else the message.
std::string ScenarioError(const Json& j) {
  hion::experiments::Scenario scenario;
  std::string error;
  if (!hion::experiments::ParseScenario(j, "s", HION_REJECTED_INPUTS, &scenario, &error)) return error;
  hion::experiments::ExperimentOptions options;
  hion::experiments::PreparedScenario prepared;
  if (!hion::experiments::PrepareScenario(scenario, options, &prepared, &error)) return error;
  return "";
}

TEST(InputRanges, ScenarioTimingIsBoundedBeforeItBecomesACount) {
  EXPECT_EQ(ScenarioError(GoodScenario()), "");
  Json j = GoodScenario();
  // hion-sim's SIGFPE: a sampling period of 1e300 s wrapped its tick count to 0.
  j["timing"]["sampling_period"] = 1e300;
  EXPECT_THAT(ScenarioError(j), HasSubstr("timing.sampling_period: longer than the duration (0.5 s)"));
  j["timing"]["sampling_period"] = 0.6;
  EXPECT_THAT(ScenarioError(j), HasSubstr("timing.sampling_period: longer than the duration"));
  j["timing"]["sampling_period"] = 0.5;  // the whole duration: one observation
  EXPECT_EQ(ScenarioError(j), "");
  j["timing"]["sampling_period"] = 1e-300;
  EXPECT_THAT(ScenarioError(j), HasSubstr("timing.sampling_period: expected a whole number of ticks"));

  // hion-sim's hang: a very large tick in a duration as large (every command far beyond the
  // plan, bridged one horizon at a time).
  j = GoodScenario();
  j["duration"] = 1e30;
  j["timing"] = Json::parse(R"({"tick": 1e29, "sampling_period": 1e29})");
  EXPECT_THAT(ScenarioError(j), HasSubstr("duration: expected at most 1e6 s"));
  j["duration"] = 1e6;
  j["timing"] = Json::parse(R"({"tick": 1e5, "sampling_period": 1e5})");
  // A held command may not outlast the plan (the tick is longer than the 2 s horizon) ...
  EXPECT_THAT(ScenarioError(j), HasSubstr("timing.tick: the tick (100000.0 s) is longer than the horizon"));
  j["controller"]["hold"] = "none";  // ... but a command applied at its instant may.
  EXPECT_EQ(ScenarioError(j), "");
  j["duration"] = 1.000001e6;
  EXPECT_THAT(ScenarioError(j), HasSubstr("duration: expected at most 1e6 s"));

  // Plant steps: ticks × substeps.
  j = GoodScenario();
  j["duration"] = 100.0;
  j["timing"] = Json::parse(R"({"tick": 1e-3, "plant_substeps": 10000, "sampling_period": 0.1})");
  EXPECT_EQ(ScenarioError(j), "");  // 1e5 ticks × 1e4 = 1e9
  j["timing"]["plant_substeps"] = 10001;
  EXPECT_THAT(ScenarioError(j), HasSubstr("timing.plant_substeps: ticks × plant_substeps is 100000 × 10001"));
}

TEST(InputRanges, HorizonsAreBoundedWhereverTheyAreRead) {
  // A config's problem.horizon (hion-train accepted 1e-300 s, and its weights hung hion-sim).
  std::string text;
  ASSERT_TRUE(hion::model::ReadFile(std::string(HION_REJECTED_INPUTS) + "/good.config.json", &text, nullptr));
  Json config;
  ASSERT_TRUE(hion::model::ParseJsonText(text, &config, nullptr));
  const auto config_error = [&](double horizon) {
    Json c = config;
    c["problem"]["horizon"] = horizon;
    hion::model::TrainingConfig out;
    std::string error;
    return hion::model::ParseTrainingConfig(c, &out, &error) ? std::string() : error;
  };
  EXPECT_EQ(config_error(1e-3), "");
  EXPECT_EQ(config_error(1e4), "");
  for (double bad : {1e-300, 9.99e-4, 1.0001e4, 1e300}) {
    EXPECT_THAT(config_error(bad), HasSubstr("problem.horizon: expected a number of seconds in "
                                             "[0.001, 10000] (from the firmware's 1 ms tick to 10^4 s)"))
        << bad;
  }
  // A weights file's (the same reader: the shipped weights' 2 s is far inside).
  ASSERT_TRUE(hion::model::ReadFile(std::string(HION_REJECTED_INPUTS) + "/good.weights.json", &text, nullptr));
  Json weights;
  ASSERT_TRUE(hion::model::ParseJsonText(text, &weights, nullptr));
  weights["problem"]["horizon"] = 1e-9;
  weights["provenance"]["config"]["problem"]["horizon"] = 1e-9;
  hion::model::WeightsFile w;
  std::string error;
  EXPECT_FALSE(hion::model::ParseWeightsFile(weights, &w, &error));
  EXPECT_THAT(error, HasSubstr("problem.horizon: expected a number of seconds in [0.001, 10000]"));

  // A scenario's controller.horizon.
  Json j = GoodScenario();
  j["controller"] = Json::parse(R"({"kind": "ideal-nmpc", "cost_from": "good.weights.json", "horizon": 1e-9})");
  EXPECT_THAT(ScenarioError(j), HasSubstr("controller.horizon: expected a number of seconds in [0.001, 10000]"));
}

TEST(InputRanges, BaselineCountsAreCheckedBeforeTheConversion) {
  Json j = GoodScenario();
  j["duration"] = 1.0;
  j["timing"] = Json::parse(R"({"tick": 1e-8, "sampling_period": 0.1})");
  // ideal-nmpc: one interval per tick over the horizon (2 s / 1e-8 s would overflow an int).
  j["controller"] = Json::parse(R"({"kind": "ideal-nmpc", "cost_from": "good.weights.json"})");
  EXPECT_THAT(ScenarioError(j), HasSubstr("controller.horizon: gives 200000000 intervals of one tick; at most 1e6"));
  j["timing"]["tick"] = 2e-6;  // 1e6 intervals: the limit
  EXPECT_EQ(ScenarioError(j), "");
  j["controller"]["intervals"] = 10;  // given: the tick no longer counts
  // 2e7 ticks of 1e-7 s (1e-8 s would be 1e8 ticks, a trajectory of ~29 GB that the memory
  // estimate refuses on most machines).
  j["timing"]["tick"] = 1e-7;
  EXPECT_EQ(ScenarioError(j), "");

  // slmpc: horizon / sampling period moves.
  j = GoodScenario();
  j["duration"] = 10.0;
  j["timing"] = Json::parse(R"({"tick": 1e-3, "sampling_period": 1e-3})");
  j["controller"] = Json::parse(R"({"kind": "slmpc", "cost_from": "good.weights.json", "horizon": 1.0})");
  EXPECT_EQ(ScenarioError(j), "");  // 1000 moves
  j["controller"]["horizon"] = 1.001;
  EXPECT_THAT(ScenarioError(j), HasSubstr("controller.horizon: gives 1001"));
  EXPECT_THAT(ScenarioError(j), HasSubstr("expected 1 to 1000"));
  j["controller"]["horizon"] = 0.001;
  j["timing"]["sampling_period"] = 0.01;
  EXPECT_THAT(ScenarioError(j), HasSubstr("controller.horizon: gives 0 moves"));

  // The constructor itself never converts an absurd ratio (it was undefined behaviour).
  hion::baselines::SlmpcOptions options;
  options.horizon = 1e4;
  options.sample_period = 1e-300;
  const hion::baselines::Slmpc<hion::DoubleIntegrator, hion::SecondOrderCost> slmpc(
      hion::DoubleIntegrator(), hion::TrackingAndSpeedCost(), options);
  EXPECT_FALSE(slmpc.valid());
  EXPECT_EQ(slmpc.moves(), 0);
}

TEST(InputRanges, PincWindowIsBoundedAndTheMpcNeverIndexesBeyondItsChain) {
  std::string text;
  ASSERT_TRUE(hion::model::ReadFile(std::string(HION_WEIGHTS_DIR) + "/pinc-vdp.json", &text, nullptr));
  Json j;
  ASSERT_TRUE(hion::model::ParseJsonText(text, &j, nullptr));
  for (double bad : {1e-300, 1e-4, 2001.0, 1e300}) {
    Json w = j;
    w["window"] = bad;
    w["provenance"]["config"]["window"] = bad;
    std::string tampered, error;
    ASSERT_TRUE(hion::model::FormatJson(w, &tampered, nullptr));
    hion::baselines::PincWeightsFile out;
    const std::string path = std::string(HION_TEST_OUT) + "/input_ranges_pinc.json";
    ASSERT_TRUE(hion::model::WriteFileAtomically(path, tampered, nullptr));
    EXPECT_FALSE(hion::baselines::LoadPincWeightsFile(path, &out, &error)) << bad;
    EXPECT_THAT(error, HasSubstr("window: expected a number of seconds in [0.0002, 2000]")) << bad;
  }

  // PincMpc: commands far beyond the plan (here the shipped window, 0.5 s) return at once with
  // the last move and kStatusBeyondHorizon; before, the window number overflowed an int.
  hion::baselines::PincModel model;
  std::string error;
  ASSERT_TRUE(hion::baselines::LoadPincModel(std::string(HION_WEIGHTS_DIR) + "/pinc-vdp.json", &model, &error)) << error;
  hion::baselines::PincMpc<hion::VanDerPol, hion::SecondOrderCost> mpc(
      model, hion::TrackingAndSpeedCost(), hion::baselines::PincMpcOptions());
  ASSERT_TRUE(mpc.valid()) << mpc.error();
  mpc.SetReference({0.0}, 0.0);
  ASSERT_EQ(mpc.Observe({1.0, 0.0}, 0.0) & (hion::kStatusFallback | hion::kStatusNoPlan), 0u);
  std::array<double, 1> u{};
  std::array<double, 2> x{};
  const double last_move = mpc.moves()[4];
  // Inside the limit: the rollout continues with the last move, finite.
  EXPECT_EQ(mpc.Predict(10.0, &x, &u), static_cast<std::uint32_t>(hion::kStatusBeyondHorizon));
  EXPECT_EQ(u[0], last_move);
  EXPECT_TRUE(std::isfinite(x[0]) && std::isfinite(x[1]));
  const auto started = std::chrono::steady_clock::now();
  for (double t : {0.5 * hion::baselines::kPincMaxRolloutWindows, 1e9, 1.5e9, 1e12, 1e300}) {
    EXPECT_EQ(mpc.Command(t, &u), static_cast<std::uint32_t>(hion::kStatusBeyondHorizon)) << t;
    EXPECT_EQ(u[0], last_move) << t;
    mpc.Predict(t, &x, &u);
    EXPECT_TRUE(std::isnan(x[0])) << t;
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(), 5.0);
  // A re-plan after a gap of any length warm-starts from a clamped shift.
  EXPECT_EQ(mpc.Observe({1.0, 0.0}, 1e12) & hion::kStatusNoPlan, 0u);
  EXPECT_EQ(mpc.plan_time(), 1e12);
}

}  // namespace
