// PINC baseline (baselines/include/hion/baselines/pinc.h): the prediction network, its trainer and
// its MPC, each against an independent oracle — finite differences and nested Jets for the Taylor
// time derivative, Jets through everything for the trainer's Jacobian, RK4 of the ODE (written
// here) for the shipped weights, perturbation of the moves for the MPC's optimality, the plant
// in closed loop (hion::sim::SimulateLoop) for tracking.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <ceres/ceres.h>

#include "hion/baselines/pinc.h"
#include "hion/cost.h"
#include "hion/initialization.h"
#include "hion/sim/closed_loop.h"
#include "hion/systems/van_der_pol.h"
#include "test_support.h"

namespace hion::baselines {
namespace {

using Network = PincNetwork<2, 1>;

/// Bounds on the shipped weights' one-window error vs RK4 (per state; about 2x the measured
/// figures, weights/README.md).
constexpr double kPincTestWindowRms[2] = {1e-3, 2.5e-3};
constexpr double kPincTestWindowMax[2] = {1.2e-2, 3.5e-2};
using Mpc = PincMpc<VanDerPol, SecondOrderCost>;

/// The comparison scenario's box and window with random weights.
PincModel RandomModel(int width, int depth, int blocks, std::uint64_t seed) {
  PincModel m;
  m.system = VanDerPol::kName;
  m.constants = {{"mu", 1.0}};
  m.window = 0.5;
  m.domain.state = {{-2.0, 2.0}, {-4.0, 4.0}};
  m.domain.control = {{-8.0, 8.0}};
  m.network = {width, depth, blocks};
  const Network network(m);
  m.params.resize(static_cast<std::size_t>(network.num_params()));
  InitializeUniform(network.net(), seed, m.params.data());
  // Larger than the default initialisation so that the derivative checks see curvature.
  for (double& p : m.params) p *= 2.0;
  return m;
}

PincModel ShippedModel() {
  PincModel m;
  std::string error;
  EXPECT_TRUE(LoadPincModel(std::string(HION_WEIGHTS_DIR) + "/pinc-vdp.json", &m, &error)) << error;
  return m;
}

/// Independent RK4 of the forced Van der Pol ODE (μ = 1) over `duration` with u held.
std::array<double, 2> Rk4VanDerPol(std::array<double, 2> x, double u, double duration, int steps) {
  auto f = [u](const std::array<double, 2>& y) {
    return std::array<double, 2>{y[1], (1.0 - y[0] * y[0]) * y[1] - y[0] + u};
  };
  const double h = duration / steps;
  for (int s = 0; s < steps; ++s) {
    const auto k1 = f(x);
    const auto k2 = f({x[0] + 0.5 * h * k1[0], x[1] + 0.5 * h * k1[1]});
    const auto k3 = f({x[0] + 0.5 * h * k2[0], x[1] + 0.5 * h * k2[1]});
    const auto k4 = f({x[0] + h * k3[0], x[1] + h * k3[1]});
    for (int i = 0; i < 2; ++i) x[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  return x;
}

TEST(PincNetworkTest, InitialConditionIsExact) {
  const PincModel m = RandomModel(16, 2, 1, 11);
  const Network net(m);
  testing::Rng rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const std::array<double, 2> x{rng.Uniform(-3, 3), rng.Uniform(-6, 6)};
    const std::array<double, 1> u{rng.Uniform(-10, 10)};
    const auto x0 = net.State(m.params.data(), 0.0, x, u);
    EXPECT_EQ(x0[0], x[0]);
    EXPECT_EQ(x0[1], x[1]);
  }
}

TEST(PincNetworkTest, TaylorTimeDerivativeMatchesNestedJetsAndFiniteDifferences) {
  const PincModel m = RandomModel(16, 2, 1, 12);
  const Network net(m);
  using J = ceres::Jet<double, 1>;
  const std::vector<J> jet_params(m.params.begin(), m.params.end());
  testing::Rng rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    const double t = rng.Uniform(0.0, 0.5);
    const std::array<double, 2> x{rng.Uniform(-2, 2), rng.Uniform(-4, 4)};
    const std::array<double, 1> u{rng.Uniform(-8, 8)};
    const auto series = net.StateSeries<1>(m.params.data(), t, x, u);
    // Forward-mode Jet in t through the plain (degree-0) network.
    const auto jet = net.State(jet_params.data(), J(t, 0),
                               std::array<J, 2>{J(x[0]), J(x[1])}, std::array<J, 1>{J(u[0])});
    const double h = 1e-5;
    const auto plus = net.State(m.params.data(), t + h, x, u);
    const auto minus = net.State(m.params.data(), t - h, x, u);
    for (int i = 0; i < 2; ++i) {
      const double d = series[i].derivative(1);
      const double value = net.State(m.params.data(), t, x, u)[i];
      EXPECT_NEAR(series[i].c[0], value, 1e-13 * (1.0 + std::abs(value)));
      EXPECT_NEAR(d, jet[i].v[0], 1e-12 * (1.0 + std::abs(d)));
      EXPECT_NEAR(d, (plus[i] - minus[i]) / (2 * h), 1e-6 * (1.0 + std::abs(d)));
    }
  }
}

TEST(PincTrainingTest, FastJacobianMatchesJetsThroughEverything) {
  const PincModel m = RandomModel(12, 2, 1, 13);
  const Network net(m);
  const VanDerPol system;
  testing::Rng rng(5);
  std::vector<PincSample<2, 1>> samples(6);
  for (auto& s : samples) {
    s.t = rng.Uniform(0.0, 0.5);
    s.x = {rng.Uniform(-2, 2), rng.Uniform(-4, 4)};
    s.u = {rng.Uniform(-8, 8)};
  }
  const double scale = 0.37;
  const PincPhysicsCost<VanDerPol> fast(&system, &net, scale, samples);
  const int p = net.num_params();
  std::vector<double> r_fast(12), j_fast(12 * p);
  const double* params[1] = {m.params.data()};
  double* jacobians[1] = {j_fast.data()};
  ASSERT_TRUE(fast.Evaluate(params, r_fast.data(), jacobians));
  for (std::size_t s = 0; s < samples.size(); ++s) {
    ceres::DynamicAutoDiffCostFunction<PincJetResidual<VanDerPol>, 16> oracle(
        new PincJetResidual<VanDerPol>{&system, &net, samples[s], scale});
    oracle.AddParameterBlock(p);
    oracle.SetNumResiduals(2);
    std::vector<double> r(2), jac(2 * p);
    double* jo[1] = {jac.data()};
    ASSERT_TRUE(oracle.Evaluate(params, r.data(), jo));
    double norm = 0.0;
    for (double v : jac) norm = std::max(norm, std::abs(v));
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(r_fast[2 * s + i], r[i], 1e-14 * (1 + std::abs(r[i])));
      for (int k = 0; k < p; ++k)
        ASSERT_NEAR(j_fast[(2 * s + i) * p + k], jac[i * p + k], 1e-11 * norm)
            << "sample " << s << " residual " << i << " weight " << k;
    }
  }
}

TEST(PincTrainingTest, TinyRunLowersTheLossTenfoldAndIsDeterministic) {
  PincTrainingConfig config;
  config.system = VanDerPol::kName;
  config.constants = {{"mu", 1.0}};
  config.window = 0.5;
  config.domain.state = {{-2.0, 2.0}, {-4.0, 4.0}};
  config.domain.control = {{-8.0, 8.0}};
  config.network = {8, 1, 1};
  model::StageSpec lbfgs, lm;
  lbfgs.solver = model::StageSpec::Solver::kLbfgs;
  lbfgs.rounds = 1;
  lbfgs.iterations = 60;
  lbfgs.points = 300;
  lm.solver = model::StageSpec::Solver::kLevenbergMarquardt;
  lm.rounds = 3;
  lm.iterations = 8;
  lm.points = 300;
  config.schedule = {lbfgs, lm};
  config.seed = 9;
  config.threads = 2;

  std::string error;
  std::vector<double> initial;
  ASSERT_TRUE(InitialPincParams(config, &initial, &error)) << error;
  PincWeightsFile a, b;
  ASSERT_TRUE(TrainPinc(config, {}, 50, &a, &error)) << error;
  ASSERT_TRUE(TrainPinc(config, {}, 50, &b, &error)) << error;

  // Loss (mean squared scaled residual) on fresh points, before and after.
  const Network net(a.model);
  const VanDerPol system;
  testing::Rng rng(77);
  std::vector<PincSample<2, 1>> samples(400);
  for (auto& s : samples) {
    s.t = rng.Uniform(0.0, 0.5);
    s.x = {rng.Uniform(-2, 2), rng.Uniform(-4, 4)};
    s.u = {rng.Uniform(-8, 8)};
  }
  const PincPhysicsCost<VanDerPol> f(&system, &net, 1.0, samples);
  auto loss = [&](const std::vector<double>& p) {
    std::vector<double> r(800);
    const double* blocks[1] = {p.data()};
    EXPECT_TRUE(f.Evaluate(blocks, r.data(), nullptr));
    double sum = 0.0;
    for (double v : r) sum += v * v;
    return sum / r.size();
  };
  const double before = loss(initial), after = loss(a.model.params);
  std::printf("tiny run: loss %.3e -> %.3e (%.0fx)\n", before, after, before / after);
  EXPECT_LE(after * 10.0, before);

  std::string text_a, text_b;
  ASSERT_TRUE(PincWeightsFileToText(a, &text_a, &error)) << error;
  ASSERT_TRUE(PincWeightsFileToText(b, &text_b, &error)) << error;
  EXPECT_EQ(text_a, text_b);

  // The file reads back to the same bytes.
  const std::string path = ::testing::TempDir() + "/pinc_tiny.json";
  ASSERT_TRUE(SavePincWeightsFile(path, a, &error)) << error;
  PincWeightsFile back;
  ASSERT_TRUE(LoadPincWeightsFile(path, &back, &error)) << error;
  std::string text_back;
  ASSERT_TRUE(PincWeightsFileToText(back, &text_back, &error)) << error;
  EXPECT_EQ(text_a, text_back);
}

TEST(PincFormatTest, ConfigReaderNamesTheFirstBadField) {
  const std::string good = R"({"format": "hion-pinc-config", "version": 1,
    "system": "van_der_pol", "constants": {"mu": 1.0}, "window": 0.5,
    "domain": {"state": [[-2, 2], [-4, 4]], "control": [[-8, 8]]},
    "network": {"width": 32, "depth": 2, "blocks": 1},
    "schedule": [{"solver": "lm", "rounds": 1, "iterations": 5, "points": 100}],
    "seed": 1, "threads": 2})";
  PincTrainingConfig c;
  std::string error;
  ASSERT_TRUE(ParsePincTrainingConfig(good, &c, &error)) << error;
  EXPECT_EQ(c.domain.control[0].hi, 8.0);
  auto bad = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    text.replace(text.find(from), from.size(), to);
    EXPECT_FALSE(ParsePincTrainingConfig(text, &c, &error));
    return error;
  };
  EXPECT_EQ(bad("\"threads\"", "\"thread\"").rfind("thread: unknown field", 0), 0u) << error;
  EXPECT_EQ(bad("[[-2, 2], [-4, 4]]", "[[-2, 2]]").rfind("domain.state: expected 2 intervals", 0), 0u)
      << error;
  EXPECT_EQ(bad("[-4, 4]", "[4, -4]").rfind("domain.state[1]: expected lo < hi", 0), 0u) << error;
  EXPECT_EQ(bad("\"mu\"", "\"nu\"").rfind("constants.nu: unknown constant", 0), 0u) << error;
  EXPECT_EQ(bad("\"lm\"", "\"bfgs\"").rfind("schedule[0].solver: unknown solver", 0), 0u) << error;
  EXPECT_EQ(bad("\"hion-pinc-config\"", "\"hion-config\"").rfind("format: expected", 0), 0u) << error;
  EXPECT_EQ(bad("\"window\": 0.5", "\"window\": 0").rfind("window: expected a number of seconds in [0.0002, 2000]", 0), 0u)
      << error;
}

