// hion-evaluate: measures a trained controller on held-out samples of its own distribution.
//
//   hion-evaluate WEIGHTS.json [--samples N] [--seed S] [--oracle-intervals N] [--json OUT]
//
// Prints terminal error, open-loop cost against the direct-transcription optimum (and the
// closed-form limit where one exists), and the PMP residual RMS. Exit 0 on success, 1 on a bad
// file, 2 on usage.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <string>

#include <nlohmann/json.hpp>

#include "hion/train/evaluation.h"
#include "hion/model/formats.h"

namespace {
using namespace hion::train;

int Usage(const std::string& m) {
  std::fprintf(stderr,
               "hion-evaluate: %s\nusage: hion-evaluate WEIGHTS.json [--samples N] [--seed S] "
               "[--oracle-intervals N] [--json OUT]\n",
               m.c_str());
  return 2;
}

bool ParseInt(const char* text, long long lo, long long hi, long long* out) {
  char* end = nullptr;
  const long long v = std::strtoll(text, &end, 10);
  if (end == text || *end != '\0' || v < lo || v > hi) return false;
  *out = v;
  return true;
}

nlohmann::json QuantilesJson(const Quantiles& q) {
  return {{"median", q.median}, {"p95", q.p95}, {"max", q.max}, {"count", q.count}};
}
}  // namespace

int Main(int argc, char** argv) {
  std::string weights_path, json_path;
  EvaluationOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    long long v = 0;
    if ((arg == "--samples" || arg == "--seed" || arg == "--oracle-intervals") && i + 1 < argc) {
      if (!ParseInt(argv[++i], arg == "--seed" ? 0 : 1, arg == "--seed" ? (1LL << 62) : 100000, &v))
        return Usage("bad value for " + arg);
      if (arg == "--samples") options.samples = static_cast<int>(v);
      else if (arg == "--seed") options.seed = static_cast<std::uint64_t>(v);
      else options.oracle_intervals = static_cast<int>(v);
    } else if (arg == "--json" && i + 1 < argc) {
      json_path = argv[++i];
    } else if (arg == "-h" || arg == "--help") {
      std::printf("usage: hion-evaluate WEIGHTS.json [--samples N] [--seed S] "
                  "[--oracle-intervals N] [--json OUT]\n");
      return 0;
    } else if (!arg.empty() && arg[0] == '-') {
      return Usage("unknown option or missing value: '" + arg + "'");
    } else if (weights_path.empty()) {
      weights_path = arg;
    } else {
      return Usage("more than one weights file given");
    }
  }
  if (weights_path.empty()) return Usage("no weights file given");
  if (!json_path.empty() && hion::model::SamePath(json_path, weights_path))
    return Usage("--json " + json_path + " would overwrite the weights file " + weights_path);
  std::string error;
  hion::model::WeightsFile weights;
  if (!hion::model::LoadWeightsFile(weights_path, &weights, &error)) {
    std::fprintf(stderr, "hion-evaluate: error: %s\n", error.c_str());
    return 1;
  }
  // Before the evaluation, not after it.
  if (!json_path.empty() && !hion::model::CheckOutputPath(json_path, &error)) {
    std::fprintf(stderr, "hion-evaluate: error: %s\n", error.c_str());
    return 1;
  }
  Evaluation e;
  if (!EvaluateWeights(weights, options, &e, &error)) {
    std::fprintf(stderr, "hion-evaluate: error: %s\n", error.c_str());
    return 1;
  }
  auto line = [](const char* name, const Quantiles& q) {
    if (q.count == 0) std::printf("%-26s n/a\n", name);
    else std::printf("%-26s median %.6g  p95 %.6g  max %.6g  (n=%d)\n", name, q.median, q.p95, q.max, q.count);
  };
  std::printf("%s: %s, horizon %g, %d held-out samples (seed %llu), oracle N = %d\n",
              weights_path.c_str(), weights.problem.system.c_str(), weights.problem.horizon,
              options.samples, static_cast<unsigned long long>(options.seed), options.oracle_intervals);
  line("terminal error", e.terminal_error);
  line("J_h / J* (transcription)", e.cost_ratio);
  line("J_h / J_lim (closed form)", e.limit_ratio);
  line("J* / J_lim", e.oracle_limit_ratio);
  std::printf("%-26s %d\n", "oracle failures", e.oracle_failures);
  std::printf("%-26s terminal %.3g  costate %.3g  terminal-costate %.3g  stationarity %.3g\n",
              "PMP residual RMS", e.residuals.terminal_state, e.residuals.costate,
              e.residuals.terminal_costate, e.residuals.stationarity);
  if (!json_path.empty()) {
    nlohmann::json j = {
        {"weights", weights_path},
        {"samples", options.samples},
        {"seed", options.seed},
        {"oracle_intervals", options.oracle_intervals},
        {"terminal_error", QuantilesJson(e.terminal_error)},
        {"cost_ratio", QuantilesJson(e.cost_ratio)},
        {"limit_ratio", QuantilesJson(e.limit_ratio)},
        {"oracle_limit_ratio", QuantilesJson(e.oracle_limit_ratio)},
        {"oracle_failures", e.oracle_failures},
        {"residual_rms",
         {{"terminal_state", e.residuals.terminal_state},
          {"costate", e.residuals.costate},
          {"terminal_costate", e.residuals.terminal_costate},
          {"stationarity", e.residuals.stationarity}}}};
    if (!hion::model::WriteFileAtomically(json_path, j.dump(2) + "\n", &error)) {
      std::fprintf(stderr, "hion-evaluate: error: %s\n", error.c_str());
      return 1;
    }
  }
  return 0;
}

int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "hion-evaluate: error: out of memory\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hion-evaluate: error: internal error: %s\n", e.what());
  }
  return 1;
}
