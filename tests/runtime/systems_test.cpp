// Each system's dynamics f and control definition F_u (hion/system.h) against its equation of
// motion written out here by hand, independently of the header (paper §4): a sign or a constant
// wrong in either fails, also one made consistently in both (which the round trip
// Dynamics(Control(x̄)) alone would miss). Non-default constants, so that a constant dropped or
// swapped shows.
#include <gtest/gtest.h>

#include <cmath>

#include "hion/systems/damped_pendulum.h"
#include "hion/systems/double_integrator.h"
#include "hion/systems/van_der_pol.h"
#include "test_support.h"

namespace hion {
namespace {

using testing::Rng;

/// A system, its equation q'' = Acceleration(q, q', u) and that equation solved for u.
template <class System>
struct Equation;

template <>
struct Equation<DoubleIntegrator> {  // q'' = u
  static DoubleIntegrator Make() { return {}; }
  static double Acceleration(const DoubleIntegrator&, double, double, double u) { return u; }
  static double Force(const DoubleIntegrator&, double, double, double a) { return a; }
};

template <>
struct Equation<VanDerPol> {  // q'' = mu (1 - q^2) q' - q + u
  static VanDerPol Make() {
    VanDerPol s;
    s.mu = 0.7;
    return s;
  }
  static double Acceleration(const VanDerPol& s, double q, double v, double u) {
    return s.mu * (1 - q * q) * v - q + u;
  }
  static double Force(const VanDerPol& s, double q, double v, double a) {
    return a - s.mu * (1 - q * q) * v + q;
  }
};

template <>
struct Equation<DampedPendulum> {  // m l^2 q'' = u - b q' - m g l sin q
  static DampedPendulum Make() {
    DampedPendulum s;
    s.mass = 1.3;
    s.length = 0.6;
    s.damping = 0.25;
    s.gravity = 9.7;
    return s;
  }
  static double Acceleration(const DampedPendulum& s, double q, double v, double u) {
    return (u - s.damping * v - s.mass * s.gravity * s.length * std::sin(q)) /
           (s.mass * s.length * s.length);
  }
  static double Force(const DampedPendulum& s, double q, double v, double a) {
    return s.mass * s.length * s.length * a + s.damping * v +
           s.mass * s.gravity * s.length * std::sin(q);
  }
};

template <class System>
class SystemEquationTest : public ::testing::Test {};
using Systems = ::testing::Types<DoubleIntegrator, VanDerPol, DampedPendulum>;
TYPED_TEST_SUITE(SystemEquationTest, Systems);

double Relative(double a, double b) { return std::abs(a - b) / (1.0 + std::abs(b)); }

TYPED_TEST(SystemEquationTest, DynamicsIsTheEquationOfMotion) {
  using E = Equation<TypeParam>;
  const TypeParam system = E::Make();
  Rng rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    const double t = rng.Uniform(0, 5), q = rng.Uniform(-3, 3), v = rng.Uniform(-3, 3);
    const double u = rng.Uniform(-20, 20);
    const auto f = system.Dynamics(t, StateVector<double, 2>{q, v}, ControlVector<double, 1>{u});
    EXPECT_EQ(f[0], v) << "q' is the velocity state";
    EXPECT_LT(Relative(f[1], E::Acceleration(system, q, v, u)), 1e-12)
        << "q " << q << " q' " << v << " u " << u;
  }
}

TYPED_TEST(SystemEquationTest, ControlDefinitionIsTheEquationSolvedForU) {
  using E = Equation<TypeParam>;
  const TypeParam system = E::Make();
  Rng rng(6);
  for (int trial = 0; trial < 200; ++trial) {
    const double t = rng.Uniform(0, 5), q = rng.Uniform(-3, 3), v = rng.Uniform(-3, 3);
    const double a = rng.Uniform(-20, 20);
    const auto u = system.Control(t, DerivativeVector<double, 1, 2>{q, v, a});
    EXPECT_LT(Relative(u[0], E::Force(system, q, v, a)), 1e-12)
        << "q " << q << " q' " << v << " q'' " << a;
    // And the plant driven by that u accelerates as asked.
    const auto f = system.Dynamics(t, StateVector<double, 2>{q, v}, u);
    EXPECT_LT(Relative(f[1], a), 1e-12);
  }
}

// The defaults a file without "constants" gets (docs/formats.md's table of systems; Van der Pol's
// μ = 1 is the paper's, §4.2): the shipped weights were trained with them, so a changed default
// would silently give every such file another plant.
TEST(SystemDefaultsTest, AreTheDocumentedConstants) {
  EXPECT_EQ(VanDerPol{}.mu, 1.0);
  const DampedPendulum pendulum{};
  EXPECT_EQ(pendulum.mass, 1.0);
  EXPECT_EQ(pendulum.length, 1.0);
  EXPECT_EQ(pendulum.damping, 0.1);
  EXPECT_EQ(pendulum.gravity, 9.81);
}

// Names and units are optional members (hion/system.h): what a system declares is what the
// accessors give, and a system without them gets nullptr (the tools then use "x_i", no unit).
struct Unnamed {
  static constexpr int kStates = 2;
  static constexpr int kControls = 1;
};
TEST(SystemVariablesTest, NamesAndUnitsAreTheDeclaredOnesOrNone) {
  EXPECT_STREQ(StateName<DampedPendulum>(0), "θ");
  EXPECT_STREQ(StateName<DampedPendulum>(1), "θ'");
  EXPECT_STREQ(StateUnit<DampedPendulum>(0), "rad");
  EXPECT_STREQ(StateUnit<DampedPendulum>(1), "rad/s");
  EXPECT_STREQ(ControlName<DampedPendulum>(0), "torque");
  EXPECT_STREQ(ControlUnit<DampedPendulum>(0), "N m");
  EXPECT_STREQ(StateName<VanDerPol>(1), "q'");
  EXPECT_EQ(StateUnit<VanDerPol>(0), nullptr);  // the paper's variables are dimensionless
  EXPECT_STREQ(ControlName<DoubleIntegrator>(0), "u");
  EXPECT_EQ(StateName<Unnamed>(0), nullptr);
  EXPECT_EQ(StateUnit<Unnamed>(1), nullptr);
  EXPECT_EQ(ControlName<Unnamed>(0), nullptr);
  EXPECT_EQ(ControlUnit<Unnamed>(0), nullptr);
  static_assert(StateName<Unnamed>(0) == nullptr, "usable in constant expressions");
}

}  // namespace
}  // namespace hion
