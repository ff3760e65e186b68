// hion-evaluate: measures a trained controller on held-out samples of its own distribution.
//
//   hion-evaluate WEIGHTS.json [--samples N] [--seed S] [--oracle-intervals N] [--json OUT]
//                 [--no-oracle] [--quiet] [--require-bars]
//
// Prints terminal error, open-loop cost against the direct-transcription optimum (and the
// closed-form limit where one exists), the same two for the plant's own dynamics integrated
// under the plan's control, and the PMP residual RMS, then a verdict against the bars of the
// weights' config. Progress (samples done, ETA) goes to stderr unless --quiet. Exit 0 on
// success, 1 on a bad file, 2 on usage, 3 with --require-bars when a bar is not met. `hion-evaluate --help` lists the flags.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hion/cli/cli.h"
#include "hion/train/evaluation.h"
#include "hion/model/formats.h"
#include "hion/model/json_text.h"

namespace {
using namespace hion::train;

struct Arguments {
  std::string weights_path, json_path;
  EvaluationOptions options;
  bool no_oracle = false;
  bool quiet = false;
  bool require_bars = false;
};

constexpr int kBarNotMet = 3;  // with --require-bars

// One stderr line every few seconds while the samples are evaluated (the oracle's solves take
// most of a minute for 200 samples), and one when they are done.
class ProgressLines {
 public:
  void operator()(int done, int total) {
    const double elapsed = Seconds();
    if (done < total && elapsed - last_ < 5.0) return;
    last_ = elapsed;
    const double eta = done > 0 ? elapsed * (total - done) / done : 0.0;
    if (done < total)
      std::fprintf(stderr, "hion-evaluate: %d/%d samples, %.0f s elapsed, ETA %.0f s\n", done, total,
                   elapsed, eta);
    else
      std::fprintf(stderr, "hion-evaluate: %d/%d samples in %.0f s; PMP residuals next\n", done,
                   total, elapsed);
  }

