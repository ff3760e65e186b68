// hion-sim: the scenario reader (every rejection names its field, and nothing is written), the
// closed-loop metrics against an independent quadrature of the written trajectory, and the
// open-loop optimum against the double integrator's closed form.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hion/experiments/experiment.h"
#include "hion/experiments/scenario.h"
#include "hion/model/formats.h"
#include "saturated_optimum.h"

namespace hion::experiments {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

/// A valid short closed-loop scenario to break one field at a time.
Json GoodScenario() {
  return Json::parse(R"({
    "format": "hion-scenario", "version": 1, "mode": "closed-loop",
    "plant": {"system": "double_integrator"},
    "initial_state": [0.0, 0.0], "duration": 2.0,
    "references": [[0.0, 1.0], [1.5, 0.0]],
    "controller": {"kind": "hion", "weights": "weights/double-integrator.json"},
    "timing": {"tick": 0.001, "plant_substeps": 4, "sampling_period": 0.5}
  })");
}

/// The message of the first problem found by reading and preparing `j` ("" if none).
std::string Problem(const Json& j) {
  Scenario scenario;
  std::string error;
  if (!ParseScenario(j, "test", ".", &scenario, &error)) return error;
  PreparedScenario prepared;
  ExperimentOptions options;
  options.repo_directory = HION_SOURCE_DIR;
  if (!PrepareScenario(scenario, options, &prepared, &error)) return error;
  return "";
}

/// Asserts that `j` is rejected with a message that starts with `field` followed by ": ".
void ExpectRejected(const Json& j, const std::string& field, const std::string& also = "") {
  const std::string message = Problem(j);
  ASSERT_FALSE(message.empty()) << "accepted, expected a problem with " << field;
  EXPECT_EQ(message.rfind(field + ": ", 0), 0u) << message;
  if (!also.empty()) {
    EXPECT_NE(message.find(also), std::string::npos) << message;
  }
}

TEST(ScenarioReaderTest, AcceptsTheGoodScenario) { EXPECT_EQ(Problem(GoodScenario()), ""); }

TEST(ScenarioReaderTest, RejectsBadFieldsNamingThem) {
  Json j;
  j = GoodScenario(); j["format"] = "hion-weights";
  ExpectRejected(j, "format", "weights file");
  j = GoodScenario(); j["version"] = 2;
  ExpectRejected(j, "version", "unsupported");
  j = GoodScenario(); j["timming"] = j["timing"];
  ExpectRejected(j, "timming", "unknown field");
  j = GoodScenario(); j.erase("mode");
  ExpectRejected(j, "mode", "required");
  j = GoodScenario(); j["mode"] = "closed";
  ExpectRejected(j, "mode");
  j = GoodScenario(); j["plant"]["system"] = "pendulum";
  ExpectRejected(j, "plant.system", "unknown system");
  j = GoodScenario(); j["plant"]["constants"] = {{"mu", 1.0}};
  ExpectRejected(j, "plant.constants.mu", "unknown constant");
  j = GoodScenario(); j["initial_state"] = {0.0, 0.0, 0.0};
  ExpectRejected(j, "initial_state", "expected 2 numbers");
  j = GoodScenario(); j["references"] = Json::parse("[[0, 1], [0, 2]]");
  ExpectRejected(j, "references[1][0]", "increase");
  j = GoodScenario(); j["references"] = Json::parse("[[0.5, 1]]");
  ExpectRejected(j, "references[0][0]", "t = 0");
  j = GoodScenario(); j["duration"] = -1;
  ExpectRejected(j, "duration", "> 0");
  j = GoodScenario(); j["timing"]["sampling_period"] = 0.0015;
  ExpectRejected(j, "timing.sampling_period", "whole number of ticks");
  j = GoodScenario(); j["timing"]["sampling_period"] = "sometimes";
  ExpectRejected(j, "timing.sampling_period", "every tick");
  j = GoodScenario(); j["timing"]["plant_substeps"] = 0;
  ExpectRejected(j, "timing.plant_substeps");
  j = GoodScenario(); j["cost"] = Json::parse(R"({"referenced": [0], "state_weight": [0, 1, 2]})");
  ExpectRejected(j, "cost.state_weight", "expected 2 numbers");
  j = GoodScenario(); j["controller"]["kind"] = "lqr";
  ExpectRejected(j, "controller.kind", "expected one of");
  // Fields of the controller kind are checked when the controller is built, still before running.
  j = GoodScenario(); j["controller"]["hold"] = "mid";
  ExpectRejected(j, "controller.hold", "\"midpoint\"");
  j = GoodScenario(); j["controller"]["wieghts"] = "x.json";
  ExpectRejected(j, "controller.wieghts", "unknown field");
  j = GoodScenario(); j["controller"]["weights"] = "weights/no-such-file.json";
  ExpectRejected(j, "controller.weights", "file not found");
  j = GoodScenario(); j["controller"]["weights"] = "weights/vdp-compare.json";
  ExpectRejected(j, "controller.weights", "is a controller for van_der_pol");
  j = GoodScenario(); j["open_loop"] = Json::object();
  ExpectRejected(j, "open_loop", "open-loop");
  j = GoodScenario(); j["controller"]["actuator_limits"] = {{"u_min", {-1.0}}};
  ExpectRejected(j, "controller.actuator_limits.u_max", "required");
  j = GoodScenario(); j["controller"]["actuator_limits"] = {{"u_min", {1.0}}, {"u_max", {1.0}}};
  ExpectRejected(j, "controller.actuator_limits.u_max", "above u_min");
  j = GoodScenario(); j["controller"]["actuator_limits"] = {{"u_min", {-1.0, 0.0}}, {"u_max", {1.0}}};
  ExpectRejected(j, "controller.actuator_limits.u_min", "expected 1 number (one lower limit per control)");
  j = GoodScenario(); j["controller"]["saturated_commands"] = "replan";
  ExpectRejected(j, "controller.saturated_commands", "\"replan-from-model\"");
}

