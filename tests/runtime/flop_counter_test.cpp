// The FLOP counter of bench/ (hion::bench::CountingScalar) against counts derived by hand from
// the algorithms (Cauchy product, matrix-vector product), and its values against plain double:
// the benchmark tables divide times by these counts, so a counter that miscounted, or that ran
// a different computation than double does, would make every FLOP/s figure wrong.
#include "hion/bench/flop_counter.h"

#include <cmath>
#include <cstdint>
#include <random>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Core>

#include "hion/systems/van_der_pol.h"
#include "hion/taylor.h"
#include "hion/tmano.h"

namespace {

using hion::bench::CountFlops;
using hion::bench::CountingScalar;
using hion::bench::FlopCounts;

TEST(FlopCounter, CountsEachScalarOperationOnceAndComputesWhatDoubleComputes) {
  const CountingScalar a(1.25), b(-0.5), c(3.0);
  CountingScalar r;
  const FlopCounts counts = CountFlops([&] { r = a * b + c; });
  EXPECT_EQ(r.value(), 1.25 * -0.5 + 3.0);
  EXPECT_EQ(counts.mul, 1u);
  EXPECT_EQ(counts.add, 1u);
  EXPECT_EQ(counts.fma_able, 1u);  // the add consumes a product
  EXPECT_EQ(counts.flops(), 2u);

  const FlopCounts others = CountFlops([&] {
    using std::exp;
    r = exp(-(a / b - c));
    (void)(r < a);
  });
  EXPECT_EQ(r.value(), std::exp(-(1.25 / -0.5 - 3.0)));
  EXPECT_EQ(others.div, 1u);
  EXPECT_EQ(others.sub, 1u);
  EXPECT_EQ(others.fma_able, 0u);  // a quotient is not a product
  EXPECT_EQ(others.neg, 1u);
  EXPECT_EQ(others.exp, 1u);
  EXPECT_EQ(others.cmp, 1u);
  EXPECT_EQ(others.flops(), 2u);  // negation, exp and comparison are not FLOPs
  EXPECT_EQ(others.special(), 1u);
}

// c_m = sum_{j=0..m} a_j b_{m-j}: m + 1 products and m sums per coefficient, so
// (K+1)(K+2)/2 multiplications and K(K+1)/2 additions in all.
template <int K>
void ExpectCauchyProductCounts() {
  hion::Taylor<CountingScalar, K> a, b, r;
  for (int m = 0; m <= K; ++m) {
    a.c[m] = CountingScalar(1.0 + m);
    b.c[m] = CountingScalar(0.5 - m);
  }
  const FlopCounts counts = CountFlops([&] { r = a * b; });
  EXPECT_EQ(counts.mul, static_cast<std::uint64_t>((K + 1) * (K + 2) / 2)) << "K = " << K;
  EXPECT_EQ(counts.add, static_cast<std::uint64_t>(K * (K + 1) / 2)) << "K = " << K;
  EXPECT_EQ(counts.flops(), static_cast<std::uint64_t>((K + 1) * (K + 1))) << "K = " << K;
}

TEST(FlopCounter, CauchyProductCountsAreTheAlgorithmsOwn) {
  ExpectCauchyProductCounts<0>();
  ExpectCauchyProductCounts<1>();
  ExpectCauchyProductCounts<2>();
  ExpectCauchyProductCounts<5>();
}

// Eigen treats CountingScalar as a non-vectorisable scalar, so a fixed 3x4 matrix times a
// vector is 3 rows of 4 products and 3 sums: 12 multiplications, 9 additions.
TEST(FlopCounter, EigenMatrixVectorProductIsCountedInFull) {
  Eigen::Matrix<CountingScalar, 3, 4> w;
  Eigen::Matrix<CountingScalar, 4, 1> x;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) w(i, j) = CountingScalar(0.1 * (i + 1) - 0.2 * j);
  for (int j = 0; j < 4; ++j) x(j) = CountingScalar(1.0 + j);
  Eigen::Matrix<CountingScalar, 3, 1> y;
  const FlopCounts counts = CountFlops([&] { y.noalias() = w.lazyProduct(x); });
  EXPECT_EQ(counts.mul, 12u);
  EXPECT_EQ(counts.add, 9u);
  EXPECT_EQ(counts.flops(), 21u);
  for (int i = 0; i < 3; ++i) {
    double expected = 0.0;
    for (int j = 0; j < 4; ++j) expected += w(i, j).value() * x(j).value();
    EXPECT_DOUBLE_EQ(y(i).value(), expected);
  }
}

TEST(FlopCounter, CountsAreThreadLocal) {
  const FlopCounts counts = CountFlops([] {
    std::thread other([] {
      CountingScalar s(0.0);
      for (int i = 0; i < 100; ++i) s += CountingScalar(i);
    });
    other.join();
    CountingScalar t = CountingScalar(2.0) * CountingScalar(3.0);
    (void)t;
  });
  EXPECT_EQ(counts.flops(), 1u);
  EXPECT_EQ(counts.mul, 1u);
}

// A whole T-mano evaluation on CountingScalar computes the plan that double computes (to the
// rounding of Eigen's vectorised exp in the double instance), and its FLOP count does not depend
// on the input (the figures in bench/ are per evaluation, whatever the state).
TEST(FlopCounter, TManoEvaluationMatchesDoubleAndItsCountIsInputIndependent) {
  using Model = hion::TMano<hion::VanDerPol, 1, 20>;
  const Model model(hion::VanDerPol{}, {0}, Model::StateGenerator(), Model::CostateGenerator());
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 0.3);
  std::vector<double> params(static_cast<std::size_t>(model.num_params()));
  for (double& p : params) p = normal(rng);
  std::vector<CountingScalar> counting_params(params.begin(), params.end());

  const auto close = [](const CountingScalar& a, double b) {
    return std::abs(a.value() - b) <= 1e-12 * (1.0 + std::abs(b));
  };
  std::uniform_real_distribution<double> box(-2.0, 2.0);
  std::uint64_t first_flops = 0;
  for (int sample = 0; sample < 5; ++sample) {
    const double t_hat = 0.5 * (box(rng) + 2.0);
    const hion::StateVector<double, 2> x_o{box(rng), box(rng)};
    hion::ReferenceVector<double, 1> x_r;
    x_r[0] = box(rng);
    const auto expected = model.Evaluate<2, true>(params.data(), t_hat, x_o, x_r);
    const hion::StateVector<CountingScalar, 2> cx_o{CountingScalar(x_o[0]), CountingScalar(x_o[1])};
    hion::ReferenceVector<CountingScalar, 1> cx_r;
    cx_r[0] = CountingScalar(x_r[0]);
    Model::PredictionType<CountingScalar, 2> plan;
    const FlopCounts counts = CountFlops([&] {
      plan = model.Evaluate<2, true>(counting_params.data(), CountingScalar(t_hat), cx_o, cx_r);
    });
    for (int i = 0; i < 2; ++i) {
      EXPECT_TRUE(close(plan.State()[i], expected.State()[i])) << "sample " << sample;
      EXPECT_TRUE(close(plan.Costate()[i], expected.Costate()[i])) << "sample " << sample;
    }
    EXPECT_TRUE(close(plan.Control()[0], expected.Control()[0])) << "sample " << sample;
    ASSERT_GT(counts.flops(), 0u);
    if (sample == 0) first_flops = counts.flops();
    EXPECT_EQ(counts.flops(), first_flops) << "sample " << sample;
  }
}

}  // namespace
