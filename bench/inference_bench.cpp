// Inference on the host: one evaluation of vdp-compare at (t̂, x_o, x_r) drawn from its training
// distribution, for every variant of bench/include/hion/bench/variants.h, by
//   template/<scalar>/<variant>    hion::TMano<VanDerPol, 1, 20>::Evaluate<K, WithCostate>
//   generated/<scalar>/<variant>   the header hion-codegen writes for that variant
//   plain/<scalar>/state[_costate] the floor: plain forward passes of the same networks
// Counters: flops (counted on hion::bench::CountingScalar, not estimated: bench/README.md),
// FLOP/s = flops per second of evaluation, special (exp calls) per evaluation.
//
//   inference_bench [--weights FILE] [Google Benchmark flags]
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "hion/bench/arguments.h"
#include "hion/bench/variant_counts.h"

#include <bench_vdp_k2_costate_d.hpp>
#include <bench_vdp_k2_costate_f.hpp>
#include <bench_vdp_k2_d.hpp>
#include <bench_vdp_k2_f.hpp>
#include <bench_vdp_k3_costate_d.hpp>
#include <bench_vdp_k3_costate_f.hpp>
#include <bench_vdp_k3_d.hpp>
#include <bench_vdp_k3_f.hpp>

namespace {

using hion::bench::VdpInput;

constexpr int kInputs = 1024;  // cycled, so branches and caches see varied inputs

struct Shared {
  hion::bench::VdpCompare vdp;
  std::vector<VdpInput> inputs;
  std::vector<double> params_d;
  std::vector<float> params_f;
  std::map<std::string, hion::bench::FlopCounts> counts;
};
Shared* shared = nullptr;

void SetCounters(benchmark::State& state, const std::string& count_name) {
  const auto it = shared->counts.find(count_name);
  if (it == shared->counts.end()) return;
  const double flops = static_cast<double>(it->second.flops());
  state.counters["flops"] = flops;
  state.counters["special"] = static_cast<double>(it->second.special());
  state.counters["FLOP/s"] = benchmark::Counter(flops, benchmark::Counter::kIsIterationInvariantRate);
}

template <int K, bool WithCostate, class T>
void BM_Template(benchmark::State& state, const std::vector<T>* params, std::string count_name) {
  const auto& model = shared->vdp.model;
  std::size_t i = 0;
  for (auto _ : state) {
    auto p = hion::bench::EvaluateTemplate<K, WithCostate>(model, params->data(),
                                                          shared->inputs[i++ % kInputs]);
    benchmark::DoNotOptimize(p);
  }
  SetCounters(state, count_name);
}

template <class Scalar, class Output, void (*Evaluate)(Scalar, const Scalar*, const Scalar*, Output*)>
void BM_Generated(benchmark::State& state, std::string count_name) {
  std::size_t i = 0;
  for (auto _ : state) {
    Output out = hion::bench::EvaluateGenerated<Scalar, Output, Evaluate>(shared->inputs[i++ % kInputs]);
    benchmark::DoNotOptimize(out);
  }
  SetCounters(state, count_name);
}

template <bool WithCostate, class T>
void BM_Plain(benchmark::State& state, const std::vector<T>* params, std::string count_name) {
  const auto& model = shared->vdp.model;
  std::size_t i = 0;
  for (auto _ : state) {
    auto y = hion::bench::EvaluatePlain<WithCostate>(model, params->data(), shared->inputs[i++ % kInputs]);
    benchmark::DoNotOptimize(y);
  }
  SetCounters(state, count_name);
}

}  // namespace

int main(int argc, char** argv) {
  std::string weights = hion::bench::DefaultVdpCompareWeights();
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--weights") == 0 && i + 1 < argc) {
      weights = argv[++i];
    } else {
      args.push_back(argv[i]);
    }
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      // Google Benchmark's own flags follow (it prints them for --help).
      std::printf("usage: inference_bench [--weights FILE] [Google Benchmark flags]\n\n"
                  "One evaluation of vdp-compare per variant (template, generated, plain; double,\n"
                  "float; K = 2, 3; with and without the co-state), with FLOPs per evaluation as\n"
                  "counters (bench/README.md).\n\n"
                  "  --weights FILE  the vdp-compare weights (default: %s)\n\n",
                  hion::bench::WeightsDefaultText(weights).c_str());
    }
  }
  if (weights.empty()) {
    std::fprintf(stderr, "inference_bench: no weights/vdp-compare.json above this executable: give --weights FILE\n");
    return 2;
  }
  static Shared s;
  shared = &s;
  std::string error;
  if (!s.vdp.Load(weights, &error)) {
    std::fprintf(stderr, "inference_bench: %s\n", error.c_str());
    return 1;
  }
  s.inputs = s.vdp.Inputs(kInputs);
  s.params_d = s.vdp.Params<double>();
  s.params_f = s.vdp.Params<float>();
  for (const auto& c : hion::bench::CountVariants(s.vdp, std::vector<VdpInput>(s.inputs.begin(), s.inputs.begin() + 16)))
    s.counts[c.name] = c.counts;

#define HION_REGISTER_TEMPLATE(variant, K, costate)                                            \
  benchmark::RegisterBenchmark("template/double/" #variant, BM_Template<K, costate, double>,   \
                               &s.params_d, "template." #variant);                            \
  benchmark::RegisterBenchmark("template/float/" #variant, BM_Template<K, costate, float>,     \
                               &s.params_f, "template." #variant);
  HION_BENCH_TEMPLATE_VARIANTS(HION_REGISTER_TEMPLATE)
#undef HION_REGISTER_TEMPLATE

#define HION_REGISTER_GENERATED(ns, variant, scalar)                                           \
  benchmark::RegisterBenchmark("generated/" #scalar "/" #variant,                             \
                               BM_Generated<ns::Scalar, ns::Output, ns::Evaluate>,            \
                               std::string(#scalar) == "float" ? "generated_float." #variant  \
                                                               : "generated." #variant);
  HION_BENCH_GENERATED_VARIANTS(HION_REGISTER_GENERATED)
#undef HION_REGISTER_GENERATED

  benchmark::RegisterBenchmark("plain/double/state", BM_Plain<false, double>, &s.params_d, "plain.state");
  benchmark::RegisterBenchmark("plain/float/state", BM_Plain<false, float>, &s.params_f, "plain.state");
  benchmark::RegisterBenchmark("plain/double/state_costate", BM_Plain<true, double>, &s.params_d,
                               "plain.state_costate");
  benchmark::RegisterBenchmark("plain/float/state_costate", BM_Plain<true, float>, &s.params_f,
                               "plain.state_costate");

  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