TEST(ScenarioReaderTest, RejectsBadRunsNamingThem) {
  Json j = GoodScenario();
  j["runs"] = Json::parse(R"([{"label": "a"}, {"label": "a"}])");
  ExpectRejected(j, "runs[1].label", "used twice");
  j["runs"] = Json::parse(R"([{"label": "a/b"}])");
  ExpectRejected(j, "runs[0].label");
  j["runs"] = Json::parse(R"([{"label": "a", "version": 2}])");
  ExpectRejected(j, "runs[0].version", "whole scenario");
  j["runs"] = Json::parse(R"([{"label": "a"}, {"label": "b", "timing": {"tick": 0}}])");
  const std::string message = Problem(j);
  EXPECT_EQ(message.rfind("runs[1] (label \"b\")", 0), 0u) << message;
  EXPECT_NE(message.find("timing.tick: expected a number > 0"), std::string::npos) << message;
}

TEST(ScenarioReaderTest, OpenLoopRules) {
  Json j = GoodScenario();
  j["mode"] = "open-loop";
  ExpectRejected(j, "references", "exactly one");
  j["references"] = Json::parse("[[0, 1]]");
  ExpectRejected(j, "duration", "open-loop");
  j.erase("duration");
  ExpectRejected(j, "timing", "open-loop");
  j.erase("timing");
  EXPECT_EQ(Problem(j), "");
  j["controller"]["hold"] = "none";  // the open loop plays no commands
  ExpectRejected(j, "controller.hold", "unknown field");
}

TEST(ScenarioReaderTest, SkipsAMissingWeightsFileOnlyWhenAsked) {
  Json j = GoodScenario();
  j["runs"] = Json::parse(R"([{"label": "there"},
      {"label": "missing", "skip_if_missing": true, "controller": {"weights": "weights/not-yet.json"}}])");
  Scenario scenario;
  std::string error;
  ASSERT_TRUE(ParseScenario(j, "test", ".", &scenario, &error)) << error;
  PreparedScenario prepared;
  ExperimentOptions options;
  options.repo_directory = HION_SOURCE_DIR;
  ASSERT_TRUE(PrepareScenario(scenario, options, &prepared, &error)) << error;
  std::vector<RunOutput> outputs;
  ASSERT_TRUE(RunScenario(prepared, &outputs, &error)) << error;
  ASSERT_EQ(outputs.size(), 2u);
  EXPECT_FALSE(outputs[0].skipped);
  EXPECT_TRUE(outputs[1].skipped);
  EXPECT_NE(outputs[1].metrics["skipped"].get<std::string>().find("not-yet.json"), std::string::npos);
  j["runs"][1].erase("skip_if_missing");
  ExpectRejected(j, "runs[1] (label \"missing\"): controller.weights", "file not found");
}

