// hion-flop-count — counted floating-point operations of one evaluation of vdp-compare, for
// every variant (bench/include/hion/bench/variants.h) and implementation, by running it on
// hion::bench::CountingScalar (flop_counter.h; the convention is in bench/README.md).
//
//   hion-flop-count [--weights FILE] [--json] [--inputs N]     (--help: the flags, defaults)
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

#include "hion/bench/arguments.h"
#include "hion/bench/variant_counts.h"

namespace {

using hion::bench::VariantCount;
using hion::bench::VdpInput;

}  // namespace

int main(int argc, char** argv) {
  std::string weights = hion::bench::DefaultVdpCompareWeights();
  bool json = false;
  int count = 64;
  hion::cli::ToolInfo info("hion-flop-count",
      "Counts the floating-point operations of one evaluation of vdp-compare, per variant.", R"(
Runs every evaluation variant (bench/include/hion/bench/variants.h) of the template model, the
generated double and float headers (counting copies) and the plain networks on a counting
scalar, and prints `<implementation>.<variant>.<field> <value>` lines: flops (add + sub + mul
+ div), each operation, the special functions, `data_dependent` (1 if a count differed over the
inputs) and flops_min/flops_max over them. The convention: bench/README.md.)");
  info.examples = {"hion-flop-count", "hion-flop-count --json --inputs 16"};
  info.success = "the counts were printed";
  info.failure = "the weights could not be read";
  info.reads = {{"hion-weights", hion::model::kFormatVersion, ""}};
  hion::cli::Tool tool(info);
  tool.Add(hion::cli::Value("--weights", "FILE", "the vdp-compare weights to count", &weights)
               .Default(hion::bench::WeightsDefaultText(weights)));
  tool.Add(hion::cli::Switch("--json", "one JSON object instead of lines", &json));
  tool.Add(hion::cli::Value("--inputs", "N", "inputs to count over, in [1, 100000]",
                            hion::cli::IntegerIn(1, 100000, &count, "{flag}: expected an integer in [1, 100000]; found '{value}'"))
               .Default("64"));
  int status = 0;
  if (!tool.ParseOrExit(argc, argv, &status)) return status;
  if (weights.empty()) return tool.UsageError("no weights/vdp-compare.json above this executable: give --weights FILE");

  hion::bench::VdpCompare vdp;
  std::string error;
  if (!vdp.Load(weights, &error)) return tool.Fail(error);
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
