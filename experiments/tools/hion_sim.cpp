// hion-sim: runs a scenario file (closed loop or open loop) and writes its trajectories and
// metrics.
//
//   hion-sim SCENARIO.json -o OUTDIR [--repo DIR] [--quiet]
//   hion-sim --check SCENARIO.json [--repo DIR]     validate only: build every run, run none
//
// Writes OUTDIR/trajectory.csv (or trajectory-LABEL.csv per run when the scenario has "runs")
// and OUTDIR/metrics.json; prints one line per run. The scenario is validated completely (every
// controller built, every weights file loaded) before anything runs, and the outputs are
// written to temporary files and renamed, so a bad scenario writes nothing. Relative paths in
// the scenario are tried from its directory, then from --repo (default: this source tree).
// Format: docs/experiments.md. Exit 0 on success, 1 on a bad scenario or a failed run, 2 on
// usage.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>

#include "hion/experiments/experiment.h"
#include "hion/experiments/scenario.h"

namespace {

constexpr const char* kUsage =
    "usage: hion-sim SCENARIO.json -o OUTDIR [--repo DIR] [--quiet]\n"
    "       hion-sim --check SCENARIO.json [--repo DIR]\n";

int Usage(const std::string& message) {
  std::fprintf(stderr, "hion-sim: %s\n%s", message.c_str(), kUsage);
  return 2;
}

// Whether OUTDIR can take the outputs, asked before the runs: an existing directory this
// process can create files in, or a path whose nearest existing ancestor is one (the missing
// directories are created at the end). Probes with a file it removes at once.
bool CheckOutputDirectory(const std::string& dir, std::string* error) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path where(dir);
  if (fs::exists(where, ec)) {
    if (!fs::is_directory(where, ec)) {
      *error = dir + ": exists and is not a directory";
      return false;
    }
  } else {
    do {
      where = where.parent_path();
    } while (!where.empty() && !fs::exists(where, ec));
    if (where.empty()) where = ".";
    if (!fs::is_directory(where, ec)) {
      *error = dir + ": cannot create the output directory: " + where.string() + " is not a directory";
      return false;
    }
  }
  const std::string probe = (where / (".hion-sim-probe." + std::to_string(::getpid()))).string();
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    *error = dir + ": cannot write in " + where.string() + ": " + std::strerror(errno);
    return false;
  }
  ::close(fd);
  ::unlink(probe.c_str());
  return true;
}

void PrintRun(const nlohmann::json& m) {
  const auto number = [&](const char* key) {
    return m.contains(key) && m[key].is_number() ? m[key].get<double>() : std::nan("");
  };
  const std::string label = m.value("label", std::string("run"));
  if (m.contains("skipped")) {
    std::printf("%-28s skipped: %s\n", label.c_str(), m["skipped"].get<std::string>().c_str());
  } else if (m.value("mode", std::string()) == "open-loop") {
    std::printf("%-28s J_h %.6g  J* %.6g  J_h/J* %.4f  terminal error %.3g\n", label.c_str(), number("J_h"),
                number("J_star"), number("J_h_over_J_star"), number("terminal_error"));
  } else {
    const auto& c = m["compute"];
    std::printf("%-28s J %.6g  ∫e² %.6g  max|u| %.4g  max jump %.4g  final error %.3g  compute %.3g µs/tick, "
                "%.3g µs/observation (max %.3g), %.3g ms/s%s\n",
                label.c_str(), number("J"), number("tracking"), number("max_abs_u"), number("max_replan_jump"),
                number("final_error"), 1e6 * c["per_tick_median_s"].get<double>(),
                c["per_observation_or_replan_median_s"].is_number()
                    ? 1e6 * c["per_observation_or_replan_median_s"].get<double>() : std::nan(""),
                c["per_observation_or_replan_max_s"].is_number()
                    ? 1e6 * c["per_observation_or_replan_max_s"].get<double>() : std::nan(""),
                1e3 * c["per_second_of_operation"].get<double>(), m.value("finite", true) ? "" : "  NOT FINITE");
  }
}

int Main(int argc, char** argv) {
  std::string scenario_path, out_dir;
  hion::experiments::ExperimentOptions options;
#ifdef HION_SOURCE_DIR
  options.repo_directory = HION_SOURCE_DIR;
#endif
  bool quiet = false, check = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "-o" || arg == "--output") && i + 1 < argc) {
      out_dir = argv[++i];
    } else if (arg == "--repo" && i + 1 < argc) {
      options.repo_directory = argv[++i];
    } else if (arg == "--check") {
      check = true;
    } else if (arg == "--quiet") {
      quiet = true;
    } else if (arg == "-h" || arg == "--help") {
      std::printf("hion-sim: runs a scenario (docs/experiments.md)\n%s", kUsage);
      return 0;
    } else if (!arg.empty() && arg[0] == '-') {
      return Usage("unknown option or missing value: '" + arg + "'");
    } else if (scenario_path.empty()) {
      scenario_path = arg;
    } else {
      return Usage("more than one scenario given");
    }
  }
  if (scenario_path.empty()) return Usage("no scenario given");
  if (out_dir.empty() && !check) return Usage("no output directory given (-o OUTDIR)");

  std::string error;
  hion::experiments::Scenario scenario;
  if (!hion::experiments::LoadScenario(scenario_path, &scenario, &error)) {
    std::fprintf(stderr, "hion-sim: error: %s\n", error.c_str());
    return 1;
  }
  hion::experiments::PreparedScenario prepared;
  if (!hion::experiments::PrepareScenario(scenario, options, &prepared, &error)) {
    std::fprintf(stderr, "hion-sim: error: %s: %s\n", scenario_path.c_str(), error.c_str());
    return 1;
  }
  if (check) {
    std::printf("%s: valid, %zu run(s)\n", scenario_path.c_str(), scenario.runs.size());
    return 0;
  }
  if (!CheckOutputDirectory(out_dir, &error)) {
    std::fprintf(stderr, "hion-sim: error: %s\n", error.c_str());
    return 1;
  }
  std::vector<hion::experiments::RunOutput> outputs;
  if (!hion::experiments::RunScenario(prepared, &outputs, &error)) {
    std::fprintf(stderr, "hion-sim: error: %s: %s\n", scenario_path.c_str(), error.c_str());
    return 1;
  }
  if (!hion::experiments::WriteOutputs(out_dir, scenario, outputs, &error)) {
    std::fprintf(stderr, "hion-sim: error: %s\n", error.c_str());
    return 1;
  }
  if (!quiet) {
    std::printf("%s (%s) -> %s\n", scenario.name.c_str(), scenario_path.c_str(), out_dir.c_str());
    for (const auto& o : outputs) PrintRun(o.metrics);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hion-sim: error: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "hion-sim: error: unknown exception\n");
  }
  return 1;
}
