// hion-flop-count — counted floating-point operations of one evaluation of vdp-compare, for
// every variant (bench/include/hion/bench/variants.h) and implementation, by running it on
// hion::bench::CountingScalar (flop_counter.h; the convention is in bench/README.md).
//
//   hion-flop-count [--weights FILE] [--json] [--inputs N]
//
// Prints `<implementation>.<variant>.<field> <value>` lines (or one JSON object with --json):
//   template.<v>          hion::TMano<VanDerPol, 1, 20>::Evaluate<K, WithCostate> (Eigen inside)
//   generated.<v>         the generated double header, arithmetic unchanged (counting copy)
//   generated_float.<v>   the generated float header (counting copy; the same code as double)
//   plain.state, plain.state_costate   the floor: plain forward passes of the networks
// Fields: flops (= add + sub + mul + div), each operation, special (exp, log, ...) and each
// function; `data_dependent` is 1 if any field differed over the N inputs (the counts printed
// are those of the first input), and `flops_min`/`flops_max` bound flops over them.
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "hion/bench/variant_counts.h"

namespace {

using hion::bench::VariantCount;
using hion::bench::VdpInput;

int Usage(const char* message) {
  if (message) std::fprintf(stderr, "hion-flop-count: %s\n", message);
  std::fprintf(stderr, "usage: hion-flop-count [--weights FILE] [--json] [--inputs N]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string weights = hion::bench::DefaultVdpCompareWeights();
  bool json = false;
  int count = 64;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--weights" && i + 1 < argc) {
      weights = argv[++i];
    } else if (a == "--json") {
      json = true;
    } else if (a == "--inputs" && i + 1 < argc) {
      count = std::atoi(argv[++i]);
      if (count < 1) return Usage("--inputs: expected a positive integer");
    } else if (a == "-h" || a == "--help") {
      Usage(nullptr);
      return 0;
    } else {
      return Usage(("unknown argument '" + a + "'").c_str());
    }
  }

  hion::bench::VdpCompare vdp;
  std::string error;
  if (!vdp.Load(weights, &error)) {
    std::fprintf(stderr, "hion-flop-count: %s\n", error.c_str());
    return 1;
  }
  const std::vector<VdpInput> inputs = vdp.Inputs(count);
  const std::vector<VariantCount> results = hion::bench::CountVariants(vdp, inputs);

  std::ostringstream os;
  if (json) os << "{\n  \"weights\": \"" << weights << "\",\n  \"inputs\": " << count << ",\n  \"counts\": {";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const VariantCount& r = results[i];
    if (json) {
      os << (i ? ",\n" : "\n") << "    \"" << r.name << "\": {";
      bool first = true;
      r.counts.ForEach([&](const char* field, std::uint64_t v) {
        os << (first ? "" : ", ") << '"' << field << "\": " << v;
        first = false;
      });
      os << ", \"data_dependent\": " << (r.data_dependent ? 1 : 0) << ", \"flops_min\": "
         << r.flops_min << ", \"flops_max\": " << r.flops_max << "}";
    } else {
      r.counts.Print(os, r.name + ".");
      os << r.name << ".data_dependent " << (r.data_dependent ? 1 : 0) << '\n'
         << r.name << ".flops_min " << r.flops_min << '\n'
         << r.name << ".flops_max " << r.flops_max << '\n';
    }
  }
  if (json) os << "\n  }\n}\n";
  std::cout << os.str();
  return 0;
}
