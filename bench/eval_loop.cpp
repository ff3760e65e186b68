// hion-eval-loop — runs one evaluation variant of vdp-compare N times, for instruction counts
// under callgrind (deterministic, so meaningful on a busy machine; bench/README.md):
//
//   hion-eval-loop --list
//   hion-eval-loop NAME N [--weights FILE]      NAME as in inference_bench, e.g. generated/float/k2
//   hion-eval-loop --help
//
// Instructions per evaluation = (Ir at N = 1100 − Ir at N = 100) / 1000, which cancels start-up
// (bench/callgrind.sh does this for every variant). Prints a checksum of the outputs, so the
// evaluations cannot be optimised away.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "hion/bench/arguments.h"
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
  std::string name, count_text;
  bool list = false;
  long n = 0;
  hion::cli::ToolInfo info("hion-eval-loop",
      "Runs one evaluation variant of vdp-compare N times, for instruction counts under callgrind.", R"(
NAME is a variant as inference_bench names it (--list prints them all), e.g. generated/float/k2.
Instructions per evaluation = (Ir at N = 1100 - Ir at N = 100) / 1000, which cancels start-up
(bench/callgrind.sh does this for every variant). Prints a checksum of the outputs so that the
evaluations cannot be optimised away.)");
  info.synopsis = {"NAME N [--weights FILE]", "--list"};
  info.examples = {"valgrind --tool=callgrind hion-eval-loop generated/float/k2 1100", "hion-eval-loop --list"};
  info.success = "the evaluations ran (or the list was printed)";
  info.failure = "the weights could not be read";
  info.reads = {{"hion-weights", hion::model::kFormatVersion, ""}};
  hion::cli::Tool tool(info);
  tool.Add(hion::cli::Positional("NAME", "the variant to run (--list)", &name));
  tool.Add(hion::cli::Positional("N", "evaluations, in [1, 10^12]", &count_text)
               .OnValue([&](const std::string& flag, const std::string& value, std::string* error) {
                 long long v = 0;
                 if (!hion::cli::ParseInteger(value, 1, 1000000000000LL, &v)) {
                   *error = flag + ": expected an integer in [1, 10^12]; found '" + value + "'";
                   return false;
                 }
                 n = static_cast<long>(v);
                 count_text = value;
                 return true;
               }));
  tool.Add(hion::cli::Switch("--list", "print the variants' names and exit", &list));
  tool.Add(hion::cli::Value("--weights", "FILE", "the vdp-compare weights", &weights)
               .Default(hion::bench::WeightsDefaultText(weights)));
  int status = 0;
  if (!tool.ParseOrExit(argc, argv, &status)) return status;
  if (list) {
    for (const Entry& e : kEntries) std::printf("%s\n", e.name);
    return 0;
  }
  if (name.empty() || count_text.empty()) return tool.UsageError("give NAME and N (or --list)");
  if (weights.empty()) return tool.UsageError("no weights/vdp-compare.json above this executable: give --weights FILE");
  for (const Entry& e : kEntries) {
    if (name != e.name) continue;
    static Shared s;
    std::string error;
    if (!s.vdp.Load(weights, &error)) return tool.Fail(error);
    s.inputs = s.vdp.Inputs(static_cast<int>(kInputs));
    s.params_d = s.vdp.Params<double>();
    s.params_f = s.vdp.Params<float>();
    std::printf("%s %ld checksum %.17g\n", e.name, n, e.loop(s, n));
    return 0;
  }
  return tool.UsageError("unknown variant '" + name + "' (--list prints them)");
}