// ---------------------------------------------------------------------------------------------
// The tool.

std::string Quote(const std::string& s) { return "'" + s + "'"; }

int RunTool(const std::string& arguments) {
  const std::string command = Quote(HION_SIM_EXE) + " " + arguments + " > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

fs::path FreshDirectory(const std::string& name) {
  const fs::path dir = fs::path(HION_SIM_TEST_OUT) / name;
  fs::remove_all(dir);
  return dir;
}

std::string Data(const std::string& name) { return std::string(HION_SCENARIO_DATA_DIR) + "/" + name; }

TEST(HionSimToolTest, BadScenariosFailAndWriteNothing) {
  for (const char* name : {"bad-sampling-period.json", "bad-controller-field.json", "no-such-scenario.json"}) {
    const fs::path out = FreshDirectory(std::string("bad-") + name);
    EXPECT_EQ(RunTool(Quote(Data(name)) + " -o " + Quote(out.string())), 1) << name;
    EXPECT_FALSE(fs::exists(out)) << name << ": " << out;
  }
  EXPECT_EQ(RunTool("--no-such-option"), 2);
  EXPECT_EQ(RunTool(Quote(Data("short-closed-loop.json"))), 2);  // no -o
}

TEST(HionSimToolTest, ShippedScenariosAreValid) {
  const fs::path dir = fs::path(HION_SOURCE_DIR) / "examples/experiments/scenarios";
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    EXPECT_EQ(RunTool("--check " + Quote(entry.path().string())), 0) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 7);
}

/// A CSV with a header row, as columns by name.
struct Csv {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  int Column(const std::string& name) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return static_cast<int>(i);
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

Csv ReadCsv(const fs::path& path) {
  Csv csv;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::stringstream header(line);
  for (std::string cell; std::getline(header, cell, ',');) csv.names.push_back(cell);
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::vector<double> values;
    for (std::string cell; std::getline(row, cell, ',');) values.push_back(std::strtod(cell.c_str(), nullptr));
    EXPECT_EQ(values.size(), csv.names.size()) << line;
    csv.rows.push_back(values);
  }
  return csv;
}

Json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  return Json::parse(in);
}

