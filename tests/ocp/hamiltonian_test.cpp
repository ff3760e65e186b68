// Hamiltonian H = L + lambda^T f: Jet-derived dH/dx and dH/du against central finite
// differences of H itself, for every system and every cost of the paper.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include <ceres/jet.h>

#include "hion/cost.h"
#include "hion/ocp/hamiltonian.h"
#include "hion/systems/damped_pendulum.h"
#include "hion/systems/double_integrator.h"
#include "hion/systems/van_der_pol.h"
#include "test_support.h"

namespace hion::ocp {
namespace {

using testing::RelativeError;
using testing::Rng;

struct NamedCost {
  std::string name;
  SecondOrderCost cost;
};

std::vector<NamedCost> PaperCosts() {
  return {{"control_and_speed", ControlAndSpeedCost()},
          {"speed", SpeedCost(0.7)},
          {"tracking", TrackingCost(1.3)},
          {"tracking_and_speed", TrackingAndSpeedCost()}};
}

template <class System>
class HamiltonianTest : public ::testing::Test {};
using Systems = ::testing::Types<DoubleIntegrator, VanDerPol, DampedPendulum>;
TYPED_TEST_SUITE(HamiltonianTest, Systems);

TYPED_TEST(HamiltonianTest, GradientsMatchFiniteDifferences) {
  const TypeParam system{};
  Rng rng(11);
  for (const NamedCost& c : PaperCosts()) {
    for (int trial = 0; trial < 50; ++trial) {
      const double t = rng.Uniform(0, 5);
      StateVector<double, 2> x{rng.Uniform(-5, 5), rng.Normal() * 2};
      ReferenceVector<double, 1> x_r{x[0] + rng.Normal()};
      ControlVector<double, 1> u{rng.Normal() * 3};
      const StateVector<double, 2> lambda{rng.Normal(), rng.Normal()};
      const auto g = HamiltonianGradients(system, c.cost, t, x, x_r, u, lambda);
      auto h_of = [&](const StateVector<double, 2>& xx, const ControlVector<double, 1>& uu) {
        return Hamiltonian(system, c.cost, t, xx, x_r, uu, lambda);
      };
      const double step = 1e-6;
      for (int i = 0; i < 2; ++i) {
        auto xp = x, xm = x;
        xp[i] += step;
        xm[i] -= step;
        const double fd = (h_of(xp, u) - h_of(xm, u)) / (2 * step);
        EXPECT_LT(RelativeError(g.dx[i], fd, 1.0), 1e-7) << c.name << " dH/dx" << i;
      }
      auto up = u, um = u;
      up[0] += step;
      um[0] -= step;
      const double fd = (h_of(x, up) - h_of(x, um)) / (2 * step);
      EXPECT_LT(RelativeError(g.du[0], fd, 1.0), 1e-7) << c.name << " dH/du";
    }
  }
}

// The closed forms of the paper's two systems with L = u^2/2 + x_1^2, written out by hand here
// only as an independent check of the Jet machinery on a case with a known answer.
TEST(HamiltonianClosedFormTest, VanDerPolWithControlAndSpeedCost) {
  const VanDerPol vdp{};
  const SecondOrderCost cost = ControlAndSpeedCost();
  const StateVector<double, 2> x{1.5, -0.5}, lambda{0.3, -0.8};
  const ControlVector<double, 1> u{0.25};
  const auto g = HamiltonianGradients(vdp, cost, 0.0, x, {0.0}, u, lambda);
  // H = u^2/2 + x1^2 + l0 x1 + l1 (mu (1 - x0^2) x1 - x0 + u)
  const double dx0 = lambda[1] * (-2.0 * vdp.mu * x[0] * x[1] - 1.0);
  const double dx1 = 2.0 * x[1] + lambda[0] + lambda[1] * vdp.mu * (1.0 - x[0] * x[0]);
  EXPECT_NEAR(g.dx[0], dx0, 1e-15);
  EXPECT_NEAR(g.dx[1], dx1, 1e-15);
  EXPECT_NEAR(g.du[0], u[0] + lambda[1], 1e-15);
}

// The trainer differentiates dH/dx again with respect to weights: T = Jet (Jet of Jet inside).
TEST(HamiltonianJetTest, GradientsComposeWithJetScalars) {
  using J = ceres::Jet<double, 1>;
  const VanDerPol vdp{};
  const SecondOrderCost cost = TrackingAndSpeedCost();
  const double x0 = 0.7;
  const auto g = HamiltonianGradients(vdp, cost, J(0.0), StateVector<J, 2>{J(x0, 0), J(-0.4)},
                                      ReferenceVector<J, 1>{J(0.2)}, ControlVector<J, 1>{J(1.1)},
                                      StateVector<J, 2>{J(0.5), J(-0.9)});
  auto dx1_of = [&](double x0v) {
    return HamiltonianGradients(vdp, cost, 0.0, StateVector<double, 2>{x0v, -0.4},
                                ReferenceVector<double, 1>{0.2}, ControlVector<double, 1>{1.1},
                                StateVector<double, 2>{0.5, -0.9})
        .dx[1];
  };
  const double step = 1e-6;
  const double fd = (dx1_of(x0 + step) - dx1_of(x0 - step)) / (2 * step);
  EXPECT_NEAR(g.dx[1].a, dx1_of(x0), 1e-15);
  EXPECT_LT(RelativeError(g.dx[1].v[0], fd, 1.0), 1e-8);
}

TEST(QuadraticCostTest, PaperCostsEvaluateTheirFormulas) {
  const StateVector<double, 2> x{1.5, -0.5};
  const ReferenceVector<double, 1> r{0.25};
  const ControlVector<double, 1> u{2.0};
  EXPECT_DOUBLE_EQ(ControlAndSpeedCost()(0.0, x, r, u), 0.5 * 4.0 + 0.25);
  EXPECT_DOUBLE_EQ(SpeedCost(3.0)(0.0, x, r, u), 3.0 * 0.25);
  EXPECT_DOUBLE_EQ(TrackingCost(2.0)(0.0, x, r, u), 2.0 * 1.5625);
  EXPECT_DOUBLE_EQ(TrackingAndSpeedCost()(0.0, x, r, u), 1.5625 + 0.025);
  EXPECT_TRUE(ControlAndSpeedCost().IsShiftInvariant(0));
  SecondOrderCost position_cost = ControlAndSpeedCost();
  position_cost.state_weight[0] = 1.0;
  EXPECT_FALSE(position_cost.IsShiftInvariant(0));
}

}  // namespace
}  // namespace hion::ocp
