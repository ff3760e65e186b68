// hion::RateLimited (runtime/include/hion/systems/rate_limited.h) against its definition: the
// wrapped system driven by v is the inner system driven by u(t) = u_0 + ∫ v dt, integrated here
// by plain RK4 with u(t) in closed form; its last state is f_k(t, x, u); its command round-trips.
// (The generic checks of checks/ — F_v against f_w, series, Hamiltonian, Jacobians — run on it
// as on every registered system.)
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>

#include "hion/systems/damped_pendulum.h"
#include "hion/systems/rate_limited.h"
#include "hion/systems/van_der_pol.h"

namespace hion {
namespace {

template <class System, std::size_t N>
std::array<double, N> Rk4(const System& s, double t, double h, const std::array<double, N>& x,
                          double (*u)(double)) {
  const auto f = [&](double tt, const std::array<double, N>& y) {
    return s.Dynamics(tt, y, ControlVector<double, 1>{u(tt)});
  };
  auto axpy = [](const std::array<double, N>& a, double k, const std::array<double, N>& b) {
    std::array<double, N> r;
    for (std::size_t i = 0; i < N; ++i) r[i] = a[i] + k * b[i];
    return r;
  };
  const auto k1 = f(t, x), k2 = f(t + h / 2, axpy(x, h / 2, k1)), k3 = f(t + h / 2, axpy(x, h / 2, k2)),
             k4 = f(t + h, axpy(x, h, k3));
  std::array<double, N> r;
  for (std::size_t i = 0; i < N; ++i) r[i] = x[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  return r;
}

// v(t) = cos 3t, so u(t) = u_0 + sin(3t)/3.
double V(double t) { return std::cos(3 * t); }
double U(double t) { return 0.7 + std::sin(3 * t) / 3; }

template <class Inner>
void ExpectWrapperIsTheInnerSystemUnderTheIntegratedCommand(const std::array<double, Inner::kStates>& x0) {
  using Wrapped = RateLimited<Inner>;
  const Wrapped wrapped;
  constexpr int n = Inner::kStates, p = Inner::kPrimitives;
  std::array<double, Wrapped::kStates> w = wrapped.ObservedState(0.0, x0, ControlVector<double, 1>{U(0)});
  std::array<double, n> x = x0;
  const double h = 1e-4;
  for (int k = 0; k < 20000; ++k) {  // 2 s
    w = Rk4(wrapped, k * h, h, w, &V);
    x = Rk4(Inner{}, k * h, h, x, &U);
  }
  const double t = 2.0;
  for (int i = 0; i < n; ++i) EXPECT_NEAR(w[i], x[i], 1e-9) << i;
  // The last block is q^(k) = f_k(t, x, u(t)); the command it implies is u(t).
  const auto f = Inner{}.Dynamics(t, x, ControlVector<double, 1>{U(t)});
  for (int i = 0; i < p; ++i) EXPECT_NEAR(w[n + i], f[n - p + i], 1e-8) << i;
  EXPECT_NEAR(wrapped.Command(t, w)[0], U(t), 1e-8);
}

TEST(RateLimitedTest, IsTheInnerSystemUnderTheIntegratedCommand) {
  ExpectWrapperIsTheInnerSystemUnderTheIntegratedCommand<VanDerPol>({1.0, -0.5});
  ExpectWrapperIsTheInnerSystemUnderTheIntegratedCommand<DampedPendulum>({0.4, 0.3});
}

TEST(RateLimitedTest, NameOrderAndConstants) {
  using W = RateLimited<VanDerPol>;
  EXPECT_STREQ(W::kName, "rate_limited_van_der_pol");
  EXPECT_EQ(W::kOrder, 3);
  EXPECT_EQ(W::kStates, 3);
  EXPECT_EQ(W::kControls, 1);
  W w;
  int visited = 0;
  w.VisitConstants([&](const char* name, double& value) {
    EXPECT_STREQ(name, "mu");
    value = 2.0;
    ++visited;
  });
  EXPECT_EQ(visited, 1);
  EXPECT_EQ(w.inner.mu, 2.0);
  // The command round-trips through the observed state: Command(ObservedState(x, u)) = u.
  const auto x = w.ObservedState(0.3, StateVector<double, 2>{1.5, -0.2}, ControlVector<double, 1>{-4.0});
  EXPECT_NEAR(w.Command(0.3, x)[0], -4.0, 1e-14);
}

}  // namespace
}  // namespace hion
