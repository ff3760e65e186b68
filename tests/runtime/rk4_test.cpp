// hion::Rk4Step (hion/rk4.h) against closed forms (the RK4 amplification factor, Simpson's rule
// for a cubic in t, fourth-order convergence) and its documented operation order bit for bit;
// hion::AllFinite (hion/finite.h).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "hion/finite.h"
#include "hion/rk4.h"
#include "hion/systems/van_der_pol.h"

namespace hion {
namespace {

// x' = λx: one RK4 step multiplies by 1 + z + z²/2 + z³/6 + z⁴/24, z = λh.
TEST(Rk4StepTest, LinearDecayGivesTheRk4AmplificationFactor) {
  for (double z : {-0.1, -0.7, 0.3, -2.5}) {
    const double lambda = -1.3, h = z / lambda;
    const auto f = [&](double, const std::array<double, 1>& x) {
      return std::array<double, 1>{lambda * x[0]};
    };
    const std::array<double, 1> x = Rk4Step(f, 0.4, h, std::array<double, 1>{2.0});
    const double expected = 2.0 * (1 + z + z * z / 2 + z * z * z / 6 + z * z * z * z / 24);
    EXPECT_NEAR(x[0], expected, 1e-15 * std::abs(expected)) << "z = " << z;
  }
}

// x' = 3t² + t³: RK4 of a pure quadrature is Simpson's rule, exact for cubics, so this checks
// the stage times t, t + h/2, t + h/2, t + h.
TEST(Rk4StepTest, TimeDependentQuadratureIsSimpsonsRule) {
  const auto f = [](double t, const std::array<double, 1>&) {
    return std::array<double, 1>{3 * t * t + t * t * t};
  };
  const double t = 1.25, h = 0.5;
  const auto F = [](double s) { return s * s * s + s * s * s * s / 4; };
  const std::array<double, 1> x = Rk4Step(f, t, h, std::array<double, 1>{0.0});
  EXPECT_NEAR(x[0], F(t + h) - F(t), 1e-14);
}

// The harmonic oscillator over one period: halving h divides the error by ~16.
TEST(Rk4StepTest, ConvergesWithOrderFour) {
  const auto f = [](double, const std::array<double, 2>& x) {
    return std::array<double, 2>{x[1], -x[0]};
  };
  const auto error = [&](int steps) {
    const double h = 2 * M_PI / steps;
    std::array<double, 2> x{1.0, 0.0};
    for (int s = 0; s < steps; ++s) x = Rk4Step(f, s * h, h, x);
    return std::hypot(x[0] - 1.0, x[1]);
  };
  const double ratio = error(40) / error(80);
  EXPECT_GT(ratio, 15.0);
  EXPECT_LT(ratio, 17.0);
}

// The operation order the header documents, written out: the transcription, the plants and the
// controller depend on it for bit-identical numbers.
template <class T>
void ExpectDocumentedOrder(T h) {
  const VanDerPol system;
  const ControlVector<T, 1> u{T(0.75)};
  const StateVector<T, 2> x{T(1.1), T(-0.4)};
  const T t = T(0.3);
  const auto f = [&](const StateVector<T, 2>& y) { return system.Dynamics(t, y, u); };
  const auto axpy = [](const StateVector<T, 2>& a, T s, const StateVector<T, 2>& b) {
    return StateVector<T, 2>{a[0] + s * b[0], a[1] + s * b[1]};
  };
  const auto k1 = f(x);
  const auto k2 = f(axpy(x, h / T(2), k1));
  const auto k3 = f(axpy(x, h / T(2), k2));
  const auto k4 = f(axpy(x, h, k3));
  StateVector<T, 2> expected;
  for (int i = 0; i < 2; ++i)
    expected[i] = x[i] + h / T(6) * (k1[i] + T(2) * (k2[i] + k3[i]) + k4[i]);
  const StateVector<T, 2> got = Rk4Step(system, u, t, h, x);  // VanDerPol: time-invariant
  EXPECT_EQ(got[0], expected[0]);
  EXPECT_EQ(got[1], expected[1]);
}

TEST(Rk4StepTest, FollowsTheDocumentedOperationOrderBitForBit) {
  for (double h : {1e-4, 1e-3, 0.37}) ExpectDocumentedOrder<double>(h);
  for (float h : {1e-4f, 1e-3f, 0.37f}) ExpectDocumentedOrder<float>(h);
}

// The system form is the generic form with f(t, y) = Dynamics(t, y, u).
TEST(Rk4StepTest, SystemFormCallsTheDynamics) {
  const VanDerPol system;
  const ControlVector<double, 1> u{-2.0};
  const StateVector<double, 2> x{0.2, 1.5};
  const auto generic = Rk4Step(
      [&](double t, const StateVector<double, 2>& y) { return system.Dynamics(t, y, u); }, 0.1,
      0.01, x);
  EXPECT_EQ(Rk4Step(system, u, 0.1, 0.01, x), generic);
}

TEST(AllFiniteTest, RejectsNaNAndInfinityAnywhere) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(AllFinite(std::array<double, 3>{1.0, -2.0, 1e308}));
  EXPECT_FALSE(AllFinite(std::array<double, 3>{1.0, nan, 0.0}));
  EXPECT_FALSE(AllFinite(std::array<float, 2>{0.0f, -std::numeric_limits<float>::infinity()}));
  EXPECT_FALSE(AllFinite(std::vector<double>{0.0, 0.0, inf}));
  EXPECT_TRUE(AllFinite(std::vector<double>{}));
}

}  // namespace
}  // namespace hion
