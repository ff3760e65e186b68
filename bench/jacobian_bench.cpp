// Jacobian of the PMP residuals per collocation point at the paper's size (Van der Pol, width
// 20, depth 2, one block: 2413 weights): the fast reverse pass against Jets through everything.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "hion/cost.h"
#include "hion/initialization.h"
#include "hion/train/collocation.h"
#include "hion/train/pmp_cost.h"
#include "hion/train/systems.h"

namespace {

using namespace hion;
using namespace hion::train;
using Model = TMano<VanDerPol, 1, Eigen::Dynamic>;

struct Fixture {
  Model model{VanDerPol{}, {0}, Model::StateGenerator(20, 2, 1), Model::CostateGenerator(20, 2, 1)};
  SecondOrderCost cost = TrackingAndSpeedCost();
  std::vector<double> params;
  std::vector<CollocationPoint<2, 1>> points;
  PmpScales scales;
  Fixture() {
    params.resize(static_cast<std::size_t>(model.num_params()));
    InitializeUniform(model.state_generator(), 1, params.data());
    InitializeUniform(model.costate_generator(), 2, params.data() + model.costate_offset());
    ProblemSpec p;
    p.horizon = 2.5;
    p.cost.referenced = {0};
    p.sampling.observed = {{Distribution::Kind::kUniform, -5, 5}, {Distribution::Kind::kNormal, 0, 1}};
    p.sampling.reference_noise = {{Distribution::Kind::kNormal, 0, 1}};
    points = DrawCollocationPoints<2, 1>(p, 64, 3);
    scales = PmpScales::For<Model>(ResidualWeights{}, 64);
  }
};

void BM_FastJacobian(benchmark::State& state) {
  Fixture f;
  PmpCostFunction<Model, SecondOrderCost> cost(&f.model, &f.cost, f.scales, 2.5, {});
  std::vector<double> r(5), j(5 * f.params.size());
  std::size_t i = 0;
  for (auto _ : state) {
    cost.EvaluatePoint(f.points[i++ % f.points.size()], f.params.data(), r.data(), j.data());
    benchmark::DoNotOptimize(j.data());
  }
  state.counters["params"] = static_cast<double>(f.params.size());
}
BENCHMARK(BM_FastJacobian)->Unit(benchmark::kMicrosecond);

template <int Stride>
void BM_JetJacobian(benchmark::State& state) {
  Fixture f;
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  for (const auto& p : f.points)
    costs.emplace_back(MakeJetCostFunction<Model, SecondOrderCost, Stride>(&f.model, &f.cost, f.scales, 2.5, p));
  std::vector<double> r(5), j(5 * f.params.size());
  const double* blocks[] = {f.params.data()};
  double* jac[] = {j.data()};
  std::size_t i = 0;
  for (auto _ : state) {
    costs[i++ % costs.size()]->Evaluate(blocks, r.data(), jac);
    benchmark::DoNotOptimize(j.data());
  }
}
BENCHMARK_TEMPLATE(BM_JetJacobian, 32)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_JetJacobian, 64)->Unit(benchmark::kMillisecond);

void BM_ResidualsOnly(benchmark::State& state) {
  Fixture f;
  PmpCostFunction<Model, SecondOrderCost> cost(&f.model, &f.cost, f.scales, 2.5, {});
  std::vector<double> r(5);
  std::size_t i = 0;
  for (auto _ : state) {
    cost.EvaluatePoint(f.points[i++ % f.points.size()], f.params.data(), r.data(), nullptr);
    benchmark::DoNotOptimize(r.data());
  }
}
BENCHMARK(BM_ResidualsOnly)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
