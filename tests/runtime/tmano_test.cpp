// T-mano forward pass: structural guarantees (paper §3.2) on random weights, for every system.
//
// Oracles: the observed state itself (initial condition), the plant's own dynamics f (ODE
// residual), finite differences of lower-order outputs of the forward pass (time derivatives),
// and the translated problem (Theorem 2).
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include <ceres/jet.h>

#include "hion/systems/damped_pendulum.h"
#include "hion/systems/double_integrator.h"
#include "hion/systems/van_der_pol.h"
#include "hion/tmano.h"
#include "test_support.h"

namespace hion {
namespace {

using testing::RandomParams;
using testing::RelativeError;
using testing::Rng;

constexpr double kHorizon = 2.5;

template <class System>
class TManoTest : public ::testing::Test {
 protected:
  using Model = TMano<System>;
  TManoTest()
      : model_(System{}, {0}, typename Model::StateGenerator(),
               typename Model::CostateGenerator()),
        params_(RandomParams(model_, 42)) {}

  /// (x_o, x_r) from the paper's training distribution.
  struct Sample {
    StateVector<double, 2> x_o;
    ReferenceVector<double, 1> x_r;
  };
  Sample Draw(Rng& rng) const {
    Sample s;
    s.x_o = {rng.Uniform(-5, 5), rng.Normal()};
    s.x_r = {s.x_o[0] + rng.Normal()};
    return s;
  }

  Model model_;
  std::vector<double> params_;
};

using Systems = ::testing::Types<DoubleIntegrator, VanDerPol, DampedPendulum>;
TYPED_TEST_SUITE(TManoTest, Systems);

TYPED_TEST(TManoTest, InitialConditionHoldsExactly) {
  Rng rng(1);
  for (int trial = 0; trial < 200; ++trial) {
    const auto s = this->Draw(rng);
    const auto p = this->model_.template Evaluate<3>(this->params_.data(), 0.0, s.x_o, s.x_r);
    const auto x = p.State();
    EXPECT_EQ(x[0], s.x_o[0]);
    EXPECT_EQ(x[1], s.x_o[1]);
  }
}

TYPED_TEST(TManoTest, PredictedTrajectorySatisfiesTheOdeWithItsControl) {
  const TypeParam plant{};
  Rng rng(2);
  double worst = 0.0, worst_rate = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    const auto s = this->Draw(rng);
    for (int i = 0; i <= 20; ++i) {
      const double t = kHorizon * i / 20;
      const auto p = this->model_.template Evaluate<2>(this->params_.data(), t, s.x_o, s.x_r);
      const auto x = p.State();
      const auto f = plant.Dynamics(t, x, p.Control());
      const double acceleration = p.primitive[0].derivative(2);
      // Residual of x'' = f_1(x, u) relative to the size of the terms that cancel in it.
      const double scale = std::abs(acceleration) + std::abs(p.Control()[0]) + std::abs(x[0]) +
                           std::abs(x[1]) * (1.0 + x[0] * x[0]) + 1.0;
      worst = std::max(worst, std::abs(acceleration - f[1]) / scale);
      // And the plan's state moves as the plant would: its central difference in t̂, from
      // two more forward passes (not from the Taylor coefficients), is f.
      const double h = 1e-5;
      const auto ahead = this->model_.template Evaluate<2>(this->params_.data(), t + h, s.x_o, s.x_r);
      const auto behind = this->model_.template Evaluate<2>(this->params_.data(), t - h, s.x_o, s.x_r);
      for (int k = 0; k < 2; ++k) {
        const double rate = (ahead.State()[k] - behind.State()[k]) / (2 * h);
        worst_rate = std::max(worst_rate, RelativeError(rate, f[k], 1.0));
      }
    }
  }
  EXPECT_LT(worst, 1e-13);
  EXPECT_LT(worst_rate, 1e-6);
}

// Each derivative that the Taylor pass returns against a central difference of the derivative
// one order below, from the same forward pass at t ± h.
TYPED_TEST(TManoTest, TimeDerivativesMatchFiniteDifferences) {
  constexpr int K = 5;  // state to 5th order; control and co-state to 3rd
  const double h = 1e-5;
  Rng rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const auto s = this->Draw(rng);
    const double t = rng.Uniform(0.1, kHorizon);
    const double* w = this->params_.data();
    const auto at = this->model_.template Evaluate<K>(w, t, s.x_o, s.x_r);
    const auto plus = this->model_.template Evaluate<K>(w, t + h, s.x_o, s.x_r);
    const auto minus = this->model_.template Evaluate<K>(w, t - h, s.x_o, s.x_r);
    auto check = [&](const auto& a, const auto& ap, const auto& am, int order, const char* what) {
      const double fd = (ap.derivative(order - 1) - am.derivative(order - 1)) / (2 * h);
      EXPECT_LT(RelativeError(a.derivative(order), fd, 1.0), 1e-7)
          << what << " derivative " << order << " at t = " << t << ": taylor "
          << a.derivative(order) << " vs finite difference " << fd;
    };
    for (int m = 1; m <= K; ++m) check(at.primitive[0], plus.primitive[0], minus.primitive[0], m, "x");
    for (int m = 1; m <= K - 2; ++m) {
      check(at.control[0], plus.control[0], minus.control[0], m, "u");
      check(at.costate[0], plus.costate[0], minus.costate[0], m, "lambda0");
      check(at.costate[1], plus.costate[1], minus.costate[1], m, "lambda1");
    }
  }
}

