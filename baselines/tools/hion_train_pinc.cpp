// hion-train-pinc: fits a PINC model (hion/baselines/pinc.h) to the physics of a config.
//
//   hion-train-pinc CONFIG.json -o OUT.json [--held-out N] [--quiet]
//
// Progress goes to stderr: one line per round, and every 10 s within long rounds. The held-out
// accuracy (N samples, default 2000, against RK4 of the ODE) is measured at the end and stored
// in the weights file's provenance. Exit status: 0 done, 1 training or I/O failure (no weights
// written), 2 usage.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <string>

#include "hion/baselines/pinc.h"
#include "hion/model/formats.h"

namespace {

using namespace hion::baselines;

constexpr const char* kUsage = "usage: hion-train-pinc CONFIG.json -o OUT.json [--held-out N] [--quiet]\n";

int Usage(const std::string& message) {
  std::fprintf(stderr, "hion-train-pinc: %s\n%s", message.c_str(), kUsage);
  return 2;
}
int Fail(const std::string& message) {
  std::fprintf(stderr, "hion-train-pinc: error: %s\n", message.c_str());
  return 1;
}

std::string Vector(const std::vector<double>& v) {
  std::string s = "(";
  char buf[32];
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s%.2e", i ? ", " : "", v[i]);
    s += buf;
  }
  return s + ")";
}

}  // namespace

int Main(int argc, char** argv) {
  std::string config_path, out_path;
  int held_out = 2000;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-o" || arg == "--output") {
      if (i + 1 >= argc) return Usage(arg + " needs a path");
      out_path = argv[++i];
    } else if (arg == "--held-out") {
      if (i + 1 >= argc) return Usage("--held-out needs a count");
      char* end = nullptr;
      const long n = std::strtol(argv[++i], &end, 10);
      if (*end != '\0' || n < 1 || n > 10000000) return Usage("--held-out: expected a count in [1, 1e7]");
      held_out = static_cast<int>(n);
    } else if (arg == "--quiet") {
      quiet = true;
    } else if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (!arg.empty() && arg[0] == '-') {
      return Usage("unknown option '" + arg + "'");
    } else if (config_path.empty()) {
      config_path = arg;
    } else {
      return Usage("more than one config given ('" + config_path + "', '" + arg + "')");
    }
  }
  if (config_path.empty()) return Usage("no config given");
  if (out_path.empty()) return Usage("no output given (-o OUT.json)");
  if (hion::model::SamePath(out_path, config_path))
    return Usage("-o " + out_path + " would overwrite the config " + config_path);

  std::string error;
  PincTrainingConfig config;
  if (!LoadPincTrainingConfig(config_path, &config, &error)) return Fail(error);
  // Before the training, not after it.
  if (!hion::model::CheckOutputPath(out_path, &error)) return Fail(error);
  const auto start = std::chrono::steady_clock::now();
  std::function<void(const PincProgress&)> progress;
  if (!quiet) {
    progress = [](const PincProgress& p) {
      std::fprintf(stderr, "[stage %d/%d round %d/%d iter %4d] cost %.3e (rms residual %.2e)%s | %.0fs\n",
                   p.stage + 1, p.stages, p.round + 1, p.rounds, p.iteration, p.cost,
                   std::sqrt(2.0 * p.cost), p.round_done ? " round done" : "", p.elapsed);
    };
  }
  PincWeightsFile weights;
  if (!TrainPinc(config, progress, held_out, &weights, &error)) return Fail(error);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!SavePincWeightsFile(out_path, weights, &error)) return Fail(error);
  if (!quiet) {
    const PincAccuracy& a = weights.provenance.held_out;
    std::fprintf(stderr,
                 "done in %.1fs, %d iterations; residual rms %.2e on the last round's points\n"
                 "held-out (%d samples vs RK4): x(T_s) rms %s max %s; %d-window rollout rms %s "
                 "max %s\nwrote %s\n",
                 seconds, weights.provenance.iterations, weights.provenance.residual_rms, a.samples,
                 Vector(a.window_rms).c_str(), Vector(a.window_max).c_str(), a.windows,
                 Vector(a.rollout_rms).c_str(), Vector(a.rollout_max).c_str(), out_path.c_str());
  }
  return 0;
}

int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::bad_alloc&) {
    return Fail("out of memory");
  } catch (const std::exception& e) {
    return Fail(std::string("internal error: ") + e.what());
  }
}