// J of metrics.json comes from RK4 along with the plant; here it is recomputed from the written
// trajectory alone, by the trapezoid rule over each tick with that tick's (held) command and
// reference: the two agree to the trapezoid's O(tick^2) error.
TEST(HionSimToolTest, ClosedLoopCostAgreesWithTheTrajectory) {
  const fs::path out = FreshDirectory("short-closed-loop");
  ASSERT_EQ(RunTool(Quote(Data("short-closed-loop.json")) + " -o " + Quote(out.string())), 0);
  const Json metrics = ReadJson(out / "metrics.json");
  ASSERT_EQ(metrics["format"], "hion-metrics");
  ASSERT_EQ(metrics["runs"].size(), 1u);
  const Json& m = metrics["runs"][0];
  const Csv csv = ReadCsv(out / "trajectory.csv");
  const std::vector<std::string> expected = {"t", "x_0", "x_1", "x_h_0", "x_h_1", "u_0", "x_r_0",
                                             "lambda_0", "lambda_1", "observed", "replanned", "status"};
  EXPECT_EQ(csv.names, expected);
  ASSERT_EQ(csv.rows.size(), 4001u);
  // The state and control columns with the names and units the plant's system declares.
  for (const char* column : {"x_0", "x_1", "u_0"}) ASSERT_TRUE(m["variables"].contains(column)) << column;
  EXPECT_EQ(m["variables"]["x_1"]["name"], "q'");
  EXPECT_EQ(m["variables"]["x_1"]["unit"], "");
  EXPECT_EQ(m["variables"]["u_0"]["name"], "u");

  const Json& cost = m["cost"];
  const double w0 = cost["state_weight"][0], w1 = cost["state_weight"][1], we = cost["error_weight"][0],
               wu = cost["control_weight"][0];
  const int referenced = cost["referenced"][0];
  const int t = csv.Column("t"), x0 = csv.Column("x_0"), x1 = csv.Column("x_1"), u = csv.Column("u_0"),
            r = csv.Column("x_r_0"), observed = csv.Column("observed"), replanned = csv.Column("replanned"),
            lambda = csv.Column("lambda_1");
  auto lagrangian = [&](const std::vector<double>& at, const std::vector<double>& held) {
    const double e = at[referenced == 0 ? x0 : x1] - held[r];
    return w0 * at[x0] * at[x0] + w1 * at[x1] * at[x1] + we * e * e + wu * held[u] * held[u];
  };
  double j = 0.0, tracking = 0.0, max_u = 0.0;
  int observations = 0;
  for (std::size_t k = 0; k + 1 < csv.rows.size(); ++k) {
    const auto& a = csv.rows[k];
    const auto& b = csv.rows[k + 1];
    const double h = b[t] - a[t];
    j += 0.5 * h * (lagrangian(a, a) + lagrangian(b, a));
    const double ea = a[x0] - a[r], eb = b[x0] - a[r];
    tracking += 0.5 * h * (ea * ea + eb * eb);
  }
  for (const auto& row : csv.rows) {
    max_u = std::max(max_u, std::abs(row[u]));
    observations += row[observed] > 0.5;
    EXPECT_TRUE(std::isfinite(row[lambda]));  // Hion has co-states
  }
  EXPECT_NEAR(m["J"].get<double>(), j, 1e-5 * j);
  EXPECT_NEAR(m["tracking"].get<double>(), tracking, 1e-5 * tracking);
  EXPECT_NEAR(m["max_abs_u"].get<double>(), max_u, 1e-9 * max_u);  // the CSV has 10 digits
  EXPECT_EQ(observations, 5);  // t = 0, 1, 2, 3 and the last record, 4
  // The command's jumps at observations that kept the reference, from the CSV: count and max
  // (the p99 of 4 jumps is the largest).
  std::vector<double> jumps;
  for (std::size_t k = 1; k < csv.rows.size(); ++k)
    if (csv.rows[k][observed] > 0.5 && csv.rows[k][r] == csv.rows[k - 1][r])
      jumps.push_back(std::abs(csv.rows[k][u] - csv.rows[k - 1][u]));
  ASSERT_EQ(m["observation_jump"]["count"].get<std::size_t>(), jumps.size());
  ASSERT_FALSE(jumps.empty());
  const double largest = *std::max_element(jumps.begin(), jumps.end());
  EXPECT_NEAR(m["observation_jump"]["max"].get<double>(), largest, 1e-9 * (1 + largest));
  EXPECT_NEAR(m["observation_jump"]["p99"].get<double>(), largest, 1e-9 * (1 + largest));
  EXPECT_NEAR(m["observation_jump"]["relative_to_max_abs_u"]["max"].get<double>(), largest / max_u,
              1e-8);
  EXPECT_EQ(m["observations"].get<int>(), observations);
  // The reference changes at 2.5 s, between observations: a re-plan there, none elsewhere.
  const auto& at_change = csv.rows[2500];
  EXPECT_DOUBLE_EQ(at_change[t], 2.5);
  EXPECT_EQ(at_change[replanned], 1.0);
  EXPECT_EQ(at_change[observed], 0.0);
  EXPECT_EQ(m["replans"].get<int>(), 1);
  EXPECT_GT(m["compute"]["per_tick_median_s"].get<double>(), 0.0);
  EXPECT_GT(m["compute"]["per_second_of_operation"].get<double>(), 0.0);
}

