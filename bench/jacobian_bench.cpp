// Jacobian of the PMP residuals per collocation point (Van der Pol, depth 2, one block; the
// paper's size is width 20: 2413 weights): the fast reverse pass against Jets through
// everything, at generator widths 16, 20, 32, 48 (the trainer's widths are run-time values, so
// any width works; the argument of each benchmark is the width).
//
//   jacobian_bench [Google Benchmark flags]      e.g. --benchmark_filter='/20$'
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "hion/cost.h"
#include "hion/initialization.h"
#include "hion/train/collocation.h"
#include "hion/train/pmp_cost.h"
#include "hion/model/systems.h"

namespace {

using namespace hion;
using namespace hion::train;
using Model = TMano<VanDerPol, 1, Eigen::Dynamic>;

struct Fixture {
  Model model;
  SecondOrderCost cost = TrackingAndSpeedCost();
  std::vector<double> params;
  std::vector<CollocationPoint<2, 1>> points;
  PmpScales scales;
  explicit Fixture(int width)
      : model(VanDerPol{}, {0}, Model::StateGenerator(width, 2, 1),
              Model::CostateGenerator(width, 2, 1)) {
    params.resize(static_cast<std::size_t>(model.num_params()));
    InitializeUniform(model.state_generator(), 1, params.data());
    InitializeUniform(model.costate_generator(), 2, params.data() + model.costate_offset());
    model::ProblemSpec p;
    p.horizon = 2.5;
    p.cost.referenced = {0};
    p.sampling.observed = {{model::Distribution::Kind::kUniform, -5, 5}, {model::Distribution::Kind::kNormal, 0, 1}};
    p.sampling.reference_noise = {{model::Distribution::Kind::kNormal, 0, 1}};
    points = DrawCollocationPoints<2, 1>(p, 64, 3);
    scales = PmpScales::For<Model>(model::ResidualWeights{}, 64);
  }
};

void BM_FastJacobian(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)));
  PmpCostFunction<Model, SecondOrderCost> cost(&f.model, &f.cost, f.scales, 2.5, {});
  std::vector<double> r(5), j(5 * f.params.size());
  std::size_t i = 0;
  for (auto _ : state) {
    cost.EvaluatePoint(f.points[i++ % f.points.size()], f.params.data(), r.data(), j.data());
    benchmark::DoNotOptimize(j.data());
  }
  state.counters["params"] = static_cast<double>(f.params.size());
}
BENCHMARK(BM_FastJacobian)->Unit(benchmark::kMicrosecond)->Arg(16)->Arg(20)->Arg(32)->Arg(48);

template <int Stride>
void BM_JetJacobian(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)));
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
  state.counters["params"] = static_cast<double>(f.params.size());
}
// The oracle's cost grows with (weights)^2; at width 48 one point takes seconds, so a fixed
// small iteration count keeps the sweep bounded.
BENCHMARK_TEMPLATE(BM_JetJacobian, 32)->Unit(benchmark::kMillisecond)->Arg(16)->Arg(20)->Arg(32);
BENCHMARK_TEMPLATE(BM_JetJacobian, 32)->Unit(benchmark::kMillisecond)->Arg(48)->Iterations(2);
BENCHMARK_TEMPLATE(BM_JetJacobian, 64)->Unit(benchmark::kMillisecond)->Arg(20);

void BM_ResidualsOnly(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)));
  PmpCostFunction<Model, SecondOrderCost> cost(&f.model, &f.cost, f.scales, 2.5, {});
  std::vector<double> r(5);
  std::size_t i = 0;
  for (auto _ : state) {
    cost.EvaluatePoint(f.points[i++ % f.points.size()], f.params.data(), r.data(), nullptr);
    benchmark::DoNotOptimize(r.data());
  }
  state.counters["params"] = static_cast<double>(f.params.size());
}
BENCHMARK(BM_ResidualsOnly)->Unit(benchmark::kMicrosecond)->Arg(16)->Arg(20)->Arg(32)->Arg(48);

}  // namespace

BENCHMARK_MAIN();
