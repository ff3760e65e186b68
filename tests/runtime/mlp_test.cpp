// The generator MLP: the topology against a plain, loop-by-loop re-implementation written here
// from the description in docs/method.md §2, and the Taylor-mode pass against nested ceres::Jet
// (orders <= 2) and finite differences (orders 3, 4).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <ceres/jet.h>

#include "hion/initialization.h"
#include "hion/mlp.h"
#include "test_support.h"

namespace hion {
namespace {

using testing::RelativeError;
using testing::Rng;

constexpr int kIn = 5, kOut = 2, kWidth = 8;
using Net = Mlp<kIn, kOut, kWidth>;

/// Plain reference: std::vector, explicit loops, SiLU from its definition. Templated on the
/// scalar so nested ceres::Jet (which Eigen's product kernels do not accept) can run through it.
template <class T>
std::vector<T> ReferenceForward(const std::vector<double>& params, int depth, int blocks,
                                const std::vector<T>& x) {
  std::size_t at = 0;
  auto linear = [&](const std::vector<T>& in, int out) {
    std::vector<T> y(static_cast<std::size_t>(out), Constant<T>(0));
    const std::size_t n = in.size();
    for (int r = 0; r < out; ++r)
      for (std::size_t c = 0; c < n; ++c) y[r] += Constant<T>(params[at + r * n + c]) * in[c];
    at += out * n;
    for (int r = 0; r < out; ++r) y[r] += Constant<T>(params[at + r]);
    at += out;
    return y;
  };
  auto silu = [](std::vector<T> v) {
    using std::exp;
    for (T& e : v) e = e / (Constant<T>(1) + exp(-e));
    return v;
  };
  std::vector<T> h = silu(linear(x, kWidth));
  for (int b = 0; b < blocks; ++b) {
    std::vector<T> f = h;
    for (int d = 0; d < depth; ++d) f = silu(linear(f, kWidth));
    for (int i = 0; i < kWidth; ++i) h[i] += f[i];
  }
  h = silu(h);
  h = silu(linear(h, kWidth / 2));
  std::vector<T> y = linear(h, kOut);
  EXPECT_EQ(at, params.size()) << "reference consumed a different number of parameters";
  return y;
}

class MlpTopologyTest : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(MlpTopologyTest, PlainForwardMatchesReference) {
  const auto [depth, blocks] = GetParam();
  const Net net(depth, blocks);
  std::vector<double> params(static_cast<std::size_t>(net.num_params()));
  InitializeUniform(net, 3, params.data());
  Rng rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    SeriesMatrix<double, kIn, 0> x;
    std::vector<double> xv(kIn);
    for (int i = 0; i < kIn; ++i) x(i, 0) = xv[i] = rng.Uniform(-3, 3);
    const auto y = net.Forward<0>(params.data(), x);
    const auto ref = ReferenceForward(params, depth, blocks, xv);
    for (int o = 0; o < kOut; ++o) EXPECT_LT(RelativeError(y(o, 0), ref[o], 1e-12), 1e-13);
  }
}

INSTANTIATE_TEST_SUITE_P(DepthsAndBlocks, MlpTopologyTest,
                         ::testing::Values(std::pair{2, 1}, std::pair{1, 0}, std::pair{3, 2},
                                           std::pair{1, 3}));

TEST(MlpTest, ParameterCountOfTheReferenceArchitecture) {
  // The paper-sized state generator of a second-order system with one reference:
  // in = 1 + 2 + 1, w = 20, depth 2, one block, exit 10, out 1.
  const Mlp<4, 1, 20> net;
  EXPECT_EQ(net.num_params(), (4 * 20 + 20) + 2 * (20 * 20 + 20) + (20 * 10 + 10) + (10 + 1));
}

TEST(MlpTest, DynamicWidthMatchesFixedWidth) {
  const Net fixed(2, 1);
  const Mlp<kIn, kOut, Eigen::Dynamic> dynamic(kWidth, 2, 1);
  ASSERT_EQ(fixed.num_params(), dynamic.num_params());
  std::vector<double> params(static_cast<std::size_t>(fixed.num_params()));
  InitializeUniform(fixed, 5, params.data());
  SeriesMatrix<double, kIn, 2> x = SeriesMatrix<double, kIn, 2>::Random();
  const auto a = fixed.Forward<2>(params.data(), x);
  const auto b = dynamic.Forward<2>(params.data(), x);
  for (int o = 0; o < kOut; ++o)
    for (int m = 0; m <= 2; ++m) EXPECT_LT(RelativeError(a(o, m), b(o, m), 1e-12), 1e-13);
}

// Input series x(t0 + e) = a + b e + c e^2 (a curve through input space).
struct Curve {
  std::vector<double> a, b, c;
  double At(int i, double e) const { return a[i] + b[i] * e + c[i] * e * e; }
};

TEST(MlpTest, TaylorModeMatchesNestedJetsAndFiniteDifferences) {
  const Net net(2, 1);
  std::vector<double> params(static_cast<std::size_t>(net.num_params()));
  InitializeUniform(net, 6, params.data());
  Rng rng(7);
  Curve curve;
  for (int i = 0; i < kIn; ++i) {
    curve.a.push_back(rng.Uniform(-2, 2));
    curve.b.push_back(rng.Uniform(-1, 1));
    curve.c.push_back(rng.Uniform(-1, 1));
  }
  SeriesMatrix<double, kIn, 4> x = SeriesMatrix<double, kIn, 4>::Zero();
  for (int i = 0; i < kIn; ++i) {
    x(i, 0) = curve.a[i];
    x(i, 1) = curve.b[i];
    x(i, 2) = curve.c[i];
  }
  const auto y = net.Forward<4>(params.data(), x);

  // Nested Jets through the reference implementation: value, first and second derivative along
  // the curve at e = 0.
  using J1 = ceres::Jet<double, 1>;
  using J2 = ceres::Jet<J1, 1>;
  const J2 e(J1(0.0, 0), 0);
  std::vector<J2> xj;
  for (int i = 0; i < kIn; ++i)
    xj.push_back(J2(J1(curve.a[i])) + J2(J1(curve.b[i])) * e + J2(J1(curve.c[i])) * e * e);
  const auto yj = ReferenceForward(params, 2, 1, xj);
  for (int o = 0; o < kOut; ++o) {
    EXPECT_LT(RelativeError(y(o, 0), yj[o].a.a, 1e-12), 1e-13);
    EXPECT_LT(RelativeError(y(o, 1), yj[o].a.v[0], 1e-12), 1e-12);
    EXPECT_LT(RelativeError(2.0 * y(o, 2), yj[o].v[0].v[0], 1e-12), 1e-12);
  }

  // Orders 3 and 4: central difference of the order below, from Taylor passes at e = +-h.
  const double h = 1e-4;
  auto series_at = [&](double shift) {
    SeriesMatrix<double, kIn, 4> xs = SeriesMatrix<double, kIn, 4>::Zero();
    for (int i = 0; i < kIn; ++i) {
      xs(i, 0) = curve.At(i, shift);
      xs(i, 1) = curve.b[i] + 2 * curve.c[i] * shift;
      xs(i, 2) = curve.c[i];
    }
    return net.Forward<4>(params.data(), xs);
  };
  const auto yp = series_at(h), ym = series_at(-h);
  for (int o = 0; o < kOut; ++o) {
    // d/de of (m-1)! y_{m-1} = m! y_m
    const double fd3 = (2.0 * yp(o, 2) - 2.0 * ym(o, 2)) / (2 * h);
    const double fd4 = (6.0 * yp(o, 3) - 6.0 * ym(o, 3)) / (2 * h);
    EXPECT_LT(RelativeError(6.0 * y(o, 3), fd3, 1e-3), 1e-6);
    EXPECT_LT(RelativeError(24.0 * y(o, 4), fd4, 1e-3), 1e-6);
  }
}

}  // namespace
}  // namespace hion
