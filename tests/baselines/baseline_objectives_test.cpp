// The baselines' objectives against an independent fine quadrature of L along their own
// rollouts, with every term of L and the control term measured from the equilibrium input (the
// comparison's cost has no control weight, so no other test runs that term):
//
//  * PINC: PincMpc::Objective (L by 4-node Gauss–Legendre per window of the network's chained
//    prediction, plus the terminal penalty) against Simpson's rule on 400 panels per window of
//    the same network's prediction, L written out here; and the moves PINC solves for are a
//    minimum of that independent objective, not only of its own (pinc_test perturbs the moves
//    inside PINC's own objective);
//  * SLMPC: the cost it predicts of its plan, and the plan's nodes, against a plain RK4 with
//    Simpson's rule of Van der Pol written out here (tests/support/zoh_rollout.h) under its moves.
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hion/baselines/pinc.h"
#include "hion/baselines/slmpc.h"
#include "hion/cost.h"
#include "hion/systems/van_der_pol.h"
#include "zoh_rollout.h"

namespace hion::baselines {
namespace {

using Mpc = PincMpc<VanDerPol, SecondOrderCost>;
using Moves = std::array<double, Mpc::kMoves>;

constexpr double kStateWeight[2] = {0.1, 0.05}, kErrorWeight = 1.0, kControlWeight = 0.02;

/// L with every term, the control term from Van der Pol's equilibrium input at x_r (u = x_r
/// holds q = x_r at rest), as the cost below builds it.
SecondOrderCost FullCost() {
  SecondOrderCost cost;
  cost.referenced = {0};
  cost.state_weight = {kStateWeight[0], kStateWeight[1]};
  cost.error_weight = {kErrorWeight};
  cost.control_weight = {kControlWeight};
  EXPECT_TRUE(cost.control_origin.Set(VanDerPol{}, cost.referenced));
  return cost;
}

/// The same L, written out.
double LagrangianByHand(const std::array<double, 2>& x, double u, double x_r) {
  const double e = x[0] - x_r, d = u - x_r;
  return kStateWeight[0] * x[0] * x[0] + kStateWeight[1] * x[1] * x[1] + kErrorWeight * e * e +
         kControlWeight * d * d;
}

PincModel ShippedModel() {
  PincModel m;
  std::string error;
  EXPECT_TRUE(LoadPincModel(std::string(HION_WEIGHTS_DIR) + "/pinc-vdp.json", &m, &error)) << error;
  return m;
}

/// ½ (∫ L dt + ρ |x̂(T)[0] − x_r|²) along the network's chained windows, ∫ L by composite
/// Simpson on 400 panels per window: PINC's objective, computed without its code.
double PincObjectiveBySimpson(const PincModel& model, double rho, const std::array<double, 2>& x_o,
                              double x_r, const Moves& moves, int panels = 400) {
  const PincNetwork<2, 1> net(model);
  const double window = model.window;
  std::array<double, 2> x = x_o;
  double integral = 0.0;
  for (double u : moves) {
    double sum = 0.0;
    for (int i = 0; i <= panels; ++i) {
      const double t = window * i / panels;
      const auto xt = net.State(model.params.data(), t, x, std::array<double, 1>{u});
      sum += (i == 0 || i == panels ? 1.0 : (i % 2 ? 4.0 : 2.0)) * LagrangianByHand(xt, u, x_r);
    }
    integral += sum * window / (3.0 * panels);
    x = net.State(model.params.data(), window, x, std::array<double, 1>{u});
  }
  const double e = x[0] - x_r;
  return 0.5 * (integral + rho * e * e);
}

/// x̂(T)[0] − x_r of the network's chained windows.
double PincTerminalError(const PincModel& model, const std::array<double, 2>& x_o, double x_r,
                         const Moves& moves) {
  const PincNetwork<2, 1> net(model);
  std::array<double, 2> x = x_o;
  for (double u : moves) x = net.State(model.params.data(), model.window, x, std::array<double, 1>{u});
  return x[0] - x_r;
}

struct PincCase {
  std::array<double, 2> x_o;
  double x_r;
};
const PincCase kPincCases[] = {{{1.0, 0.0}, 0.0}, {{0.0, 0.0}, -0.5}, {{-0.5, 0.3}, 0.75},
                               {{0.2, -1.0}, 1.0}};

// PINC's objective is the independent quadrature of its own rollout, for arbitrary moves and for
// the moves it solves for (with ρ = 1 there, so that the running cost is not drowned by the
// terminal penalty of arbitrary moves); and the moves it solves for (ρ = 1e4, as it runs) are a
// minimum of the independent objective along every direction that keeps the terminal condition.
TEST(PincObjectiveTest, IsTheFineQuadratureOfLAlongItsOwnRolloutWithTheEquilibriumOrigin) {
  const PincModel model = ShippedModel();
  const PincMpcOptions options;
  PincMpcOptions unit_penalty;
  unit_penalty.terminal_weight = 1.0;
  const Moves arbitrary[] = {{0.0, 0.0, 0.0, 0.0, 0.0}, {3.0, -2.0, 1.0, 0.5, -0.25},
                             {-6.0, 7.5, -1.0, 2.0, 0.0}};
  for (const PincCase& c : kPincCases) {
    Mpc mpc(model, FullCost(), options);
    ASSERT_TRUE(mpc.valid()) << mpc.error();
    mpc.SetReference({c.x_r}, 0.0);
    ASSERT_EQ(mpc.Observe(c.x_o, 0.0) & (kStatusFallback | kStatusNoPlan), 0u);
    const Moves best = mpc.moves();
    const Mpc judged(model, FullCost(), unit_penalty);
    std::vector<Moves> all(std::begin(arbitrary), std::end(arbitrary));
    all.push_back(best);
    for (const Moves& moves : all) {
      const double own = judged.Objective(c.x_o, {c.x_r}, moves);
      const double oracle = PincObjectiveBySimpson(model, 1.0, c.x_o, c.x_r, moves);
      // Gauss–Legendre with 4 nodes per 0.5 s window against Simpson on 400 panels (converged:
      // 4000 panels agree to 1e-12): measured within 5e-6 relative, the largest for the largest
      // moves.
      EXPECT_NEAR(own, oracle, 3e-5 * oracle) << "x_r = " << c.x_r << ", moves[0] = " << moves[0];
      std::printf("  objective (rho = 1) %.9f, oracle %.9f: %.1e relative\n", own, oracle,
                  std::abs(own - oracle) / oracle);
    }
    // Directions that keep x̂(T) to first order: move k against move 0, by their sensitivities.
    const double rho = options.terminal_weight, h = 1e-6;
    const auto objective = [&](const Moves& m) {
      return PincObjectiveBySimpson(model, rho, c.x_o, c.x_r, m);
    };
    std::array<double, Mpc::kMoves> sensitivity;
    for (int k = 0; k < Mpc::kMoves; ++k) {
      Moves plus = best, minus = best;
      plus[k] += h;
      minus[k] -= h;
      sensitivity[k] = (PincTerminalError(model, c.x_o, c.x_r, plus) -
                        PincTerminalError(model, c.x_o, c.x_r, minus)) / (2 * h);
    }
    const double at_best = objective(best);
    for (int k = 1; k < Mpc::kMoves; ++k) {
      for (double delta : {-1e-2, 1e-2}) {
        Moves perturbed = best;
        perturbed[k] += delta;
        perturbed[0] -= delta * sensitivity[k] / sensitivity[0];
        bool inside = true;
        for (double u : perturbed) inside = inside && u >= mpc.u_min()[0] && u <= mpc.u_max()[0];
        if (!inside) continue;
        EXPECT_GT(objective(perturbed), at_best) << "move " << k << " + " << delta << ", x_r = " << c.x_r;
      }
    }
    std::printf("PINC from (%g, %g) to %g: objective %.9f, moves %.4f %.4f %.4f %.4f %.4f\n",
                c.x_o[0], c.x_o[1], c.x_r, at_best, best[0], best[1], best[2], best[3], best[4]);
  }
}

std::array<double, 2> VanDerPolByHand(const std::array<double, 2>& x, const ControlVector<double, 1>& u) {
  return {x[1], (1.0 - x[0] * x[0]) * x[1] - x[0] + u[0]};
}

// SLMPC's predicted cost and nodes are its moves played on Van der Pol, integrated here.
TEST(SlmpcObjectiveTest, PredictedCostIsTheFineQuadratureOfLAlongItsOwnRollout) {
  for (const PincCase& c : kPincCases) {
    Slmpc<VanDerPol, SecondOrderCost> slmpc(VanDerPol{}, FullCost(), SlmpcOptions{});
    slmpc.SetReference({c.x_r}, 0.0);
    slmpc.Observe(c.x_o, 0.0);
    ControlVector<double, 1> u;
    ASSERT_EQ(slmpc.Command(0.0, &u), kStatusOk);
    const SolveRecord& record = slmpc.stats().records.at(0);
    const auto& plan = slmpc.plan();
    const double x_r = c.x_r;
    const auto rollout = testing::RolloutZoh(
        VanDerPolByHand,
        [x_r](const std::array<double, 2>& x, const ControlVector<double, 1>& v) {
          return LagrangianByHand(x, v[0], x_r);
        },
        c.x_o, plan.moves, slmpc.options().sample_period, 1000);
    ASSERT_EQ(rollout.nodes.size(), plan.nodes.size());
    double node_error = 0.0;
    for (std::size_t k = 0; k < plan.nodes.size(); ++k)
      for (int i = 0; i < 2; ++i)
        node_error = std::max(node_error, std::abs(plan.nodes[k][i] - rollout.nodes[k][i]));
    std::printf("SLMPC from (%g, %g) to %g: predicted J %.10f, oracle %.10f, nodes within %.1e\n",
                c.x_o[0], c.x_o[1], c.x_r, record.predicted_cost, rollout.cost, node_error);
    EXPECT_NEAR(record.predicted_cost, rollout.cost, 1e-9 * rollout.cost) << "x_r = " << c.x_r;
    EXPECT_LT(node_error, 1e-9) << "x_r = " << c.x_r;
  }
}

}  // namespace
}  // namespace hion::baselines