// The shipped weights against RK4 on held-out points of the training box (a seed no training
// round or the stored held-out figures used). Tolerances: about 2x the measured values.
TEST(PincShippedWeightsTest, OneWindowMatchesRk4OnTheTrainingBox) {
  const PincModel m = ShippedModel();
  ASSERT_TRUE(CheckPincModel(m, 2, 1, nullptr));
  const Network net(m);
  testing::Rng rng(2024);
  double sq[2] = {0, 0}, worst[2] = {0, 0};
  const int n = 1000;
  for (int s = 0; s < n; ++s) {
    const std::array<double, 2> x{rng.Uniform(-2, 2), rng.Uniform(-4, 4)};
    const std::array<double, 1> u{rng.Uniform(-8, 8)};
    const auto xn = net.State(m.params.data(), m.window, x, u);
    const auto xo = Rk4VanDerPol(x, u[0], m.window, 400);
    for (int i = 0; i < 2; ++i) {
      const double e = std::abs(xn[i] - xo[i]);
      sq[i] += e * e;
      worst[i] = std::max(worst[i], e);
    }
  }
  const double rms[2] = {std::sqrt(sq[0] / n), std::sqrt(sq[1] / n)};
  std::printf("x̂(T_s) vs RK4, %d held-out points: rms (%.2e, %.2e), max (%.2e, %.2e)\n", n, rms[0],
              rms[1], worst[0], worst[1]);
  EXPECT_LE(rms[0], kPincTestWindowRms[0]);
  EXPECT_LE(rms[1], kPincTestWindowRms[1]);
  EXPECT_LE(worst[0], kPincTestWindowMax[0]);
  EXPECT_LE(worst[1], kPincTestWindowMax[1]);
}

