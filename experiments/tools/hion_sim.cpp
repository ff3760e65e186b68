// hion-sim: runs a scenario file (closed loop or open loop) and writes its trajectories and
// metrics.
//
//   hion-sim SCENARIO.json -o OUTDIR [--repo DIR] [--plot] [--quiet]
//   hion-sim --check SCENARIO.json [--repo DIR]     validate only: build every run, run none
//
// Writes OUTDIR/trajectory.csv (or trajectory-LABEL.csv per run when the scenario has "runs")
// and OUTDIR/metrics.json; prints one line per run. The scenario is validated completely (every
// controller built, every weights file loaded) before anything runs, and the outputs are
// written all or none (hion::model::WriteFilesAtomically), never over an input, so a bad
// scenario writes nothing. Relative paths in the scenario are tried from its directory, then
// from --repo (default: none), then from the source tree hion-sim was built from (recorded
// relative to the executable; an install has none); no other directory is searched.
// Format: docs/experiments.md. Exit 0 on success, 1 on a bad scenario or a failed run (one that
// is not finite or whose cost is not a number: its outputs are written), 2 on usage.
// `hion-sim --help` lists the flags.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "hion/baselines/pinc.h"
#include "hion/cli/cli.h"
#include "hion/experiments/experiment.h"
#include "hion/experiments/scenario.h"
#include "hion/model/files.h"
#include "hion/model/shipped_files.h"

namespace {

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

struct Arguments {
  std::string scenario_path, out_dir;
  hion::experiments::ExperimentOptions options;
  bool quiet = false, check = false, plot = false;
};

// What --help says besides the flags (its line breaks are kept).
constexpr char kDescription[] = R"(
Writes OUTDIR/trajectory.csv (or trajectory-LABEL.csv per run when the scenario has "runs") and
OUTDIR/metrics.json, and prints one line per run. The scenario is validated completely before
anything runs, and the outputs are written to temporary files and renamed, so a bad scenario
writes nothing. A run that does not stay finite (a state, a command or its cost) fails the
command, its outputs written. Relative paths in the scenario are tried from its directory, then
from --repo, then from the source tree this hion-sim was built from (where a shipped scenario
finds "weights/vdp-compare.json"; an installed hion-sim has none), and nowhere else: no
directory above the scenario or the executable is searched, and a file of that tree that
another user owns or every user may write is refused. PNG plots of the outputs: --plot, or
examples/experiments/plot.py OUTDIR afterwards (gnuplot with pngcairo). Format:
docs/experiments.md.)";

// The plot script of the source tree this executable was built from
// (examples/experiments/plot.py) or of its install (share/hion/plot.py), as recorded when it was
// built; "" with `*why` saying why when one is there but another user controls it.
std::string FindPlotScript(std::string* why) {
  return hion::model::FindShippedFile(hion::model::RecordedLocationsOfThisExecutable(),
                                      "examples/experiments/plot.py", "plot.py", why);
}

