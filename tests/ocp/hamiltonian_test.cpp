// Hamiltonian H = L + lambda^T f: Jet-derived dH/dx and dH/du against central finite
// differences of H itself, for every system and every cost of the paper.
#include <gtest/gtest.h>

#include <cmath>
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

// The equilibrium input is checked against the dynamics, not against the control definition it
// is computed from: at rest on the reference under u_eq the state does not move, f = 0.
template <class System>
void ExpectEquilibriumInputHoldsTheSystemStill(const System& system, const char* name) {
  SecondOrderCost cost = TrackingCost(1.0);
  ASSERT_TRUE(cost.control_origin.Set(system, cost.referenced)) << name;
  for (double x_r : {-2.5, -0.3, 0.0, 0.7, 3.0}) {
    const ControlVector<double, 1> u_eq = cost.ControlOrigin(ReferenceVector<double, 1>{x_r});
    const auto f = system.Dynamics(0.0, StateVector<double, 2>{x_r, 0.0}, u_eq);
    EXPECT_NEAR(f[0], 0.0, 1e-14) << name << " at x_r = " << x_r;
    EXPECT_NEAR(f[1], 0.0, 1e-12 * (1.0 + std::abs(u_eq[0]))) << name << " at x_r = " << x_r;
  }
}

TEST(EquilibriumInputTest, HoldsEachSystemAtRestOnTheReference) {
  ExpectEquilibriumInputHoldsTheSystemStill(DoubleIntegrator{}, "double_integrator");
  ExpectEquilibriumInputHoldsTheSystemStill(VanDerPol{}, "van_der_pol");
  VanDerPol stiff;
  stiff.mu = 3.0;
  ExpectEquilibriumInputHoldsTheSystemStill(stiff, "van_der_pol mu = 3");
  DampedPendulum heavy;  // constants away from the defaults, so a copy that lost them shows
  heavy.mass = 2.0;
  heavy.length = 0.5;
  heavy.gravity = 3.7;
  ExpectEquilibriumInputHoldsTheSystemStill(heavy, "damped_pendulum");
}

TEST(EquilibriumInputTest, KnownValuesAndCopiesOutliveTheSystem) {
  // q'' = mu (1 − q²) q' − q + u holds q = x_r still with u = x_r; the pendulum
  // m l² q'' + b q' + m g l sin q = u with u = m g l sin(x_r); the double integrator with 0.
  SecondOrderCost cost = TrackingCost(1.0);
  {
    DampedPendulum pendulum;
    pendulum.mass = 2.0;
    pendulum.length = 0.5;
    ASSERT_TRUE(cost.control_origin.Set(pendulum, cost.referenced));
  }  // the system is gone; the cost keeps what it needs
  const SecondOrderCost copy = cost;
  EXPECT_DOUBLE_EQ(copy.ControlOrigin(ReferenceVector<double, 1>{0.4})[0],
                   2.0 * 9.81 * 0.5 * std::sin(0.4));
  ASSERT_TRUE(cost.control_origin.Set(VanDerPol{}, cost.referenced));
  EXPECT_DOUBLE_EQ(cost.ControlOrigin(ReferenceVector<double, 1>{-1.25})[0], -1.25);
  ASSERT_TRUE(cost.control_origin.Set(DoubleIntegrator{}, cost.referenced));
  EXPECT_EQ(cost.ControlOrigin(ReferenceVector<double, 1>{2.0})[0], 0.0);
  EXPECT_TRUE(SecondOrderCost{}.control_origin.empty());
  EXPECT_EQ(SecondOrderCost{}.ControlOrigin(ReferenceVector<double, 1>{2.0})[0], 0.0);
}

TEST(QuadraticCostTest, ControlTermsMeasuredFromTheEquilibriumInput) {
  SecondOrderCost cost = TrackingAndSpeedCost();
  cost.control_weight = {0.01};
  const SecondOrderCost from_zero = cost;
  ASSERT_TRUE(cost.control_origin.Set(VanDerPol{}, cost.referenced));
  const ReferenceVector<double, 1> r{0.75};
  // At rest on the reference under its equilibrium input (u = x_r on Van der Pol) L vanishes;
  // measured from 0 it charges w x_r² there, the term that moves a receding loop's rest point.
  EXPECT_EQ(cost(0.0, StateVector<double, 2>{0.75, 0.0}, r, ControlVector<double, 1>{0.75}), 0.0);
  EXPECT_DOUBLE_EQ(from_zero(0.0, StateVector<double, 2>{0.75, 0.0}, r,
                             ControlVector<double, 1>{0.75}), 0.01 * 0.5625);
  const StateVector<double, 2> x{1.5, -0.5};
  const ControlVector<double, 1> u{2.0};
  EXPECT_DOUBLE_EQ(cost(0.0, x, r, u), 0.5625 + 0.025 + 0.01 * 1.25 * 1.25);
  // The same through Jets (the trainer's type): value and gradient in u.
  using J = ceres::Jet<double, 1>;
  const J lj = cost(J(0.0), StateVector<J, 2>{J(1.5), J(-0.5)}, ReferenceVector<J, 1>{J(0.75)},
                    ControlVector<J, 1>{J(2.0, 0)});
  EXPECT_DOUBLE_EQ(lj.a, 0.5625 + 0.025 + 0.01 * 1.25 * 1.25);
  EXPECT_DOUBLE_EQ(lj.v[0], 2.0 * 0.01 * 1.25);
}

}  // namespace
}  // namespace hion::ocp