// The held-out accuracy stored in the shipped weights is what EvaluatePinc() measures today, to
// the bit: a retrain of weights/pinc-vdp.config.json must give the same bytes, and this is the
// part of the file that depends on the ODE integration rather than on training.
TEST(PincShippedWeightsTest, StoredHeldOutAccuracyIsReproducedExactly) {
  PincWeightsFile shipped;
  std::string error;
  ASSERT_TRUE(LoadPincWeightsFile(std::string(HION_WEIGHTS_DIR) + "/pinc-vdp.json", &shipped,
                                  &error)) << error;
  const PincAccuracy& stored = shipped.provenance.held_out;
  PincAccuracy now;
  ASSERT_TRUE(EvaluatePinc(shipped.model, stored.samples, stored.seed, stored.windows, &now, &error))
      << error;
  EXPECT_EQ(now.window_rms, stored.window_rms);
  EXPECT_EQ(now.window_max, stored.window_max);
  EXPECT_EQ(now.rollout_rms, stored.rollout_rms);
  EXPECT_EQ(now.rollout_max, stored.rollout_max);
}

TEST(PincMpcTest, GuardsNoPlanFailedSolvesAndInvalidModels) {
  const PincModel m = ShippedModel();
  Mpc mpc(m, TrackingAndSpeedCost(), PincMpcOptions());
  ASSERT_TRUE(mpc.valid()) << mpc.error();
  std::array<double, 1> u{42.0};
  EXPECT_TRUE(mpc.Command(0.0, &u) & kStatusNoPlan);
  EXPECT_EQ(u[0], 0.0);
  EXPECT_EQ(mpc.Observe({NAN, 0.0}, 0.0), kStatusRejectedObservation);

  // A solve that fails (the rollout overflows from an absurd observation) keeps the plan.
  mpc.SetReference({0.0}, 0.0);
  ASSERT_EQ(mpc.Observe({1.0, 0.0}, 0.0) & (kStatusFallback | kStatusNoPlan), 0u);
  const auto plan = mpc.moves();
  EXPECT_TRUE(mpc.Observe({1e300, -1e300}, 0.5) & kStatusFallback);
  EXPECT_EQ(mpc.plan_time(), 0.0);
  EXPECT_EQ(mpc.moves(), plan);
  EXPECT_EQ(mpc.Command(0.6, &u) & (kStatusFallback | kStatusNoPlan), 0u);
  EXPECT_EQ(u[0], plan[1]);
  EXPECT_EQ(mpc.SolveStats().failures, 1);

  PincModel broken = m;
  broken.params.pop_back();
  Mpc invalid(broken, TrackingAndSpeedCost(), PincMpcOptions());
  EXPECT_FALSE(invalid.valid());
  EXPECT_TRUE(invalid.Observe({1.0, 0.0}, 0.0) & kStatusFallback);
  EXPECT_TRUE(std::isfinite(u[0]));
  EXPECT_TRUE(invalid.Command(0.1, &u) & kStatusNoPlan);
  EXPECT_EQ(u[0], 0.0);
}

