// The baselines of Table 1 bounded from both sides, through hion-sim's controller kinds (the
// path Table 1 takes): comparison_test's J_Hion / J_baseline <= 0.7 gets easier as a baseline
// gets worse, so a bug that degrades SLMPC or PINC while it still tracks would pass it.
//
//  * A linear problem with a known answer: the double integrator with L = (q − x_r)² + q'² +
//    u²/2, observed every move of 0.5 s, where SLMPC's plan and that of the ideal NMPC on the same
//    five-move grid are both the exact optimum over five zero-order-hold moves. The closed loop
//    is that optimum's first move replayed, computed here independently (the moves' exact
//    propagation, their cost by Gauss–Legendre quadrature exact for its polynomials, the KKT
//    system of the terminal condition), and both loops' J must equal it.
//  * Van der Pol (the comparison scenario's first 10 s): SLMPC and PINC against the ideal NMPC
//    with the same moves (five of 0.5 s), the best a five-move MPC of the exact plant does.
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "hion/experiments/experiment.h"
#include "hion/experiments/scenario.h"

namespace hion::experiments {
namespace {

using Json = nlohmann::json;

/// J of every run of a scenario, by label.
std::map<std::string, double> RunJ(const Json& j) {
  Scenario scenario;
  std::string error;
  std::map<std::string, double> out;
  EXPECT_TRUE(ParseScenario(j, "baseline-bounds", ".", &scenario, &error)) << error;
  PreparedScenario prepared;
  ExperimentOptions options;
  options.repo_directory = HION_SOURCE_DIR;
  EXPECT_TRUE(PrepareScenario(scenario, options, &prepared, &error)) << error;
  std::vector<RunOutput> outputs;
  EXPECT_TRUE(RunScenario(prepared, &outputs, &error)) << error;
  for (const RunOutput& o : outputs) {
    EXPECT_TRUE(o.metrics.at("finite").get<bool>()) << o.label;
    out[o.label] = o.metrics.at("J").get<double>();
  }
  return out;
}

// ---- the linear problem's answer, computed here --------------------------------------------

constexpr double kMove = 0.5;
constexpr int kMoves = 5;

/// State after one move u from (q, v) on q'' = u: exact.
std::array<double, 2> Move(const std::array<double, 2>& x, double u) {
  return {x[0] + x[1] * kMove + u * kMove * kMove / 2, x[1] + u * kMove};
}

/// ∫ (q − r)² + v² + u²/2 over one move: a polynomial of degree 4 in t, which 3-point
/// Gauss–Legendre integrates exactly.
double MoveCost(const std::array<double, 2>& x, double u, double r) {
  const double nodes[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)}, weights[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double t = 0.5 * kMove * (1.0 + nodes[i]);
    const double q = x[0] + x[1] * t + u * t * t / 2, v = x[1] + u * t;
    sum += weights[i] * ((q - r) * (q - r) + v * v + u * u / 2);
  }
  return 0.5 * kMove * sum;
}

/// The five-move plan's cost and end position from x.
double PlanCost(const std::array<double, 2>& x0, const Eigen::VectorXd& u, double r, double* q_end) {
  std::array<double, 2> x = x0;
  double j = 0.0;
  for (int k = 0; k < kMoves; ++k) {
    j += MoveCost(x, u(k), r);
    x = Move(x, u(k));
  }
  *q_end = x[0];
  return j;
}

/// The optimal first move from x towards r. J(U) = ½ Uᵀ H U + gᵀ U + c is quadratic and q(T) =
/// aᵀ U + b affine in the moves, so they come exactly from evaluations at 0, e_i, 2 e_i and
/// e_i + e_j; then the KKT system of min J subject to q(T) = r.
double FirstOptimalMove(const std::array<double, 2>& x, double r) {
  const auto unit = [](int i) { return Eigen::VectorXd::Unit(kMoves, i); };
  double b, q;
  const double c = PlanCost(x, Eigen::VectorXd::Zero(kMoves), r, &b);
  Eigen::VectorXd single(kMoves), g(kMoves), a(kMoves);
  Eigen::MatrixXd H(kMoves, kMoves);
  for (int i = 0; i < kMoves; ++i) {
    single(i) = PlanCost(x, unit(i), r, &q);
    a(i) = q - b;
    H(i, i) = PlanCost(x, 2.0 * unit(i), r, &q) - 2.0 * single(i) + c;
    g(i) = single(i) - c - 0.5 * H(i, i);
  }
  for (int i = 0; i < kMoves; ++i)
    for (int k = 0; k < kMoves; ++k)
      if (i != k) H(i, k) = PlanCost(x, unit(i) + unit(k), r, &q) - single(i) - single(k) + c;
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(kMoves + 1, kMoves + 1);
  kkt.topLeftCorner(kMoves, kMoves) = H;
  kkt.block(0, kMoves, kMoves, 1) = a;
  kkt.block(kMoves, 0, 1, kMoves) = a.transpose();
  Eigen::VectorXd rhs(kMoves + 1);
  rhs.head(kMoves) = -g;
  rhs(kMoves) = r - b;
  return kkt.fullPivLu().solve(rhs)(0);
}

// SLMPC and the ideal NMPC on the five-move grid, on a plant they model exactly: their closed
// loops' J is the optimal plan's first move replayed from every observation. Measured: SLMPC
// to 12 digits (its discretisation is exact), the ideal NMPC within 1e-9 (its transcription
// integrates the degree-4 L by RK4's stages, 50 steps per move; 4 steps gave 5e-8).
TEST(BaselineBoundsTest, LinearProblemLoopsAreTheFiveMoveOptimumReplayed) {
  const Json j = Json::parse(R"({
    "format": "hion-scenario", "version": 1, "mode": "closed-loop",
    "plant": {"system": "double_integrator"}, "initial_state": [0.0, 0.0], "duration": 10.0,
    "references": [[0.0, 1.0], [5.0, -0.5]],
    "cost": {"referenced": [0], "state_weight": [0, 1], "error_weight": [1], "control_weight": [0.5]},
    "controller": {"kind": "slmpc", "horizon": 2.5},
    "timing": {"tick": 0.001, "plant_substeps": 1, "sampling_period": 0.5},
    "runs": [{"label": "slmpc"},
             {"label": "ideal-nmpc", "controller": {"kind": "ideal-nmpc", "horizon": 2.5,
                                                    "intervals": 5, "substeps": 50}}]
  })");
  const std::map<std::string, double> J = RunJ(j);
  std::array<double, 2> x = {0.0, 0.0};
  double expected = 0.0;
  for (int sample = 0; sample < 20; ++sample) {
    const double r = sample < 10 ? 1.0 : -0.5;
    const double u = FirstOptimalMove(x, r);
    expected += MoveCost(x, u, r);
    x = Move(x, u);
  }
  std::printf("J: oracle %.12f, SLMPC %.12f, ideal NMPC (5 moves) %.12f\n", expected,
              J.at("slmpc"), J.at("ideal-nmpc"));
  EXPECT_NEAR(J.at("slmpc"), expected, 1e-8 * expected);
  EXPECT_NEAR(J.at("ideal-nmpc"), expected, 1e-8 * expected);
}