// A scenario cost that measures the control from the equilibrium input: J is that of
// L = (q − x_r)² + q'²/10 + w (u − u_eq)², recomputed from the CSV with u_eq = x_r (Van der Pol
// rests at q under u = q: q'' = mu (1 − q²) q' − q + u), not with w u².
TEST(HionSimToolTest, ClosedLoopCostMeasuresTheControlFromTheEquilibriumInput) {
  const fs::path out = FreshDirectory("equilibrium-origin");
  fs::create_directories(out);
  const double w = 0.01;
  Json scenario = Json::parse(R"({
    "format": "hion-scenario", "version": 1, "name": "equilibrium-origin",
    "mode": "closed-loop", "plant": {"system": "van_der_pol", "constants": {"mu": 1.0}},
    "initial_state": [0.0, 0.0], "duration": 3.0, "references": [[0.0, 1.0], [1.5, -0.5]],
    "cost": {"referenced": [0], "state_weight": [0, 0.1], "error_weight": [1],
             "control_weight": [0.01], "control_origin": "equilibrium"},
    "controller": {"kind": "hion", "weights": "W"},
    "timing": {"tick": 0.001, "plant_substeps": 10, "sampling_period": 0.5}
  })");
  scenario["controller"]["weights"] = std::string(HION_SOURCE_DIR) + "/weights/vdp-compare.json";
  const fs::path file = out / "scenario.json";
  {
    std::ofstream f(file);
    f << scenario.dump(2);
  }
  ASSERT_EQ(RunTool(Quote(file.string()) + " -o " + Quote((out / "run").string())), 0);
  const Json m = ReadJson(out / "run" / "metrics.json")["runs"][0];
  EXPECT_EQ(m["cost"]["control_origin"], "equilibrium");
  const Csv csv = ReadCsv(out / "run" / "trajectory.csv");
  const int t = csv.Column("t"), x0 = csv.Column("x_0"), x1 = csv.Column("x_1"),
            u = csv.Column("u_0"), r = csv.Column("x_r_0");
  auto lagrangian = [&](const std::vector<double>& at, const std::vector<double>& held,
                        double u_eq) {
    const double e = at[x0] - held[r], d = held[u] - u_eq;
    return e * e + 0.1 * at[x1] * at[x1] + w * d * d;
  };
  double from_equilibrium = 0.0, from_zero = 0.0;
  for (std::size_t k = 0; k + 1 < csv.rows.size(); ++k) {
    const auto& a = csv.rows[k];
    const auto& b = csv.rows[k + 1];
    const double h = b[t] - a[t];
    from_equilibrium += 0.5 * h * (lagrangian(a, a, a[r]) + lagrangian(b, a, a[r]));
    from_zero += 0.5 * h * (lagrangian(a, a, 0.0) + lagrangian(b, a, 0.0));
  }
  const double tolerance = 1e-5 * from_equilibrium;  // the trapezoid's, as above
  EXPECT_NEAR(m["J"].get<double>(), from_equilibrium, tolerance);
  // Measured: the origins differ by 0.016 in J = 20.7 (vdp-compare's impulses dominate w u²).
  EXPECT_GT(std::abs(from_equilibrium - from_zero), 20 * tolerance)
      << "the two origins must give J farther apart than the tolerance, or this shows nothing";
}