// The solved moves are a (local) minimum of the MPC objective: every feasible perturbation of a
// single move raises it; the terminal condition holds to the penalty's tolerance.
TEST(PincMpcTest, MovesAreOptimalAndReachTheTerminalCondition) {
  const PincModel m = ShippedModel();
  Mpc mpc(m, TrackingAndSpeedCost(), PincMpcOptions());
  ASSERT_TRUE(mpc.valid()) << mpc.error();
  for (const auto& [x_o, x_r] : std::vector<std::pair<std::array<double, 2>, double>>{
           {{1.0, 0.0}, 0.0}, {{0.0, 0.0}, -0.5}, {{-0.5, 0.3}, 0.75}}) {
    Mpc fresh(m, TrackingAndSpeedCost(), PincMpcOptions());
    fresh.SetReference({x_r}, 0.0);
    const std::uint32_t status = fresh.Observe(x_o, 0.0);
    ASSERT_EQ(status & (kStatusFallback | kStatusNoPlan), 0u);
    const auto moves = fresh.moves();
    const double best = fresh.Objective(x_o, {x_r}, moves);
    for (int k = 0; k < Mpc::kMoves; ++k) {
      for (double delta : {-1e-2, 1e-2, -1e-1, 1e-1}) {
        auto perturbed = moves;
        perturbed[k] += delta;
        if (perturbed[k] < fresh.u_min()[0] || perturbed[k] > fresh.u_max()[0]) continue;
        EXPECT_GT(fresh.Objective(x_o, {x_r}, perturbed), best)
            << "move " << k << " + " << delta << " from x_o = (" << x_o[0] << ", " << x_o[1] << ")";
      }
    }
    const double terminal = fresh.TerminalError(x_o, {x_r}, moves)[0];
    EXPECT_LE(std::abs(terminal), 1e-5) << "x_r = " << x_r;
    std::printf("x_o = (%g, %g), x_r = %g: terminal error %.1e\n", x_o[0], x_o[1], x_r, terminal);
    // Beyond the plan's first window the command is the next move, and the prediction is the
    // chained rollout.
    std::array<double, 2> x;
    std::array<double, 1> u;
    fresh.Predict(0.75, &x, &u);
    EXPECT_EQ(u[0], moves[1]);
  }
}

