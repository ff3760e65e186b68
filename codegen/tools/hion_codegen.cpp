// hion-codegen: a weights file to one self-contained C++17 controller header.
//
//   hion-codegen WEIGHTS.json -o controller.hpp [--scalar float|double] [--namespace NAME]
//                [--derivatives K] [--costate] [--target host|cortex-m]
//
// Exit 0 on success; 1 when the weights file or the options do not fit (the message names the
// problem); 2 on a usage error. On failure no output file is created and an existing one is
// left as it was (the header is written to a temporary file in the same directory and renamed).
// `hion-codegen --help` lists the flags.
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "hion/cli/cli.h"
#include "hion/codegen/generator.h"
#include "hion/model/files.h"
#include "hion/model/formats.h"
#include "hion/model/resources.h"

namespace {

using hion::codegen::Options;
using hion::codegen::ScalarType;

std::string BaseName(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

bool SameFile(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}

struct Arguments {
  std::string weights_path, output_path;
  Options options;
};

// What --help says besides the flags (its line breaks are kept).
constexpr char kDescription[] = R"(
The header is written to a temporary file in the same directory and renamed: on failure no output
is created and an existing one is left as it was. Flags also take the --flag=value form. See
docs/codegen.md.)";

hion::cli::Tool MakeTool(Arguments* a) {
  hion::cli::ToolInfo info("hion-codegen",
      "Turns a weights file into one self-contained, allocation-free C++17 controller header.",
      kDescription);
  info.examples = {"hion-codegen weights/vdp-compare.json -o vdp.hpp --scalar float --namespace vdp",
                   "hion-codegen weights/vdp-compare.json -o vdp_m4.hpp --scalar float --target cortex-m"};
  info.success = "the header was written";
  info.failure = "the weights file or the options do not fit (the message names the problem)";
  info.reads = {{"hion-weights", hion::model::kFormatVersion, ""}};
  info.usage_style = hion::cli::UsageStyle::kErrorWithHelpHint;
  hion::cli::Tool tool(info);
  using hion::cli::Value;
  tool.Add(hion::cli::Positional("WEIGHTS.json", "the weights file", &a->weights_path)
               .Required("no weights file given")
               .TooMany("more than one weights file given ('{previous}' and '{value}')"));
  tool.Add(Value("--output", "HEADER", "the header to write (replaced atomically)",
                 [a](const std::string& flag, const std::string& value, std::string* error) {
                   if (value.empty()) *error = flag + ": the header file name is empty";
                   a->output_path = value;
                   return !value.empty();
                 })
               .Alias("-o")
               .Required("no output header given (-o HEADER)")
               .MissingValue("{flag}: missing the header file name"));
  tool.Add(Value("--scalar", "float|double", "the scalar type of the generated code",
                 [a](const std::string&, const std::string& value, std::string* error) {
                   if (value == "float") a->options.scalar = ScalarType::kFloat;
                   else if (value == "double") a->options.scalar = ScalarType::kDouble;
                   else *error = "--scalar: expected float or double; found '" + value + "'";
                   return error->empty();
                 })
               .Default("double")
               .MissingValue("--scalar: missing its value (float or double)"));
  tool.Add(Value("--namespace", "NAME", "C++ namespace of the generated code, e.g. vdp or app::vdp",
                 [a](const std::string&, const std::string& value, std::string* error) {
                   if (!hion::codegen::ValidateNamespace(value, error)) return false;
                   a->options.name_space = value;
                   return true;
                 })
               .Default(a->options.name_space)
               .MissingValue("--namespace: missing its value"));
  tool.Add(Value("--derivatives", "K",
                 "degree of the state series: derivatives of x_h up to order K and of u_h up to "
                 "K - k, in [k, " + std::to_string(hion::codegen::kMaxDegree) + "]",
                 hion::cli::IntegerIn(0, hion::codegen::kMaxDegree, &a->options.degree,
                                      "--derivatives: expected an integer in [k, " +
                                          std::to_string(hion::codegen::kMaxDegree) +
                                          "] (k: the system's ODE order); found '{value}'"))
               .Default("k, the system's ODE order")
               .MissingValue("--derivatives: missing its value"));
  tool.Add(hion::cli::Switch("--costate", "also generate the co-state lambda_h", &a->options.costate));
  tool.Add(Value("--target", "host|cortex-m",
                 "the core the header is for; both forms give the same results: host loops over "
                 "each layer's rows with SIMD (x86-64, AArch64), cortex-m in row blocks without "
                 "SIMD (ARM's M profile)",
                 [a](const std::string&, const std::string& value, std::string* error) {
                   if (!hion::codegen::ParseTargetForm(value, &a->options.target))
                     *error = "--target: expected host or cortex-m; found '" + value + "'";
                   return error->empty();
                 })
               .Default("host")
               .MissingValue("--target: missing its value (host or cortex-m)"));
  return tool;
}

}  // namespace

int Main(int argc, char** argv) {
  Arguments a;
  const hion::cli::Tool tool = MakeTool(&a);
  int status = 0;
  if (!tool.ParseOrExit(argc, argv, &status)) return status;
  if (SameFile(a.weights_path, a.output_path))
    return tool.UsageError("the output '" + a.output_path + "' is the weights file itself");

  std::string error;
  hion::model::WeightsFile weights;
  if (!hion::model::LoadWeightsFile(a.weights_path, &weights, &error)) return tool.Fail(error);
  std::string bytes;
  if (!hion::model::ReadFile(a.weights_path, &bytes, &error)) return tool.Fail(error);
  a.options.source_name = BaseName(a.weights_path);
  a.options.source_sha256 = hion::codegen::Sha256Hex(bytes);

  // The header holds ~23 bytes a parameter and its generation peaks at ~6 times that (measured:
  // 2.6 million parameters, a 59.9 MiB weights file, gave a 61 MB header at a 335 MB peak), so
  // the weights file's cap bounds it; under a tighter memory limit the tool says so up front.
  const double params = double(weights.state_params.size() + weights.costate_params.size());
  if (!hion::model::CheckMemory(
          140.0 * params + 16e6,
          a.weights_path + ": generating the header of " +
              std::to_string(weights.state_params.size() + weights.costate_params.size()) +
              " parameters",
          &error))
    return tool.Fail(error);
  std::string header;
  if (!hion::codegen::GenerateHeader(weights, a.options, &header, &error))
    return tool.Fail(a.weights_path + ": " + error);
  if (!hion::model::WriteFileAtomically(a.output_path, header, &error)) return tool.Fail(error);
  return 0;
}

int main(int argc, char** argv) {
  // Nothing escapes as an abort.
  return hion::cli::RunMain("hion-codegen", [&] { return Main(argc, argv); });
}