 private:
  double Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  double last_ = 0.0;
};

// What --help says besides the flags (its line breaks are kept).
constexpr char kDescription[] = R"(
Prints the terminal error, the open-loop cost against the direct-transcription optimum (and the
closed-form limit where one exists), the terminal error and cost of the plant's own dynamics
integrated under the plan's control, and the PMP residual RMS (docs/training.md).)";

hion::cli::Tool MakeTool(Arguments* a) {
  hion::cli::ToolInfo info("hion-evaluate",
      "Measures a trained controller on held-out samples of its own distribution.",
      kDescription);
  info.examples = {"hion-evaluate weights/vdp-compare.json",
                   "hion-evaluate my-controller.json --samples 200 --json evaluation.json"};
  info.success = "the report was printed (and --json written)";
  info.failure = "a bad weights file, or the evaluation or the --json output failed";
  info.other_statuses = {{kBarNotMet, "--require-bars and a bar of the weights' config is not met, "
                                      "or none applies (the report is still printed)"}};
  info.reads = {{"hion-weights", hion::model::kFormatVersion, ""}};
  // The two checks of the old parser were one message: keep it for both.
  info.unknown_flag_message = "unknown option or missing value: '{flag}'";
  info.missing_value_message = "unknown option or missing value: '{flag}'";
  hion::cli::Tool tool(info);
  using hion::cli::IntegerIn;
  const char* const bad = "bad value for {flag}";
  tool.Add(hion::cli::Positional("WEIGHTS.json", "the weights file to evaluate", &a->weights_path)
               .Required("no weights file given")
               .TooMany("more than one weights file given"));
  tool.Add(hion::cli::Value("--samples", "N", "held-out samples, in [1, 100000]",
                            IntegerIn(1, 100000, &a->options.samples, bad))
               .Default(std::to_string(a->options.samples)));
  tool.Add(hion::cli::Value("--seed", "S", "seed of the held-out samples, in [0, 2^62]",
                            IntegerIn(0, 1LL << 62, &a->options.seed, bad))
               .Default(std::to_string(a->options.seed)));
  tool.Add(hion::cli::Value("--oracle-intervals", "N",
                            "intervals N of the direct-transcription oracle, in [1, 100000]",
                            IntegerIn(1, 100000, &a->options.oracle_intervals, bad))
               .Default(std::to_string(a->options.oracle_intervals)));
  tool.Add(hion::cli::Value("--json", "OUT", "also write the results as JSON (replaced atomically)",
                            &a->json_path));
  tool.Add(hion::cli::Switch("--no-oracle",
                             "skip the direct-transcription oracle: J* and the ratios to it are "
                             "n/a; J_h / J_lim and the terminal errors stay (seconds, not minutes)",
                             &a->no_oracle));
  tool.Add(hion::cli::Switch("--quiet", "no progress lines on stderr", &a->quiet));
  tool.Add(hion::cli::Switch("--require-bars",
                             "exit with status 3 unless every bar of the weights' config that "
                             "applies is met (a gate for scripts and CI)",
                             &a->require_bars));
  return tool;
}

nlohmann::json QuantilesJson(const Quantiles& q) {
  return {{"median", q.median}, {"p95", q.p95}, {"max", q.max}, {"count", q.count}};
}

/// Prints the report; true when bars applied and every one was met.
bool PrintReport(const Arguments& a, const hion::model::WeightsFile& weights, const Evaluation& e) {
  const EvaluationOptions& options = a.options;
  const std::string& weights_path = a.weights_path;
  auto line = [](const char* name, const Quantiles& q) {
    if (q.count == 0) std::printf("%-26s n/a\n", name);
    else std::printf("%-26s median %.6g  p95 %.6g  max %.6g  (n=%d)\n", name, q.median, q.p95, q.max, q.count);
  };
  std::printf("%s: %s, horizon %g, %d held-out samples (seed %llu), %s\n",
              weights_path.c_str(), weights.problem.system.c_str(), weights.problem.horizon,
              options.samples, static_cast<unsigned long long>(options.seed),
              options.oracle ? ("oracle N = " + std::to_string(options.oracle_intervals)).c_str()
                             : "no oracle");
  line("terminal error", e.terminal_error);
  line("J_h / J* (transcription)", e.cost_ratio);
  line("J_h / J_lim (closed form)", e.limit_ratio);
  line("J* / J_lim", e.oracle_limit_ratio);
  line("plant terminal error", e.plant_terminal_error);
  line("J_plant / J*", e.plant_cost_ratio);
  if (std::isfinite(e.fraction_beyond_bound))  // bounded controls
    std::printf("%-26s %.3g %% of plan points\n", "u_h beyond 1.01 x bound",
                100.0 * e.fraction_beyond_bound);
  std::printf("%-26s %d\n", "oracle failures", e.oracle_failures);
  std::printf("%-26s terminal %.3g  costate %.3g  terminal-costate %.3g  stationarity %.3g\n",
              "PMP residual RMS", e.residuals.terminal_state, e.residuals.costate,
              e.residuals.terminal_costate, e.residuals.stationarity);
  const std::vector<BarVerdict> verdicts = JudgeBars(weights.provenance.config.bars, e);
  if (verdicts.empty()) {
    std::printf("%-26s %s\n", "verdict",
                weights.provenance.config.bars.empty()
                    ? "no bars in the weights' config"
                    : "no bar applies to what was evaluated");
    return false;
  }
  bool all = true;
  for (const BarVerdict& v : verdicts) {
    std::printf("%-26s %s %.4g %s %.4g\n", v.met ? "bar met" : "bar NOT met", v.name.c_str(),
                v.value, v.met ? "<=" : ">", v.bar);
    all = all && v.met;
  }
  std::printf("%-26s %s\n", "verdict", all ? "every bar met" : "a bar is not met");
  return all;
}

std::string ReportJson(const Arguments& a, const hion::model::WeightsFile& weights,
                       const Evaluation& e) {
  const EvaluationOptions& options = a.options;
  nlohmann::json bars = nlohmann::json::array();
  for (const BarVerdict& v : JudgeBars(weights.provenance.config.bars, e))
    bars.push_back({{"name", v.name}, {"value", v.value}, {"bar", v.bar}, {"met", v.met}});
  const nlohmann::json j = {
      {"bars", bars},
      {"weights", hion::model::ValidUtf8(a.weights_path)},
      {"samples", options.samples},
      {"seed", options.seed},
      {"oracle_intervals", options.oracle ? nlohmann::json(options.oracle_intervals) : nlohmann::json()},
      {"terminal_error", QuantilesJson(e.terminal_error)},
      {"cost_ratio", QuantilesJson(e.cost_ratio)},
      {"limit_ratio", QuantilesJson(e.limit_ratio)},
      {"oracle_limit_ratio", QuantilesJson(e.oracle_limit_ratio)},
      {"plant_terminal_error", QuantilesJson(e.plant_terminal_error)},
      {"plant_cost_ratio", QuantilesJson(e.plant_cost_ratio)},
      {"oracle_failures", e.oracle_failures},
      {"fraction_beyond_bound", std::isfinite(e.fraction_beyond_bound)
                                    ? nlohmann::json(e.fraction_beyond_bound)
                                    : nlohmann::json()},
      {"residual_rms",
       {{"terminal_state", e.residuals.terminal_state},
        {"costate", e.residuals.costate},
        {"terminal_costate", e.residuals.terminal_costate},
        {"stationarity", e.residuals.stationarity}}}};
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

int Main(int argc, char** argv) {
  Arguments a;
  const hion::cli::Tool tool = MakeTool(&a);
  int status = 0;
  if (!tool.ParseOrExit(argc, argv, &status)) return status;
  if (!a.json_path.empty()) {
    const std::vector<hion::cli::NamedInput> inputs = {{"the weights file", a.weights_path}};
    if (const auto* input = hion::cli::OverwrittenInput(a.json_path, inputs, hion::model::SamePath))
      return tool.UsageError(hion::cli::OverwriteMessage("--json", a.json_path, *input));
  }
  std::string error;
  hion::model::WeightsFile weights;
  if (!hion::model::LoadWeightsFile(a.weights_path, &weights, &error)) return tool.Fail(error);
  // Before the evaluation, not after it.
  if (!hion::cli::CheckOutputs({a.json_path}, hion::model::CheckOutputPath, &error)) return tool.Fail(error);
  Evaluation e;
  a.options.oracle = !a.no_oracle;
  if (!a.quiet) a.options.on_sample = ProgressLines();
  if (!EvaluateWeights(weights, a.options, &e, &error)) return tool.Fail(error);
  const bool bars_met = PrintReport(a, weights, e);
  if (!a.json_path.empty() && !hion::model::WriteFileAtomically(a.json_path, ReportJson(a, weights, e), &error))
    return tool.Fail(error);
  return a.require_bars && !bars_met ? kBarNotMet : 0;
}

}  // namespace

int main(int argc, char** argv) {
  return hion::cli::RunMain("hion-evaluate", [&] { return Main(argc, argv); });
}