// The double integrator with L = u^2/2 + q'^2 from (q0, v0) to q(T) = r, q'(T) free: with
// v = q', minimise ∫ v'^2/2 + v^2 subject to ∫ v = r - q0 and v(0) = v0. Euler–Lagrange with a
// multiplier μ for the integral: v'' = 2 v + μ, natural condition v'(T) = 0, so
// v = A cosh(a t) + B sinh(a t) - μ/2 with a = sqrt(2).
double DoubleIntegratorOptimalCost(double q0, double v0, double r, double horizon) {
  const double a = std::sqrt(2.0), c = std::cosh(a * horizon), s = std::sinh(a * horizon);
  // Unknowns A, B, m = μ/2:  A - m = v0;  A s + B c = 0;  (A s + B (c - 1)) / a - m T = r - q0.
  // With B = -A s / c:  A (s - s (c - 1) / c) / a - (A - v0) T = r - q0.
  const double coefficient = (s - s * (c - 1.0) / c) / a - horizon;
  const double amplitude = (r - q0 - v0 * horizon) / coefficient;
  const double b = -amplitude * s / c, m = amplitude - v0;
  const int n = 200000;
  double j = 0.0;
  for (int i = 0; i <= n; ++i) {  // Simpson
    const double t = horizon * i / n;
    const double v = amplitude * std::cosh(a * t) + b * std::sinh(a * t) - m;
    const double dv = a * (amplitude * std::sinh(a * t) + b * std::cosh(a * t));
    j += (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * (0.5 * dv * dv + v * v);
  }
  return j * horizon / (3.0 * n);
}

TEST(HionSimToolTest, OpenLoopOptimumMatchesTheClosedForm) {
  const fs::path out = FreshDirectory("open-loop");
  ASSERT_EQ(RunTool(Quote(Data("open-loop-double-integrator.json")) + " -o " + Quote(out.string())), 0);
  const Json m = ReadJson(out / "metrics.json")["runs"][0];
  ASSERT_TRUE(m["oracle"]["converged"].get<bool>()) << m["oracle"]["message"];
  const double exact = DoubleIntegratorOptimalCost(0.5, -0.3, 1.7, 2.0);
  // The transcription's piecewise-constant control on 400 intervals is a regular problem's
  // O(1/N^2) away from the continuous optimum, and never below it.
  EXPECT_NEAR(m["J_star"].get<double>(), exact, 1e-4 * exact);
  EXPECT_GE(m["J_star"].get<double>(), exact * (1 - 1e-9));
  // The shipped controller is near optimal there (RESULTS.md: J_h/J* median ~1.00).
  EXPECT_NEAR(m["J_h"].get<double>(), exact, 0.02 * exact);
  EXPECT_LT(m["terminal_error"].get<double>(), 1e-2);
  const Csv csv = ReadCsv(out / "trajectory.csv");
  ASSERT_EQ(csv.rows.size(), 401u);
  const auto& first = csv.rows.front();
  EXPECT_DOUBLE_EQ(first[csv.Column("x_h_0")], 0.5);  // the Taylor operator: x_h(0) = x_o exactly
  EXPECT_DOUBLE_EQ(first[csv.Column("x_dt_1")], -0.3);
  EXPECT_TRUE(std::isfinite(first[csv.Column("lambda_h_1")]));
  EXPECT_TRUE(std::isfinite(first[csv.Column("lambda_dt_1")]));
}

/// The shipped double-integrator weights with control bounds [lo, hi] written into their problem
/// (as if trained so), saved in a fresh directory `name`; the file's path.
std::string BoundedDoubleIntegratorWeights(const std::string& name, double lo, double hi) {
  model::WeightsFile weights;
  std::string error;
  EXPECT_TRUE(model::LoadWeightsFile(std::string(HION_SOURCE_DIR) + "/weights/double-integrator.json",
                                     &weights, &error))
      << error;
  weights.problem.control_min = {lo};
  weights.problem.control_max = {hi};
  weights.provenance.config.problem = weights.problem;
  const fs::path dir = FreshDirectory(name);
  fs::create_directories(dir);
  const std::string path = (dir / "bounded.json").string();
  EXPECT_TRUE(model::SaveWeightsFile(path, weights, &error)) << error;
  return path;
}

/// Reads, prepares and runs the scenario `j` in this process; the metrics of every run.
std::vector<Json> RunInProcess(const Json& j) {
  Scenario scenario;
  std::string error;
  EXPECT_TRUE(ParseScenario(j, "test", ".", &scenario, &error)) << error;
  PreparedScenario prepared;
  ExperimentOptions options;
  options.repo_directory = HION_SOURCE_DIR;
  EXPECT_TRUE(PrepareScenario(scenario, options, &prepared, &error)) << error;
  std::vector<RunOutput> outputs;
  EXPECT_TRUE(RunScenario(prepared, &outputs, &error)) << error;
  std::vector<Json> metrics;
  for (const RunOutput& o : outputs) metrics.push_back(o.metrics);
  return metrics;
}

// A controller trained with control bounds is limited to them by default, as the generated
// header's RecedingController is: the shipped double-integrator weights with bounds written
// into their problem (|u| <= 0.3, which their plan exceeds) run with every command inside, and
// the run says where the limits came from; with actuator_limits in the scenario, those win.
TEST(ScenarioRunTest, BoundedWeightsLimitTheHionKindsCommandsByDefault) {
  const std::string bounded = BoundedDoubleIntegratorWeights("bounded-weights", -0.3, 0.3);
  auto run = [&](const std::string& path, const Json* limits) {
    Json j = GoodScenario();
    j["controller"]["weights"] = path;
    if (limits) j["controller"]["actuator_limits"] = *limits;
    return RunInProcess(j).at(0);
  };
  const Json free = run(std::string(HION_SOURCE_DIR) + "/weights/double-integrator.json", nullptr);
  ASSERT_GT(free["max_abs_u"].get<double>(), 0.35) << "the case must exceed the bound";
  const Json limited = run(bounded, nullptr);
  EXPECT_LE(limited["max_abs_u"].get<double>(), 0.3);
  EXPECT_EQ(limited["controller"]["actuator_limits"]["from"], "weights");
  const Json wider = Json::parse(R"({"u_min": [-0.5], "u_max": [0.5]})");
  const Json given = run(bounded, &wider);
  EXPECT_GT(given["max_abs_u"].get<double>(), 0.3);
  EXPECT_LE(given["max_abs_u"].get<double>(), 0.5);
  EXPECT_FALSE(given["controller"].contains("actuator_limits"));
}

// The open-loop oracle solves the problem the controller was trained on, bounds included: the
// double-integrator weights with |u| <= 1 written in, under the scenario's cost L = u²/2 from
// rest to 1.6 in 2 s, give J* of the saturated closed form (tests/support/saturated_optimum.h:
// u = 1 then a ramp), above the unbounded optimum.
TEST(ScenarioRunTest, OpenLoopOracleIsBounded) {
  const std::string bounded = BoundedDoubleIntegratorWeights("bounded-open-loop", -1.0, 1.0);
  const Json j = Json::parse(R"({
    "format": "hion-scenario", "version": 1, "mode": "open-loop",
    "plant": {"system": "double_integrator"}, "initial_state": [0.0, 0.0],
    "references": [[0.0, 1.6]],
    "cost": {"referenced": [0], "state_weight": [0, 0], "error_weight": [0], "control_weight": [0.5]},
    "controller": {"kind": "hion", "weights": "W"},
    "open_loop": {"grid_intervals": 200, "oracle_intervals": 400},
    "runs": [{"label": "bounded"}, {"label": "free", "controller": {"weights": "F"}}]
  })");
  Json scenario_json = j;
  scenario_json["controller"]["weights"] = bounded;
  scenario_json["runs"][1]["controller"]["weights"] =
      std::string(HION_SOURCE_DIR) + "/weights/double-integrator.json";
  const std::vector<Json> runs = RunInProcess(scenario_json);
  ASSERT_EQ(runs.size(), 2u);
  const Json& m = runs[0];
  const Json& free = runs[1];
  ASSERT_TRUE(m["oracle"]["converged"].get<bool>()) << m["oracle"]["message"];
  const testing::SaturatedOptimum exact(0.0, 0.0, 1.6, 2.0, 1.0);
  ASSERT_GT(exact.SwitchTime(exact.c), 0.0) << "the case must saturate";
  EXPECT_NEAR(m["J_star"].get<double>(), exact.Cost(), 2e-3 * exact.Cost());
  // Above the unbounded optimum c²T³/6 = 0.48 (u = 0.6 (T − t), which starts at 1.2 > 1).
  EXPECT_NEAR(free["J_star"].get<double>(), 0.48, 1e-4);
  EXPECT_GT(m["J_star"].get<double>(), 0.48 * 1.005);
  EXPECT_EQ(m["controller"]["control_bounds"]["max"][0].get<double>(), 1.0);
  EXPECT_FALSE(free["controller"].contains("control_bounds"));
}