// Runs `python3 SCRIPT DIR` (no shell between: the paths are passed as they are) and returns its
// exit status, or -1 if it could not be started.
int RunPlotScript(const std::string& script, const std::string& dir) {
  std::string python = "python3", script_arg = script, dir_arg = dir;
  char* const args[] = {python.data(), script_arg.data(), dir_arg.data(), nullptr};
  pid_t pid = 0;
  if (posix_spawnp(&pid, "python3", nullptr, nullptr, args, environ) != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The runs whose outputs are not a result: not finite (a state or command, J, ∫e², the final
// error; J_h or the terminal error in open loop). "" when every run has one.
std::string UnfiniteRuns(const std::vector<hion::experiments::RunOutput>& outputs) {
  std::string runs;
  for (const auto& o : outputs)
    if (!o.skipped && !o.metrics.value("finite", true))
      runs += (runs.empty() ? "\"" : ", \"") + o.label + "\"";
  return runs;
}

hion::cli::Tool MakeTool(Arguments* a) {
  hion::cli::ToolInfo info("hion-sim",
      "Runs a scenario file (closed loop or open loop) and writes its trajectories and metrics.",
      kDescription);
  info.synopsis = {"SCENARIO.json -o OUTDIR [--repo DIR] [--plot] [--quiet]",
                   "--check SCENARIO.json [--repo DIR]"};
  info.examples = {"hion-sim examples/experiments/scenarios/fig11-comparison.json -o out/fig11",
                   "hion-sim --check SCENARIO.json"};
  info.success = "the scenario ran and its outputs were written (--check: it is valid)";
  info.failure = "a bad scenario, a failed run, or outputs that cannot be written (nothing "
                 "written); a run that did not stay finite (its outputs written)";
  info.reads = {{hion::experiments::kScenarioFormat, 1, ""},
                {"hion-weights", hion::model::kFormatVersion, "controllers"},
                {hion::baselines::kPincWeightsFormat, hion::baselines::kPincFormatVersion, "controllers"}};
  info.writes = {{"hion-metrics", 1, "metrics.json"}};
  // The two checks of the old parser were one message: keep it for both.
  info.unknown_flag_message = "unknown option or missing value: '{flag}'";
  info.missing_value_message = "unknown option or missing value: '{flag}'";
  hion::cli::Tool tool(info);
  tool.Add(hion::cli::Positional("SCENARIO.json", "the scenario file", &a->scenario_path)
               .Required("no scenario given")
               .TooMany("more than one scenario given"));
  tool.Add(hion::cli::Value("--output", "OUTDIR", "the output directory (required unless --check)",
                            &a->out_dir)
               .Alias("-o"));
  tool.Add(hion::cli::Value("--repo", "DIR", "where relative paths of the scenario are tried second",
                            &a->options.repo_directory)
               .Default("none: the scenario's directory, then the source tree hion-sim was "
                        "built from"));
  tool.Add(hion::cli::Switch("--check", "validate only: build every run, run none", &a->check));
  tool.Add(hion::cli::Switch("--plot",
                             "then write PNG plots next to the CSVs with examples/experiments/"
                             "plot.py of the source tree hion-sim was built from, or the "
                             "install's share/hion/plot.py (python3 and gnuplot)",
                             &a->plot));
  tool.Add(hion::cli::Switch("--quiet", "no summary lines", &a->quiet));
  return tool;
}

int Main(int argc, char** argv) {
  Arguments a;
  const hion::cli::Tool tool = MakeTool(&a);
  int status = 0;
  if (!tool.ParseOrExit(argc, argv, &status)) return status;
  if (a.out_dir.empty() && !a.check) return tool.UsageError("no output directory given (-o OUTDIR)");
  const std::string& scenario_path = a.scenario_path;
  const std::string& out_dir = a.out_dir;

  a.options.shipped_directory =
      hion::model::FindShippedDirectory(hion::model::RecordedLocationsOfThisExecutable(),
                                        hion::model::ExecutableDirectory())
          .path;
  std::string error;
  hion::experiments::Scenario scenario;
  if (!hion::experiments::LoadScenario(scenario_path, &scenario, &error)) return tool.Fail(error);
  hion::experiments::PreparedScenario prepared;
  if (!hion::experiments::PrepareScenario(scenario, a.options, &prepared, &error))
    return tool.Fail(scenario_path + ": " + error);
  if (a.check) {
    std::printf("%s: valid, %zu run(s)\n", scenario_path.c_str(), scenario.runs.size());
    return 0;
  }
  if (!hion::cli::CheckOutputs({out_dir}, CheckOutputDirectory, &error)) return tool.Fail(error);
  // An input named like an output (OUTDIR/metrics.json as the scenario, a weights file called
  // OUTDIR/trajectory.csv) would be destroyed by the run: refuse before it.
  std::vector<hion::cli::NamedInput> inputs = {{"the scenario", scenario_path}};
  for (const std::string& path : prepared.inputs) inputs.push_back({"the controller file", path});
  for (const std::string& name : prepared.output_names) {
    const std::string output = (std::filesystem::path(out_dir) / name).string();
    if (const auto* input = hion::cli::OverwrittenInput(output, inputs, hion::model::SamePath))
      return tool.UsageError(hion::cli::OverwriteMessage("-o", output, *input));
  }
  std::vector<hion::experiments::RunOutput> outputs;
  if (!hion::experiments::RunScenario(prepared, &outputs, &error))
    return tool.Fail(scenario_path + ": " + error);
  if (!hion::experiments::WriteOutputs(out_dir, scenario, outputs, &error)) return tool.Fail(error);
  if (!a.quiet) {
    std::printf("%s (%s) -> %s\n", scenario.name.c_str(), scenario_path.c_str(), out_dir.c_str());
    for (const auto& o : outputs) PrintRun(o.metrics);
  }
  if (const std::string runs = UnfiniteRuns(outputs); !runs.empty())
    return tool.Fail(scenario_path + ": run " + runs + " did not stay finite (a state, a command "
                     "or its cost; \"finite\": false in " + out_dir + "/metrics.json, where it "
                     "stopped: simulated_until); the outputs are written");
  if (a.plot) {
    std::string why;
    const std::string script = FindPlotScript(&why);
    if (script.empty())
      return tool.Fail("--plot: " +
                       (why.empty() ? std::string("no examples/experiments/plot.py in the source "
                                                  "tree this hion-sim was built from, nor "
                                                  "share/hion/plot.py in its install")
                                    : why) +
                       " (the outputs are written; plot them with plot.py of a Hion tree you "
                       "trust)");
    std::fflush(stdout);
    const int status = RunPlotScript(script, out_dir);
    if (status != 0)
      return tool.Fail("--plot: " + script + " failed" +
                       (status > 0 ? " (exit " + std::to_string(status) + ")" : "") +
                       "; the outputs are written");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return hion::cli::RunMain("hion-sim", [&] { return Main(argc, argv); });
}