// Van der Pol: SLMPC and PINC both play five moves of 0.5 s, as the ideal NMPC on a five-interval
// grid does with the exact plant. Measured (10 s of the comparison scenario): SLMPC 2.4 % above
// it (its fixed point holds the terminal condition on the linearised model, not the plant),
// PINC 0.06 % below (its network's model error happens to help). The bands leave room for
// another compiler's rounding and little for a degraded baseline; the ideal NMPC itself is held
// above the calculus-of-variations infimum.
TEST(BaselineBoundsTest, VanDerPolBaselinesAgainstTheIdealNmpcWithTheSameMoves) {
  Json j = Json::parse(R"({
    "format": "hion-scenario", "version": 1, "mode": "closed-loop",
    "plant": {"system": "van_der_pol", "constants": {"mu": 1.0}}, "initial_state": [1.0, 0.0],
    "duration": 10.0, "references": [[0.0, 0.0], [5.0, -0.5]],
    "cost": {"referenced": [0], "state_weight": [0.0, 0.1], "error_weight": [1.0], "control_weight": [0.0]},
    "controller": {"kind": "slmpc", "horizon": 2.5},
    "timing": {"tick": 0.001, "plant_substeps": 10, "sampling_period": 0.5},
    "runs": [{"label": "slmpc"},
             {"label": "pinc", "controller": {"kind": "pinc", "model": "weights/pinc-vdp.json"}},
             {"label": "ideal-nmpc-5", "controller": {"kind": "ideal-nmpc", "horizon": 2.5,
                                                      "intervals": 5, "substeps": 200}}]
  })");
  const std::map<std::string, double> J = RunJ(j);
  const double five = J.at("ideal-nmpc-5");
  std::printf("J: ideal NMPC (5 moves) %.6f, SLMPC %.6f (x %.4f), PINC %.6f (x %.4f)\n", five,
              J.at("slmpc"), J.at("slmpc") / five, J.at("pinc"), J.at("pinc") / five);
  // The infimum of the two steps (1 → 0, 0 → −0.5) with a free velocity jump: e² coth(√10 T)/√10.
  const double omega = std::sqrt(10.0), infimum = 1.25 / (omega * std::tanh(omega * 2.5));
  EXPECT_GT(five, infimum);
  EXPECT_GE(J.at("slmpc") / five, 1.0);
  EXPECT_LE(J.at("slmpc") / five, 1.05);
  EXPECT_GE(J.at("pinc") / five, 0.99);
  EXPECT_LE(J.at("pinc") / five, 1.02);
}

}  // namespace
}  // namespace hion::experiments
