// The fast reverse-pass Jacobian of the PMP residuals against the Jet oracle (Jets through the
// whole forward pass, ceres::DynamicAutoDiffCostFunction), for every system, on random weights
// and points from the training distribution.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "hion/cost.h"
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

TYPED_TEST(PmpCostTest, FastJacobianMatchesJetOracle) {
  // Width 8 and a second block keep the oracle quick while exercising every tape operation.
  using Model = TMano<TypeParam, 1, Eigen::Dynamic>;
  const Model model(TypeParam{}, {0}, typename Model::StateGenerator(8, 2, 2),
                    typename Model::CostateGenerator(6, 1, 1));
  const auto params = testing::RandomParams(model, 21);
  const SecondOrderCost cost = TrackingAndSpeedCost();
  const model::ProblemSpec problem = PaperProblem(TypeParam::kName, 2.5);
  const auto points = DrawCollocationPoints<2, 1>(problem, 8, 5);
  model::ResidualWeights weights;
  weights.stationarity = 0.5;
  const PmpScales scales = PmpScales::For<Model>(weights, 8);
  PmpCostFunction<Model, SecondOrderCost> fast(&model, &cost, scales, problem.horizon, points);

  const int num_params = model.num_params();
  constexpr int S = PmpLayout<Model>::kResiduals;
  double worst = 0.0;
  for (const auto& point : points) {
    std::unique_ptr<ceres::CostFunction> oracle(
        MakeJetCostFunction(&model, &cost, scales, problem.horizon, point));
    std::vector<double> r_fast(S), r_jet(S), j_fast(S * num_params), j_jet(S * num_params);
    const double* parameter_blocks[] = {params.data()};
    double* jac_fast[] = {j_fast.data()};
    double* jac_jet[] = {j_jet.data()};
    ASSERT_TRUE(fast.EvaluatePoint(point, params.data(), r_fast.data(), j_fast.data()));
    ASSERT_TRUE(oracle->Evaluate(parameter_blocks, r_jet.data(), jac_jet));
    (void)jac_fast;
    for (int s = 0; s < S; ++s) EXPECT_NEAR(r_fast[s], r_jet[s], 1e-13 * (1 + std::abs(r_jet[s])));
    // Relative to the largest entry of each residual's gradient.
    for (int s = 0; s < S; ++s) {
      double scale = 0.0;
      for (int p = 0; p < num_params; ++p) scale = std::max(scale, std::abs(j_jet[s * num_params + p]));
      for (int p = 0; p < num_params; ++p) {
        const double e = std::abs(j_fast[s * num_params + p] - j_jet[s * num_params + p]) /
                         std::max(scale, 1e-300);
        worst = std::max(worst, e);
        ASSERT_LT(e, 1e-10) << "residual " << s << " parameter " << p << ": fast "
                            << j_fast[s * num_params + p] << " vs jet " << j_jet[s * num_params + p];
      }
    }
  }
  this->RecordProperty("worst_relative_jacobian_error", std::to_string(worst));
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
