// hion-eval-loop — runs one evaluation variant of vdp-compare N times, for instruction counts
// under callgrind (deterministic, so meaningful on a busy machine; bench/README.md):
//
//   hion-eval-loop --list
//   hion-eval-loop NAME N [--weights FILE]      NAME as in inference_bench, e.g. generated/float/k2
//
// Instructions per evaluation = (Ir at N = 1100 − Ir at N = 100) / 1000, which cancels start-up
// (bench/callgrind.sh does this for every variant). Prints a checksum of the outputs, so the
// evaluations cannot be optimised away.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "hion/bench/variants.h"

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

struct Shared {
  hion::bench::VdpCompare vdp;
  std::vector<VdpInput> inputs;
  std::vector<double> params_d;
  std::vector<float> params_f;
};

constexpr std::size_t kInputs = 1024;

/// Makes the compiler assume *p is read, so no part of an evaluation is dead code (as
/// benchmark::DoNotOptimize does in inference_bench).
template <class T>
void Escape(const T& x) {
  asm volatile("" : : "r"(&x) : "memory");
}

template <class T>
const std::vector<T>& ParamsOf(const Shared& s) {
  if constexpr (std::is_same_v<T, float>) return s.params_f;
  else return s.params_d;
}

template <int K, bool C, class T>
double LoopTemplate(const Shared& s, long n) {
  double sum = 0;
  const T* p = ParamsOf<T>(s).data();
  for (long i = 0; i < n; ++i) {
    const auto out = hion::bench::EvaluateTemplate<K, C>(s.vdp.model, p, s.inputs[static_cast<std::size_t>(i) % kInputs]);
    Escape(out);
    sum += static_cast<double>(out.control[0].c[0]);
  }
  return sum;
}

template <class Scalar, class Output, void (*Evaluate)(Scalar, const Scalar*, const Scalar*, Output*)>
double LoopGenerated(const Shared& s, long n) {
  double sum = 0;
  for (long i = 0; i < n; ++i) {
    const Output out = hion::bench::EvaluateGenerated<Scalar, Output, Evaluate>(s.inputs[static_cast<std::size_t>(i) % kInputs]);
    Escape(out);
    sum += static_cast<double>(out.control[0][0]);
  }
  return sum;
}

template <bool C, class T>
double LoopPlain(const Shared& s, long n) {
  double sum = 0;
  const T* p = ParamsOf<T>(s).data();
  for (long i = 0; i < n; ++i) {
    const auto out = hion::bench::EvaluatePlain<C>(s.vdp.model, p, s.inputs[static_cast<std::size_t>(i) % kInputs]);
    Escape(out);
    sum += static_cast<double>(out[0]);
  }
  return sum;
}

struct Entry {
  const char* name;
  double (*loop)(const Shared&, long);
};

const Entry kEntries[] = {
#define HION_ENTRY_TEMPLATE(variant, K, costate)                          \
  {"template/double/" #variant, &LoopTemplate<K, costate, double>},       \
  {"template/float/" #variant, &LoopTemplate<K, costate, float>},
    HION_BENCH_TEMPLATE_VARIANTS(HION_ENTRY_TEMPLATE)
#undef HION_ENTRY_TEMPLATE
#define HION_ENTRY_GENERATED(ns, variant, scalar) \
  {"generated/" #scalar "/" #variant, &LoopGenerated<ns::Scalar, ns::Output, ns::Evaluate>},
    HION_BENCH_GENERATED_VARIANTS(HION_ENTRY_GENERATED)
#undef HION_ENTRY_GENERATED
    {"plain/double/state", &LoopPlain<false, double>},
    {"plain/float/state", &LoopPlain<false, float>},
    {"plain/double/state_costate", &LoopPlain<true, double>},
    {"plain/float/state_costate", &LoopPlain<true, float>},
};

}  // namespace

int main(int argc, char** argv) {
  std::string weights = hion::bench::DefaultVdpCompareWeights();
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--weights") == 0 && i + 1 < argc) weights = argv[++i];
    else args.emplace_back(argv[i]);
  }
  if (args.size() == 1 && args[0] == "--list") {
    for (const Entry& e : kEntries) std::printf("%s\n", e.name);
    return 0;
  }
  if (args.size() != 2) {
    std::fprintf(stderr, "usage: hion-eval-loop --list | NAME N [--weights FILE]\n");
    return 2;
  }
  const long n = std::atol(args[1].c_str());
  for (const Entry& e : kEntries) {
    if (args[0] != e.name) continue;
    static Shared s;
    std::string error;
    if (!s.vdp.Load(weights, &error)) {
      std::fprintf(stderr, "hion-eval-loop: %s\n", error.c_str());
      return 1;
    }
    s.inputs = s.vdp.Inputs(static_cast<int>(kInputs));
    s.params_d = s.vdp.Params<double>();
    s.params_f = s.vdp.Params<float>();
    std::printf("%s %ld checksum %.17g\n", e.name, n, e.loop(s, n));
    return 0;
  }
  std::fprintf(stderr, "hion-eval-loop: unknown variant '%s' (--list)\n", args[0].c_str());
  return 2;
}
