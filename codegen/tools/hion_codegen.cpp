// hion-codegen: a weights file to one self-contained C++17 controller header.
//
//   hion-codegen WEIGHTS.json -o controller.hpp [--scalar float|double] [--namespace NAME]
//                [--derivatives K] [--costate] [--target host|cortex-m]
//
// Exit 0 on success; 1 when the weights file or the options do not fit (the message names the
// problem); 2 on a usage error. On failure no output file is created and an existing one is
// left as it was (the header is written to a temporary file in the same directory and renamed).
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <new>
#include <string>

#include "hion/codegen/generator.h"
#include "hion/train/json_io.h"

namespace {

using hion::codegen::Options;
using hion::codegen::ScalarType;

const char* const kUsage =
    "usage: hion-codegen WEIGHTS.json -o HEADER [--scalar float|double] [--namespace NAME]\n"
    "                    [--derivatives K] [--costate] [--target host|cortex-m]\n"
    "  -o, --output HEADER   the header to write (replaced atomically)\n"
    "  --scalar TYPE         float or double (default double)\n"
    "  --namespace NAME      C++ namespace of the generated code, e.g. vdp or app::vdp\n"
    "                        (default hion_controller)\n"
    "  --derivatives K       degree of the state series: derivatives of x_h up to order K\n"
    "                        and of u_h up to K - k (default k, the system's ODE order)\n"
    "  --costate             also generate the co-state lambda_h\n"
    "  --target FORM         the core the header is for (default host); both forms give the\n"
    "                        same results:\n"
    "                          host      SIMD loops over each layer's rows (x86-64, AArch64)\n"
    "                          cortex-m  rows in blocks, no SIMD (ARM's M profile, Cortex-M)\n";

int Usage(const std::string& message) {
  std::fprintf(stderr, "hion-codegen: error: %s (hion-codegen --help shows the usage)\n",
               message.c_str());
  return 2;
}

int Fail(const std::string& message) {
  std::fprintf(stderr, "hion-codegen: error: %s\n", message.c_str());
  return 1;
}

std::string BaseName(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

bool ReadBytes(const std::string& path, std::string* bytes) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return false;
  char buffer[1 << 16];
  std::size_t got = 0;
  bytes->clear();
  while ((got = std::fread(buffer, 1, sizeof buffer, f)) > 0) bytes->append(buffer, got);
  const bool ok = std::ferror(f) == 0;
  std::fclose(f);
  return ok;
}

bool SameFile(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}

}  // namespace

int Main(int argc, char** argv) {
  std::string weights_path, output_path;
  bool have_weights = false, have_output = false, have_scalar = false, have_namespace = false,
       have_degree = false, have_costate = false, have_target = false;
  Options options;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    std::string value;
    bool inline_value = false;
    if (arg.size() > 2 && arg.compare(0, 2, "--") == 0) {
      const std::size_t eq = arg.find('=');
      if (eq != std::string::npos) {
        value = arg.substr(eq + 1);
        arg = arg.substr(0, eq);
        inline_value = true;
      }
    }
    // The flag's value: after '=' or the next argument.
    const auto take_value = [&]() -> bool {
      if (inline_value) return true;
      if (i + 1 >= argc) return false;
      value = argv[++i];
      return true;
    };
    const auto once = [](bool* seen) {
      if (*seen) return false;
      *seen = true;
      return true;
    };
    if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (arg == "-o" || arg == "--output") {
      if (!take_value()) return Usage(arg + ": missing the header file name");
      if (!once(&have_output)) return Usage(arg + ": given twice");
      if (value.empty()) return Usage(arg + ": the header file name is empty");
      output_path = value;
    } else if (arg == "--scalar") {
      if (!take_value()) return Usage("--scalar: missing its value (float or double)");
      if (!once(&have_scalar)) return Usage("--scalar: given twice");
      if (value == "float") options.scalar = ScalarType::kFloat;
      else if (value == "double") options.scalar = ScalarType::kDouble;
      else return Usage("--scalar: expected float or double; found '" + value + "'");
    } else if (arg == "--namespace") {
      if (!take_value()) return Usage("--namespace: missing its value");
      if (!once(&have_namespace)) return Usage("--namespace: given twice");
      std::string error;
      if (!hion::codegen::ValidateNamespace(value, &error)) return Usage(error);
      options.name_space = value;
    } else if (arg == "--derivatives") {
      if (!take_value()) return Usage("--derivatives: missing its value");
      if (!once(&have_degree)) return Usage("--derivatives: given twice");
      char* end = nullptr;
      errno = 0;
      const long v = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || end == value.c_str() || *end != '\0' || errno != 0 || v < 0 ||
          v > hion::codegen::kMaxDegree)
        return Usage("--derivatives: expected an integer in [k, " +
                     std::to_string(hion::codegen::kMaxDegree) +
                     "] (k: the system's ODE order); found '" + value + "'");
      options.degree = static_cast<int>(v);
    } else if (arg == "--target") {
      if (!take_value()) return Usage("--target: missing its value (host or cortex-m)");
      if (!once(&have_target)) return Usage("--target: given twice");
      if (!hion::codegen::ParseTargetForm(value, &options.target))
        return Usage("--target: expected host or cortex-m; found '" + value + "'");
    } else if (arg == "--costate") {
      if (inline_value) return Usage("--costate takes no value");
      if (!once(&have_costate)) return Usage("--costate: given twice");
      options.costate = true;
    } else if (arg.size() > 1 && arg[0] == '-') {
      return Usage("unknown option '" + arg + "'");
    } else {
      if (have_weights) return Usage("more than one weights file given ('" + weights_path +
                                     "' and '" + arg + "')");
      have_weights = true;
      weights_path = arg;
    }
  }
  if (!have_weights) return Usage("no weights file given");
  if (!have_output) return Usage("no output header given (-o HEADER)");
  if (SameFile(weights_path, output_path))
    return Usage("the output '" + output_path + "' is the weights file itself");

  std::string error;
  hion::train::WeightsFile weights;
  if (!hion::train::LoadWeightsFile(weights_path, &weights, &error)) return Fail(error);
  std::string bytes;
  if (!ReadBytes(weights_path, &bytes))
    return Fail(weights_path + ": cannot read: " + std::strerror(errno));
  options.source_name = BaseName(weights_path);
  options.source_sha256 = hion::codegen::Sha256Hex(bytes);

  std::string header;
  if (!hion::codegen::GenerateHeader(weights, options, &header, &error))
    return Fail(weights_path + ": " + error);
  if (!hion::train::WriteFileAtomically(output_path, header, &error)) return Fail(error);
  return 0;
}

int main(int argc, char** argv) {
  try {  // nothing escapes as an abort
    return Main(argc, argv);
  } catch (const std::bad_alloc&) {
    return Fail("out of memory");
  } catch (const std::exception& e) {
    return Fail(std::string("internal error: ") + e.what());
  }
}