TEST(PincMpcTest, ClosedLoopTracksTheFirstStep) {
  const PincModel m = ShippedModel();
  const SecondOrderCost cost = TrackingAndSpeedCost();
  Mpc mpc(m, cost, PincMpcOptions());
  ASSERT_TRUE(mpc.valid()) << mpc.error();
  sim::LoopOptions<1> options;
  options.duration = 6.0;
  options.sample_ticks = 500;
  options.references = {{0.0, {0.0}}, {5.0, {-0.5}}};
  const auto r = sim::SimulateLoop(VanDerPol{}, cost, mpc, {1.0, 0.0}, options);
  ASSERT_TRUE(r.finite);
  EXPECT_LE(r.max_abs_u, 8.0 + 1e-12);
  double before_step = 0.0;
  for (const auto& s : r.trace) {
    for (double v : s.u) ASSERT_TRUE(std::isfinite(v));
    if (s.t < 5.0 - 1e-9) before_step = std::abs(s.x[0] - s.x_r[0]);
    if (s.t >= 3.0 && s.t < 5.0 - 1e-9) {
      EXPECT_LE(std::abs(s.x[0]), 0.05) << "t = " << s.t;
    }
  }
  EXPECT_LE(before_step, 0.02);
  // Heading for the second reference one second after the step.
  EXPECT_LT(r.trace.back().x[0], -0.3);
  const auto stats = mpc.SolveStats();
  EXPECT_EQ(stats.failures, 0);
  EXPECT_GE(stats.solves, 12);
  std::printf("6 s closed loop: J = %.4f, max|u| = %.3f, %d solves, median %.2f ms, max %.2f ms\n",
              r.cost, r.max_abs_u, stats.solves, 1e3 * stats.median_seconds,
              1e3 * stats.max_seconds);
}

}  // namespace
}  // namespace hion::baselines
