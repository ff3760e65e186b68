// Hion bench — counted operations of every evaluation variant of vdp-compare (variants.h):
// the template model on CountingScalar, and the counting copies of the generated headers
// (bench/cmake/counting_header.cmake; needs the hion_bench_counting include directory).
#ifndef HION_BENCH_VARIANT_COUNTS_H_
#define HION_BENCH_VARIANT_COUNTS_H_

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "hion/bench/flop_counter.h"
#include "hion/bench/variants.h"

// The counting copies, one per generated header of HION_BENCH_GENERATED_VARIANTS.
#include <bench_vdp_k2_costate_d_counting.hpp>
#include <bench_vdp_k2_costate_f_counting.hpp>
#include <bench_vdp_k2_d_counting.hpp>
#include <bench_vdp_k2_f_counting.hpp>
#include <bench_vdp_k3_costate_d_counting.hpp>
#include <bench_vdp_k3_costate_f_counting.hpp>
#include <bench_vdp_k3_d_counting.hpp>
#include <bench_vdp_k3_f_counting.hpp>

namespace hion::bench {

/// The counts of one implementation and variant, e.g. "template.k2", over a set of inputs.
struct VariantCount {
  std::string name;
  FlopCounts counts;            ///< of the first input
  bool data_dependent = false;  ///< some field differed over the inputs
  std::uint64_t flops_min = 0, flops_max = 0;
};

template <class F>
VariantCount CountOverInputs(const std::string& name, const std::vector<VdpInput>& inputs,
                             F&& evaluate) {
  VariantCount r;
  r.name = name;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const FlopCounts c = CountFlops([&] { evaluate(inputs[i]); });
    if (i == 0) {
      r.counts = c;
      r.flops_min = r.flops_max = c.flops();
    } else {
      r.data_dependent = r.data_dependent || c != r.counts;
      r.flops_min = std::min(r.flops_min, c.flops());
      r.flops_max = std::max(r.flops_max, c.flops());
    }
  }
  return r;
}

/// Names: template.<variant>, generated.<variant> (double header), generated_float.<variant>,
/// plain.state, plain.state_costate.
inline std::vector<VariantCount> CountVariants(const VdpCompare& vdp,
                                               const std::vector<VdpInput>& inputs) {
  const std::vector<CountingScalar> params = vdp.Params<CountingScalar>();
  std::vector<VariantCount> results;
#define HION_COUNT_TEMPLATE(variant, K, costate)                                         \
  results.push_back(CountOverInputs("template." #variant, inputs, [&](const VdpInput& in) { \
    EvaluateTemplate<K, costate>(vdp.model, params.data(), in);                          \
  }));
  HION_BENCH_TEMPLATE_VARIANTS(HION_COUNT_TEMPLATE)
#undef HION_COUNT_TEMPLATE
#define HION_COUNT_GENERATED(ns, variant, scalar)                                              \
  results.push_back(CountOverInputs(                                                          \
      std::string(#scalar) == "float" ? "generated_float." #variant : "generated." #variant, \
      inputs, [&](const VdpInput& in) {                                                       \
        EvaluateGenerated<CountingScalar, ns##_counting::Output, ns##_counting::Evaluate>(in); \
      }));
  HION_BENCH_GENERATED_VARIANTS(HION_COUNT_GENERATED)
#undef HION_COUNT_GENERATED
  results.push_back(CountOverInputs("plain.state", inputs, [&](const VdpInput& in) {
    EvaluatePlain<false>(vdp.model, params.data(), in);
  }));
  results.push_back(CountOverInputs("plain.state_costate", inputs, [&](const VdpInput& in) {
    EvaluatePlain<true>(vdp.model, params.data(), in);
  }));
  return results;
}

}  // namespace hion::bench

#endif  // HION_BENCH_VARIANT_COUNTS_H_