TYPED_TEST(TManoTest, SkippingTheCostateLeavesStateAndControlUnchanged) {
  Rng rng(4);
  const auto s = this->Draw(rng);
  const auto with = this->model_.template Evaluate<3, true>(this->params_.data(), 1.3, s.x_o, s.x_r);
  const auto without = this->model_.template Evaluate<3, false>(this->params_.data(), 1.3, s.x_o, s.x_r);
  for (int m = 0; m <= 3; ++m) EXPECT_EQ(with.primitive[0][m], without.primitive[0][m]);
  for (int m = 0; m <= 1; ++m) EXPECT_EQ(with.control[0][m], without.control[0][m]);
}

TYPED_TEST(TManoTest, FloatModelTracksDouble) {
  std::vector<float> paramsf(this->params_.begin(), this->params_.end());
  Rng rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const auto s = this->Draw(rng);
    const double t = rng.Uniform(0, kHorizon);
    const auto pd = this->model_.template Evaluate<2>(this->params_.data(), t, s.x_o, s.x_r);
    const StateVector<float, 2> xo{static_cast<float>(s.x_o[0]), static_cast<float>(s.x_o[1])};
    const ReferenceVector<float, 1> xr{static_cast<float>(s.x_r[0])};
    const auto pf = this->model_.template Evaluate<2>(paramsf.data(), static_cast<float>(t), xo, xr);
    EXPECT_LT(RelativeError(pf.Control()[0], pd.Control()[0], 1.0), 1e-4);
    EXPECT_LT(RelativeError(pf.State()[0], pd.State()[0], 1.0), 1e-5);
    EXPECT_LT(RelativeError(pf.Costate()[1], pd.Costate()[1], 1.0), 1e-4);
  }
}

// The trainer differentiates the forward pass with respect to the weights with ceres::Jet:
// the value part must be the double result (to rounding), the derivative part a finite difference in a weight.
TYPED_TEST(TManoTest, JetScalarsDifferentiateWithRespectToWeights) {
  using J = ceres::Jet<double, 1>;
  Rng rng(6);
  const auto s = this->Draw(rng);
  const double t = 0.9;
  const int weight = 7;  // a weight of the entry layer of the state generator
  std::vector<J> pj(this->params_.size());
  for (std::size_t i = 0; i < pj.size(); ++i) pj[i] = J(this->params_[i]);
  pj[weight] = J(this->params_[weight], 0);
  const StateVector<J, 2> xo{J(s.x_o[0]), J(s.x_o[1])};
  const ReferenceVector<J, 1> xr{J(s.x_r[0])};
  const auto pjet = this->model_.template Evaluate<3>(pj.data(), J(t), xo, xr);
  const auto pd = this->model_.template Evaluate<3>(this->params_.data(), t, s.x_o, s.x_r);
  // Eigen sums Jet products in another order than its vectorised double kernel: rounding only.
  EXPECT_LT(RelativeError(pjet.control[0][1].a, pd.control[0][1]), 1e-13);
  EXPECT_LT(RelativeError(pjet.costate[0][1].a, pd.costate[0][1]), 1e-13);

  const double h = 1e-6;
  auto shifted = this->params_;
  shifted[weight] += h;
  const auto pp = this->model_.template Evaluate<3>(shifted.data(), t, s.x_o, s.x_r);
  shifted[weight] -= 2 * h;
  const auto pm = this->model_.template Evaluate<3>(shifted.data(), t, s.x_o, s.x_r);
  const double fd_u1 = (pp.control[0][1] - pm.control[0][1]) / (2 * h);
  const double fd_l1 = (pp.costate[1][1] - pm.costate[1][1]) / (2 * h);
  EXPECT_LT(RelativeError(pjet.control[0][1].v[0], fd_u1, 1e-3), 1e-6);
  EXPECT_LT(RelativeError(pjet.costate[1][1].v[0], fd_l1, 1e-3), 1e-6);
}