// The baselines solve the bounded problem of a bounded controller: with "cost_from" bounded
// weights (the double integrator's, bounds written in) ideal NMPC and SLMPC keep every move
// inside the box that their unbounded runs leave, and say so in the run's description; an
// explicit "control_bounds" replaces the weights' bounds.
TEST(ScenarioRunTest, BaselinesTakeTheControlBoundsOfCostFromWeights) {
  constexpr double kBound = 0.8;
  const std::string bounded = BoundedDoubleIntegratorWeights("bounded-baselines", -kBound, kBound);
  auto run = [&](Json controller) {
    Json j = GoodScenario();
    j["controller"] = controller;
    return RunInProcess(j).at(0);
  };
  const std::string unbounded = std::string(HION_SOURCE_DIR) + "/weights/double-integrator.json";
  for (const char* kind : {"ideal-nmpc", "slmpc"}) {
    Json controller = {{"kind", kind}, {"cost_from", unbounded}};
    if (std::string(kind) == "ideal-nmpc") controller["intervals"] = 40;
    const Json free = run(controller);
    ASSERT_GT(free["max_abs_u"].get<double>(), kBound * 1.05) << kind << ": the case must exceed the bound";
    EXPECT_FALSE(free["controller"].contains("control_bounds")) << kind;
    controller["cost_from"] = bounded;
    const Json limited = run(controller);
    EXPECT_LE(limited["max_abs_u"].get<double>(), kBound) << kind;
    EXPECT_GE(limited["max_abs_u"].get<double>(), kBound * (1 - 1e-12)) << kind << ": the box binds";
    EXPECT_EQ(limited["controller"]["control_bounds"]["max"][0].get<double>(), kBound) << kind;
    controller["control_bounds"] = Json::parse(R"({"min": [-1.2], "max": [null]})");
    const Json replaced = run(controller);
    EXPECT_TRUE(replaced["controller"]["control_bounds"]["max"][0].is_null()) << kind;
    EXPECT_GT(replaced["max_abs_u"].get<double>(), kBound) << kind;
  }
}

}  // namespace
}  // namespace hion::experiments
