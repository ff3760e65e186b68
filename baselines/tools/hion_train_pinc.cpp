// hion-train-pinc: fits a PINC model (hion/baselines/pinc.h) to the physics of a config.
//
//   hion-train-pinc CONFIG.json -o OUT.json [--held-out N] [--quiet]
//
// Progress goes to stderr: one line per round, and every 10 s within long rounds. The held-out
// accuracy (N samples, default 2000, against RK4 of the ODE) is measured at the end and stored
// in the weights file's provenance. Exit status: 0 done, 1 training or I/O failure (no weights
// written), 2 usage. `hion-train-pinc --help` lists the flags.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "hion/baselines/pinc.h"
#include "hion/cli/cli.h"
#include "hion/model/formats.h"

namespace {

using namespace hion::baselines;

std::string Vector(const std::vector<double>& v) {
  std::string s = "(";
  char buf[32];
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s%.2e", i ? ", " : "", v[i]);
    s += buf;
  }
  return s + ")";
}

struct Arguments {
  std::string config_path, out_path;
  int held_out = 2000;
  bool quiet = false;
};

// What --help says besides the flags (its line breaks are kept).
constexpr char kDescription[] = R"(
Progress goes to stderr: one line per round, and every 10 s within long rounds. The held-out
accuracy (against RK4 of the ODE) is measured at the end and stored in the weights file's
provenance. Formats: docs/formats.md.)";

hion::cli::Tool MakeTool(Arguments* a) {
  hion::cli::ToolInfo info("hion-train-pinc",
      "Fits a PINC model (hion/baselines/pinc.h) to the physics of a config.",
      kDescription);
  info.examples = {"hion-train-pinc weights/pinc-vdp.config.json -o pinc.json"};
  info.success = "the weights were written";
  info.failure = "a bad config, or training or I/O failed (no weights written)";
  info.reads = {{kPincConfigFormat, kPincFormatVersion, ""}};
  info.writes = {{kPincWeightsFormat, kPincFormatVersion, ""}};
  hion::cli::Tool tool(info);
  tool.Add(hion::cli::Positional("CONFIG.json", "the PINC training config", &a->config_path)
               .Required("no config given")
               .TooMany("more than one config given ('{previous}', '{value}')"));
  tool.Add(hion::cli::Value("--output", "OUT.json", "the weights file to write (replaced atomically)",
                            &a->out_path)
               .Alias("-o")
               .Required("no output given (-o OUT.json)")
               .MissingValue("{flag} needs a path"));
  tool.Add(hion::cli::Value("--held-out", "N", "held-out samples for the accuracy, in [1, 1e7]",
                            hion::cli::IntegerIn(1, 10000000, &a->held_out,
                                                 "--held-out: expected a count in [1, 1e7]"))
               .Default(std::to_string(a->held_out))
               .MissingValue("--held-out needs a count"));
  tool.Add(hion::cli::Switch("--quiet", "no progress lines and no summary", &a->quiet));
  return tool;
}

void PrintSummary(const PincWeightsFile& weights, double seconds, const std::string& out_path) {
  const PincAccuracy& a = weights.provenance.held_out;
  std::fprintf(stderr,
               "done in %.1fs, %d iterations; residual rms %.2e on the last round's points\n"
               "held-out (%d samples vs RK4): x(T_s) rms %s max %s; %d-window rollout rms %s "
               "max %s\nwrote %s\n",
               seconds, weights.provenance.iterations, weights.provenance.residual_rms, a.samples,
               Vector(a.window_rms).c_str(), Vector(a.window_max).c_str(), a.windows,
               Vector(a.rollout_rms).c_str(), Vector(a.rollout_max).c_str(), out_path.c_str());
}

void PrintProgress(const PincProgress& p) {
  std::fprintf(stderr, "[stage %d/%d round %d/%d iter %4d] cost %.3e (rms residual %.2e)%s | %.0fs\n",
               p.stage + 1, p.stages, p.round + 1, p.rounds, p.iteration, p.cost,
               std::sqrt(2.0 * p.cost), p.round_done ? " round done" : "", p.elapsed);
}

int Main(int argc, char** argv) {
  Arguments a;
  const hion::cli::Tool tool = MakeTool(&a);
  int status = 0;
  if (!tool.ParseOrExit(argc, argv, &status)) return status;
  const std::vector<hion::cli::NamedInput> inputs = {{"the config", a.config_path}};
  if (const auto* input = hion::cli::OverwrittenInput(a.out_path, inputs, hion::model::SamePath))
    return tool.UsageError(hion::cli::OverwriteMessage("-o", a.out_path, *input));

  std::string error;
  PincTrainingConfig config;
  if (!LoadPincTrainingConfig(a.config_path, &config, &error)) return tool.Fail(error);
  // Before the training, not after it.
  if (!hion::cli::CheckOutputs({a.out_path}, hion::model::CheckOutputPath, &error))
    return tool.Fail(error);
  const auto start = std::chrono::steady_clock::now();
  std::function<void(const PincProgress&)> progress;
  if (!a.quiet) progress = PrintProgress;
  PincWeightsFile weights;
  if (!TrainPinc(config, progress, a.held_out, &weights, &error)) return tool.Fail(error);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!SavePincWeightsFile(a.out_path, weights, &error)) {  // the training is done: keep it
    std::string kept;
    hion::cli::SaveElsewhere(
        "hion-train-pinc", a.out_path,
        [&](const std::string& path, std::string* e) { return SavePincWeightsFile(path, weights, e); },
        &kept);
    return tool.Fail(error + "; " + kept);
  }
  if (!a.quiet) PrintSummary(weights, seconds, a.out_path);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return hion::cli::RunMain("hion-train-pinc", [&] { return Main(argc, argv); });
}