// Theorem 2: for the double integrator (dynamics independent of position, cost independent of
// position but through x - x_r), shifting the observed position and the reference by D shifts
// the predicted position by D and changes nothing else.
TEST(InvariantMaskTest, TranslationShiftsPositionOnly) {
  using Model = TMano<DoubleIntegrator>;
  const Model model(DoubleIntegrator{}, {0}, Model::StateGenerator(), Model::CostateGenerator());
  ASSERT_TRUE(model.invariant()[0]);
  const auto params = RandomParams(model, 7);
  Rng rng(8);
  for (double shift : {3.75, -12.5, 100.0}) {
    for (int trial = 0; trial < 20; ++trial) {
      const StateVector<double, 2> x_o{rng.Uniform(-5, 5), rng.Normal()};
      const ReferenceVector<double, 1> x_r{x_o[0] + rng.Normal()};
      const StateVector<double, 2> x_o_shifted{x_o[0] + shift, x_o[1]};
      const ReferenceVector<double, 1> x_r_shifted{x_r[0] + shift};
      const double t = rng.Uniform(0, kHorizon);
      const auto a = model.Evaluate<3>(params.data(), t, x_o, x_r);
      const auto b = model.Evaluate<3>(params.data(), t, x_o_shifted, x_r_shifted);
      // Rounding enters only through x_r - x_o computed at a larger magnitude.
      const double tol = 1e-13 * (1.0 + std::abs(shift));
      EXPECT_NEAR(b.State()[0], a.State()[0] + shift, tol * 10);
      EXPECT_NEAR(b.State()[1], a.State()[1], tol);
      for (int m = 0; m <= 1; ++m) {
        EXPECT_NEAR(b.control[0][m], a.control[0][m], tol);
        EXPECT_NEAR(b.costate[0][m], a.costate[0][m], tol);
        EXPECT_NEAR(b.costate[1][m], a.costate[1][m], tol);
      }
    }
  }
}

// The negative control for the test above: without the mask the network sees the absolute
// position, and the same translation changes the control.
TEST(InvariantMaskTest, WithoutTheMaskTranslationChangesTheControl) {
  using Model = TMano<DoubleIntegrator>;
  const Model model(DoubleIntegrator{}, {0}, Model::StateGenerator(), Model::CostateGenerator(),
                    {false});
  ASSERT_FALSE(model.invariant()[0]);
  const auto params = RandomParams(model, 7);
  const StateVector<double, 2> x_o{1.0, 0.5}, x_o_shifted{4.75, 0.5};
  const auto a = model.Evaluate<2>(params.data(), 1.0, x_o, {2.0});
  const auto b = model.Evaluate<2>(params.data(), 1.0, x_o_shifted, {5.75});
  EXPECT_GT(std::abs(a.Control()[0] - b.Control()[0]), 1e-6);
}

TEST(InvariantMaskTest, ASystemThatDependsOnAPrimitiveCannotBeMasked) {
  using Model = TMano<VanDerPol>;
  const Model model(VanDerPol{}, {0}, Model::StateGenerator(), Model::CostateGenerator(), {true});
  EXPECT_FALSE(model.invariant()[0]);
}

// The Taylor operator divides by n!: check it on a third-order example against the closed form.
TEST(TaylorOperatorTest, MatchesTheTruncatedTaylorPolynomial) {
  const std::array<double, 3> observed{0.5, -1.25, 3.0};  // q, q', q''
  Taylor<double, 4> higher;                              // a generator series with derivatives
  higher.c = {0.7, -0.2, 0.05, 0.01, -0.003};
  const double t = 0.8;
  const Taylor<double, 4> q = TaylorOperator<3>(t, observed, higher);
  // The closed form at t + e; the series drops only O(e^5) terms of higher(t + e) (t + e)^3.
  for (double e : {0.0, 1e-3, -2e-3}) {
    const double s = t + e;
    const double expected = observed[0] + observed[1] * s + observed[2] * s * s / 2.0 +
                            Evaluate(higher, e) * s * s * s;
    EXPECT_NEAR(Evaluate(q, e), expected, 1e-12);
  }
  const Taylor<double, 4> at_zero = TaylorOperator<3>(0.0, observed, higher);
  EXPECT_EQ(at_zero.derivative(0), observed[0]);
  EXPECT_EQ(at_zero.derivative(1), observed[1]);
  EXPECT_EQ(at_zero.derivative(2), observed[2]);
  EXPECT_EQ(at_zero.derivative(3), 6.0 * higher.c[0]);
}

}  // namespace
}  // namespace hion
