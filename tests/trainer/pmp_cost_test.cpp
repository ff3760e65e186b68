// The fast reverse-pass Jacobian of the PMP residuals against the Jet oracle (Jets through the
// whole forward pass, ceres::DynamicAutoDiffCostFunction), for every system, on random weights
// and points from the training distribution.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "hion/control_box.h"
#include "hion/cost.h"
#include "hion/ocp/hamiltonian.h"
#include "hion/train/collocation.h"
#include "hion/train/pmp_cost.h"
#include "hion/model/systems.h"
#include "test_support.h"

namespace hion::train {
namespace {

template <class System>
class PmpCostTest : public ::testing::Test {};
using Systems = ::testing::Types<DoubleIntegrator, VanDerPol, DampedPendulum>;
TYPED_TEST_SUITE(PmpCostTest, Systems);

model::ProblemSpec PaperProblem(const std::string& system, double horizon) {
  model::ProblemSpec p;
  p.system = system;
  p.horizon = horizon;
  p.cost.referenced = {0};
  p.sampling.observed = {{model::Distribution::Kind::kUniform, -5, 5}, {model::Distribution::Kind::kNormal, 0, 1}};
  p.sampling.reference_noise = {{model::Distribution::Kind::kNormal, 0, 1}};
  return p;
}

// The fast Jacobian against the Jet oracle on one model, cost and set of points, for controls
// bounded by `box`; the worst relative entry error.
template <class Model, class Cost, class Points>
double CompareJacobians(const Model& model, const Cost& cost, const std::vector<double>& params,
                        const PmpScales& scales, double horizon, const Points& points,
                        const ControlBox<Model::kControls>& box) {
  PmpCostFunction<Model, Cost> fast(&model, &cost, scales, horizon, points, box);
  const int num_params = model.num_params();
  constexpr int S = PmpLayout<Model>::kResiduals;
  double worst = 0.0;
  for (const auto& point : points) {
    std::unique_ptr<ceres::CostFunction> oracle(
        MakeJetCostFunction(&model, &cost, scales, horizon, point, box));
    std::vector<double> r_fast(S), r_jet(S), j_fast(S * num_params), j_jet(S * num_params);
    const double* parameter_blocks[] = {params.data()};
    double* jac_jet[] = {j_jet.data()};
    EXPECT_TRUE(fast.EvaluatePoint(point, params.data(), r_fast.data(), j_fast.data()));
    EXPECT_TRUE(oracle->Evaluate(parameter_blocks, r_jet.data(), jac_jet));
    for (int s = 0; s < S; ++s) EXPECT_NEAR(r_fast[s], r_jet[s], 1e-13 * (1 + std::abs(r_jet[s])));
    // Relative to the largest entry of each residual's gradient.
    for (int s = 0; s < S; ++s) {
      double scale = 0.0;
      for (int p = 0; p < num_params; ++p) scale = std::max(scale, std::abs(j_jet[s * num_params + p]));
      for (int p = 0; p < num_params; ++p) {
        const double e = std::abs(j_fast[s * num_params + p] - j_jet[s * num_params + p]) /
                         std::max(scale, 1e-300);
        worst = std::max(worst, e);
        EXPECT_LT(e, 1e-10) << "residual " << s << " parameter " << p << ": fast "
                            << j_fast[s * num_params + p] << " vs jet " << j_jet[s * num_params + p];
        if (e >= 1e-10) return worst;
      }
    }
  }
  return worst;
}

// The fast path's residuals of one point (no Jacobian).
template <class Model, class Cost, class Point>
std::vector<double> PointResiduals(const Model& model, const Cost& cost, const PmpScales& scales,
                                   double horizon, const Point& point,
                                   const std::vector<double>& params) {
  std::vector<double> r(PmpLayout<Model>::kResiduals);
  PmpCostFunction<Model, Cost> f(&model, &cost, scales, horizon, {point});
  EXPECT_TRUE(f.EvaluatePoint(point, params.data(), r.data(), nullptr));
  return r;
}

// Width 8 and a second block keep the oracle quick while exercising every tape operation.
template <class System>
TMano<System, 1, Eigen::Dynamic> SmallModel() {
  using Model = TMano<System, 1, Eigen::Dynamic>;
  return Model(System{}, {0}, typename Model::StateGenerator(8, 2, 2),
               typename Model::CostateGenerator(6, 1, 1));
}

TYPED_TEST(PmpCostTest, FastJacobianMatchesJetOracle) {
  using Model = TMano<TypeParam, 1, Eigen::Dynamic>;
  const Model model = SmallModel<TypeParam>();
  const auto params = testing::RandomParams(model, 21);
  const SecondOrderCost cost = TrackingAndSpeedCost();
  const model::ProblemSpec problem = PaperProblem(TypeParam::kName, 2.5);
  const auto points = DrawCollocationPoints<2, 1>(problem, 8, 5);
  model::ResidualWeights weights;
  weights.stationarity = 0.5;
  const PmpScales scales = PmpScales::For<Model>(weights, 8);
  const double worst = CompareJacobians(model, cost, params, scales, problem.horizon, points, {});
  this->RecordProperty("worst_relative_jacobian_error", std::to_string(worst));
}

// With a bounded control the stationarity residual is u − Π(u − ∂H/∂u): bounds at the median
// of |u − ∂H/∂u| over the points, so that about half are projected (derivative that of u) and
// half inside (that of ∂H/∂u); both paths must agree on both.
TYPED_TEST(PmpCostTest, FastJacobianMatchesJetOracleWithABoundedControl) {
  using Model = TMano<TypeParam, 1, Eigen::Dynamic>;
  const Model model = SmallModel<TypeParam>();
  const auto params = testing::RandomParams(model, 22);
  SecondOrderCost cost = TrackingAndSpeedCost();
  cost.control_weight = {0.05};
  const model::ProblemSpec problem = PaperProblem(TypeParam::kName, 2.5);
  const auto points = DrawCollocationPoints<2, 1>(problem, 12, 6);
  std::vector<double> unprojected;
  for (const auto& p : points) {
    const auto plan = model.template Evaluate<3>(params.data(), p.t_hat, p.x_o, p.x_r);
    const auto g = ocp::HamiltonianGradients(model.system(), cost, p.t_hat, plan.State(), p.x_r,
                                             plan.Control(), plan.Costate());
    unprojected.push_back(std::abs(plan.Control()[0] - g.du[0]));
  }
  std::vector<double> sorted = unprojected;
  std::sort(sorted.begin(), sorted.end());
  const double bound = 0.5 * (sorted[5] + sorted[6]);
  ControlBox<1> box;
  box.min = {-bound};
  box.max = {bound};
  const int projected = static_cast<int>(
      std::count_if(unprojected.begin(), unprojected.end(), [&](double v) { return v > bound; }));
  ASSERT_GE(projected, 3);
  ASSERT_LE(projected, 9);
  model::ResidualWeights weights;
  const PmpScales scales = PmpScales::For<Model>(weights, 12);
  const double worst = CompareJacobians(model, cost, params, scales, problem.horizon, points, box);
  this->RecordProperty("worst_relative_jacobian_error", std::to_string(worst));
}

// A control term measured from the system's equilibrium input: both paths see the same origin
// (it shifts ∂H/∂u by −2 w u_eq(x_r)), and the residuals differ from those measured from 0 where
// u_eq is not 0 — so the origin reaches the residuals at all.
TYPED_TEST(PmpCostTest, FastJacobianMatchesJetOracleWithAnEquilibriumOrigin) {
  using Model = TMano<TypeParam, 1, Eigen::Dynamic>;
  const Model model = SmallModel<TypeParam>();
  const auto params = testing::RandomParams(model, 23);
  SecondOrderCost cost = TrackingAndSpeedCost();
  cost.control_weight = {0.05};
  const SecondOrderCost from_zero = cost;
  ASSERT_TRUE(cost.control_origin.Set(TypeParam{}, cost.referenced));
  const model::ProblemSpec problem = PaperProblem(TypeParam::kName, 2.5);
  const auto points = DrawCollocationPoints<2, 1>(problem, 8, 7);
  model::ResidualWeights weights;
  const PmpScales scales = PmpScales::For<Model>(weights, 8);
  const double worst = CompareJacobians(model, cost, params, scales, problem.horizon, points, {});
  this->RecordProperty("worst_relative_jacobian_error", std::to_string(worst));

  double moved = 0.0, largest_origin = 0.0;
  for (const auto& point : points) {
    const auto a = PointResiduals(model, cost, scales, problem.horizon, point, params);
    const auto b = PointResiduals(model, from_zero, scales, problem.horizon, point, params);
    for (std::size_t s = 0; s < a.size(); ++s) moved = std::max(moved, std::abs(a[s] - b[s]));
    largest_origin = std::max(largest_origin, std::abs(cost.ControlOrigin(point.x_r)[0]));
  }
  if (largest_origin > 1e-3) {
    EXPECT_GT(moved, 1e-6) << "the equilibrium origin did not reach the residuals";
  } else {
    EXPECT_EQ(moved, 0.0) << "u_eq = 0 here (" << TypeParam::kName << "), yet residuals moved";
  }
}

// Residuals relative to the distance from rest (residual_weights.relative_to_rest = ρ): both
// paths scale every residual of a point by sqrt((1 + ρ²)/(d² + ρ²)), d computed here from x_o
// and x_r (rest: x_r on the referenced state, 0 on the speed).
TYPED_TEST(PmpCostTest, RelativeToRestScalesEachPointByItsDistanceFromRest) {
  using Model = TMano<TypeParam, 1, Eigen::Dynamic>;
  const Model model = SmallModel<TypeParam>();
  const auto params = testing::RandomParams(model, 24);
  const SecondOrderCost cost = TrackingAndSpeedCost();
  const model::ProblemSpec problem = PaperProblem(TypeParam::kName, 2.5);
  auto points = DrawCollocationPoints<2, 1>(problem, 8, 8);
  points[0].x_o = {points[0].x_r[0], 0.0};  // exactly at rest: the floor alone
  model::ResidualWeights weights;
  const PmpScales absolute = PmpScales::For<Model>(weights, 8);
  weights.relative_to_rest = 0.1;
  const PmpScales relative = PmpScales::For<Model>(weights, 8);
  const double worst = CompareJacobians(model, cost, params, relative, problem.horizon, points, {});
  this->RecordProperty("worst_relative_jacobian_error", std::to_string(worst));
  for (const auto& point : points) {
    const auto ra = PointResiduals(model, cost, absolute, problem.horizon, point, params);
    const auto rr = PointResiduals(model, cost, relative, problem.horizon, point, params);
    const double e = point.x_o[0] - point.x_r[0], v = point.x_o[1];
    const double factor = std::sqrt((1.0 + 0.01) / (e * e + v * v + 0.01));
    for (std::size_t s = 0; s < rr.size(); ++s)
      EXPECT_NEAR(rr[s], factor * ra[s], 1e-14 * (1 + std::abs(rr[s])));
  }
}

TYPED_TEST(PmpCostTest, ShardEvaluationConcatenatesPoints) {
  using Model = TMano<TypeParam, 1, Eigen::Dynamic>;
  const Model model(TypeParam{}, {0}, typename Model::StateGenerator(6, 1, 1),
                    typename Model::CostateGenerator(6, 1, 1));
  const auto params = testing::RandomParams(model, 3);
  const SecondOrderCost cost = SpeedCost(1.0);
  const auto points = DrawCollocationPoints<2, 1>(PaperProblem(TypeParam::kName, 5.0), 3, 9);
  const PmpScales scales = PmpScales::For<Model>(model::ResidualWeights{}, 3);
  PmpCostFunction<Model, SecondOrderCost> shard(&model, &cost, scales, 5.0, points);
  constexpr int S = PmpLayout<Model>::kResiduals;
  ASSERT_EQ(shard.num_residuals(), 3 * S);
  std::vector<double> all(3 * S);
  const double* blocks[] = {params.data()};
  ASSERT_TRUE(shard.Evaluate(blocks, all.data(), nullptr));
  for (int i = 0; i < 3; ++i) {
    std::vector<double> one(S);
    ASSERT_TRUE(shard.EvaluatePoint(points[i], params.data(), one.data(), nullptr));
    for (int s = 0; s < S; ++s) EXPECT_EQ(all[i * S + s], one[s]);
  }
}

}  // namespace
}  // namespace hion::train
