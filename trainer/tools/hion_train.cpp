// hion-train: fits a T-mano controller to the PMP conditions of a config.
//
//   hion-train CONFIG.json -o OUT.json [--init WEIGHTS.json] [--resume CHECKPOINT.json]
//              [--checkpoint PATH] [--held-out N] [--snapshots DIR] [--quiet]
//
// --init fine-tunes existing weights under the config (another cost, constants, horizon or
// distribution; the architecture must match). Checkpoints go to PATH (default OUT.checkpoint)
// between rounds; --resume continues one exactly. Progress goes to stderr. Exit status: 0 done,
// 1 training or I/O failure (no weights written), 2 usage. `hion-train --help` lists the flags.
#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>


#include <sys/stat.h>
#include <unistd.h>

#include "hion/cli/cli.h"
#include "hion/train/checkpoint.h"
#include "hion/model/formats.h"
#include "hion/model/json_text.h"
#include "hion/train/trainer.h"

namespace {

using namespace hion::train;

struct Arguments {
  std::string config_path, out_path, init_path, resume_path, checkpoint_path, snapshots_dir;
  int held_out = 64;
  bool quiet = false;
};

// What --help says besides the flags (its line breaks are kept).
constexpr char kDescription[] = R"(
--init fine-tunes existing weights under the config (another cost, constants, horizon or
distribution; the architecture must match). Checkpoints are written between rounds and removed
when the weights are written; --resume continues one exactly, to the bytes of an uninterrupted
run. On SIGINT or SIGTERM it prints the command that resumes from the last checkpoint. Progress
goes to stderr: the cost of the accepted weights with its residual groups, and after every round
a held-out check (terminal error, J_h / J_lim where a closed form exists) with the ETA. Formats: docs/formats.md; training: docs/training.md.)";

hion::cli::Tool MakeTool(Arguments* a) {
  hion::cli::ToolInfo info("hion-train",
      "Fits a T-mano controller to the PMP conditions of a training config.",
      kDescription);
  info.examples = {"hion-train weights/vdp-compare.config.json -o my-controller.json",
                   "hion-train changed.config.json -o tuned.json --init my-controller.json",
                   "hion-train cfg.json -o out.json --resume out.json.checkpoint"};
  info.success = "the weights were written";
  info.failure = "a bad input file, or training or I/O failed (no weights written)";
  info.reads = {{"hion-config", hion::model::kFormatVersion, ""},
                {"hion-weights", hion::model::kFormatVersion, "--init"},
                {"hion-checkpoint", hion::model::kFormatVersion, "--resume"}};
  info.writes = {{"hion-weights", hion::model::kFormatVersion, ""}, {"hion-checkpoint", hion::model::kFormatVersion, ""}};
  hion::cli::Tool tool(info);
  using hion::cli::Positional, hion::cli::Value, hion::cli::Switch;
  tool.Add(Positional("CONFIG.json", "the training config", &a->config_path)
               .Required("no config given")
               .TooMany("more than one config given ('{previous}', '{value}')"));
  tool.Add(Value("--output", "OUT.json", "the weights file to write (replaced atomically)", &a->out_path)
               .Alias("-o")
               .Required("no output given (-o OUT.json)")
               .MissingValue("{flag} needs a path"));
  tool.Add(Value("--init", "WEIGHTS.json", "start from these weights (fine-tuning)", &a->init_path)
               .MissingValue("--init needs a weights file"));
  tool.Add(Value("--resume", "CHECKPOINT.json", "continue this checkpoint of the same config",
                 &a->resume_path)
               .MissingValue("--resume needs a checkpoint file"));
  tool.Add(Value("--checkpoint", "PATH", "where checkpoints go between rounds", &a->checkpoint_path)
               .Default("OUT.json.checkpoint")
               .MissingValue("--checkpoint needs a path"));
  tool.Add(Value("--held-out", "N",
                 "held-out samples checked after every round (terminal error, J_h / J_lim "
                 "without the oracle, as hion-evaluate --no-oracle); 0: no check, in [0, 100000]",
                 hion::cli::IntegerIn(0, 100000, &a->held_out, "bad value for {flag}"))
               .Default("64"));
  tool.Add(Value("--snapshots", "DIR",
                 "also write the weights after every round to DIR/round-NNNN.json and a line "
                 "per round (elapsed seconds, held-out figures) to DIR/rounds.tsv: "
                 "time-to-quality curves (bench/time-to-quality.sh)",
                 &a->snapshots_dir)
               .MissingValue("--snapshots needs a directory"));
  tool.Add(Switch("--quiet", "no progress lines", &a->quiet));
  return tool;
}

// The usage errors that need more than one flag; "" when there is none.
std::string CheckPaths(const Arguments& a) {
  if (!a.init_path.empty() && !a.resume_path.empty())
    return "--init and --resume exclude each other (a checkpoint knows its start)";
  // An output over an input would destroy it (the config, the weights to fine-tune); the
  // weights over the checkpoint would be deleted with it at the end. The checkpoint may be the
  // --resume one: it is replaced by its successors.
  const hion::cli::NamedInput inputs[] = {{"the config", a.config_path},
                                          {"the --init weights", a.init_path},
                                          {"the --resume checkpoint", a.resume_path}};
  for (const hion::cli::NamedInput& input : inputs) {
    if (input.path.empty()) continue;
    if (hion::model::SamePath(a.out_path, input.path)) return hion::cli::OverwriteMessage("-o", a.out_path, input);
    if (&input != &inputs[2] && hion::model::SamePath(a.checkpoint_path, input.path))
      return "the checkpoint " + a.checkpoint_path + " would overwrite " + input.what + " " + input.path;
  }
  if (hion::model::SamePath(a.out_path, a.checkpoint_path))
    return "-o and --checkpoint name the same file (" + a.out_path + ")";
  return "";
}

// Whether the checkpoint path may take this run's checkpoints: nothing is there, or a checkpoint
// of this very config (an earlier run of the same training, replaced as it starts over), or the
// one --resume continues. Anything else — another file, a link, a checkpoint of another config —
// would be replaced by the first checkpoint and deleted with the last: refused before the work.
bool CheckCheckpointPath(const Arguments& a, const hion::model::TrainingConfig& config,
                         std::string* error) {
  if (!a.resume_path.empty() && hion::model::SamePath(a.resume_path, a.checkpoint_path)) return true;
  struct stat status {};
  if (::lstat(a.checkpoint_path.c_str(), &status) != 0) return true;  // nothing there
  std::string why;
  Checkpoint found;
  if (!S_ISREG(status.st_mode))
    why = S_ISLNK(status.st_mode) ? "a symbolic link" : "not a regular file";
  else if (!LoadCheckpoint(a.checkpoint_path, &found, &why))
    why = "not a checkpoint (" + why + ")";
  else if (hion::model::TrainingConfigToJson(found.config) != hion::model::TrainingConfigToJson(config))
    why = "a checkpoint of another config";
  else
    return true;
  *error = "the checkpoint path " + a.checkpoint_path + " holds " + why +
           "; it is left as it is: remove it, or give --checkpoint another path";
  return false;
}

// Where training starts: a checkpoint, weights to fine-tune, or the config's initial parameters.
bool LoadStart(const Arguments& a, const hion::model::TrainingConfig& config, TrainingState* state,
               std::string* parent, std::string* error) {
  if (!a.resume_path.empty()) {
    Checkpoint c;
    if (!LoadCheckpoint(a.resume_path, &c, error)) return false;
    if (hion::model::TrainingConfigToJson(c.config) != hion::model::TrainingConfigToJson(config)) {
      *error = a.resume_path + ": the checkpoint was made with a different config than " + a.config_path;
      return false;
    }
    *state = c.state;
    *parent = c.parent;
    return true;
  }
  if (!a.init_path.empty()) {
    hion::model::WeightsFile init;
    if (!hion::model::LoadWeightsFile(a.init_path, &init, error)) return false;
    if (init.problem.system != config.problem.system) {
      *error = "--init: weights are for system '" + init.problem.system + "', the config trains '" +
               config.problem.system + "'";
      return false;
    }
    // The first field that differs, named as the config names it.
    const struct {
      const char* name;
      const hion::model::NetworkSpec &weights, &config;
    } networks[] = {{"state_network", init.state_network, config.state_network},
                    {"costate_network", init.costate_network, config.costate_network}};
    for (const auto& n : networks) {
      const struct {
        const char* field;
        int weights, config;
      } fields[] = {{"width", n.weights.width, n.config.width},
                    {"depth", n.weights.depth, n.config.depth},
                    {"blocks", n.weights.blocks, n.config.blocks}};
      for (const auto& f : fields) {
        if (f.weights == f.config) continue;
        *error = std::string("--init: the weights' ") + n.name + "." + f.field + " is " +
                 std::to_string(f.weights) + ", the config's " + std::to_string(f.config) +
                 " (fine-tuning keeps the architecture)";
        return false;
      }
    }
    state->params = hion::model::FlatParams(init);
    *parent = hion::model::ValidUtf8(a.init_path);  // recorded as text in the weights
    return true;
  }
  if (!CheckTrainingMemory(config, error) || !InitialParams(config, &state->params, error)) {
    *error = a.config_path + ": " + *error;
    return false;
  }
  return true;
}

std::string Duration(double seconds) {
  if (seconds < 0) return "unknown";
  char buf[32];
  if (seconds < 120) std::snprintf(buf, sizeof buf, "%.0fs", seconds);
  else if (seconds < 7200) std::snprintf(buf, sizeof buf, "%.1fmin", seconds / 60);
  else std::snprintf(buf, sizeof buf, "%.1fh", seconds / 3600);
  return buf;
}

void PrintProgress(const TrainingProgress& p) {
  if (!p.has_groups) return;
  std::fprintf(stderr,
               "[stage %d/%d round %d/%d iter %3d] cost %.3e | rms terminal %.2e costate %.2e "
               "terminal-costate %.2e stationarity %.2e | %s elapsed, ETA %s\n",
               p.stage + 1, p.stages, p.round + 1, p.rounds, p.iteration, p.cost,
               p.groups.terminal_state, p.groups.costate, p.groups.terminal_costate,
               p.groups.stationarity, Duration(p.elapsed).c_str(), Duration(p.eta).c_str());
}

// " (bar B)" after a figure, when the config has that bar.
std::string BarText(const std::optional<double>& bar) {
  if (!bar) return "";
  char text[48];
  std::snprintf(text, sizeof text, " (bar %.3g)", *bar);
  return text;
}

void PrintRoundCheck(const RoundCheck& c, const hion::model::QualityBars& bars) {
  if (c.samples == 0) return;
  std::string ratio;
  if (std::isfinite(c.limit_ratio_median)) {
    char text[64];
    std::snprintf(text, sizeof text, ", J_h/J_lim median %.4f", c.limit_ratio_median);
    ratio = text + BarText(bars.cost_ratio_median);
  }
  std::fprintf(stderr,
               "[stage %d/%d round %d/%d done] held-out (%d samples): terminal error median "
               "%.2e%s p95 %.2e%s%s | %s elapsed, ETA %s\n",
               c.stage + 1, c.stages, c.round + 1, c.rounds, c.samples, c.terminal_error_median,
               BarText(bars.terminal_error_median).c_str(), c.terminal_error_p95,
               BarText(bars.terminal_error_p95).c_str(), ratio.c_str(),
               Duration(c.elapsed).c_str(), Duration(c.eta).c_str());
}

/// --snapshots: every round's weights and a line of rounds.tsv (`*tsv`: its text so far; the
/// file is rewritten whole, atomically, as every output is). False, with a message, when they
/// cannot be written (training goes on; the curve is what is lost).
bool WriteSnapshot(const std::string& dir, const hion::model::TrainingConfig& config,
                   const std::string& parent, const RoundCheck& c, int index, std::string* tsv,
                   std::string* error) {
  hion::model::WeightsFile w;
  if (!MakeWeightsFile(config, *c.params, parent, c.iterations, &w, error))
    return false;
  char name[32];
  std::snprintf(name, sizeof name, "round-%04d.json", index);
  if (!hion::model::SaveWeightsFile(dir + "/" + name, w, error)) return false;
  if (tsv->empty())
    *tsv = "round\tstage\tstage_round\telapsed_s\tcheck_s\tsamples\tterminal_median\t"
           "terminal_p95\tlimit_ratio_median\tweights\n";
  char line[512];
  std::snprintf(line, sizeof line, "%d\t%d\t%d\t%.3f\t%.3f\t%d\t%.6g\t%.6g\t%.6g\t%s\n", index,
                c.stage + 1, c.round + 1, c.elapsed, c.check_seconds, c.samples,
                c.terminal_error_median, c.terminal_error_p95, c.limit_ratio_median, name);
  *tsv += line;
  return hion::model::WriteFileAtomically(dir + "/rounds.tsv", *tsv, error);
}

// What a SIGINT or SIGTERM prints before the process dies of it: how to resume. The handler
// may only write(2) a prepared buffer; two buffers, switched by one sig_atomic_t, so that a
// signal arriving while the message is replaced reads a complete one.
struct InterruptMessage {
  char text[2][8192];
  std::size_t size[2] = {0, 0};
  volatile std::sig_atomic_t current = 0;
};
InterruptMessage g_interrupt;

void SetInterruptMessage(const std::string& message) {
  const int next = 1 - g_interrupt.current;
  const std::size_t n = std::min(message.size(), sizeof g_interrupt.text[next]);
  std::memcpy(g_interrupt.text[next], message.data(), n);
  g_interrupt.size[next] = n;
  g_interrupt.current = next;
}

extern "C" void OnInterrupt(int signal) {
  const int i = g_interrupt.current;
  if (::write(STDERR_FILENO, g_interrupt.text[i], g_interrupt.size[i]) < 0) {
  }
  std::signal(signal, SIG_DFL);  // die of the signal, as the caller expects (exit 128 + signal)
  std::raise(signal);
}

// The argument quoted for a POSIX shell when it needs it.
std::string ShellQuoted(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789_-./=:+,@%") == std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string ResumeCommand(const Arguments& a) {
  return "hion-train " + ShellQuoted(a.config_path) + " -o " + ShellQuoted(a.out_path) +
         " --resume " + ShellQuoted(a.checkpoint_path) +
         (a.checkpoint_path == a.out_path + ".checkpoint"
              ? std::string()
              : " --checkpoint " + ShellQuoted(a.checkpoint_path));
}

// Whether the checkpoints were written, for the message when training fails, and the file
// (device, inode) this run last wrote or resumed at the checkpoint path: the only one it removes.
struct CheckpointLog {
  bool failed = false, written = false;
  bool ours = false;
  dev_t device = 0;
  ino_t inode = 0;

  void Remember(const std::string& path) {
    struct stat status {};
    ours = ::lstat(path.c_str(), &status) == 0 && S_ISREG(status.st_mode);
    device = status.st_dev;
    inode = status.st_ino;
  }
  /// Removes the checkpoint when what is at `path` is still the file this run wrote there.
  void RemoveIfOurs(const std::string& path) const {
    struct stat status {};
    if (ours && ::lstat(path.c_str(), &status) == 0 && status.st_dev == device &&
        status.st_ino == inode)
      ::unlink(path.c_str());
  }
};

// Trains from `state` and writes the weights; the checkpoint goes when they are written.
int TrainAndWrite(const hion::cli::Tool& tool, const Arguments& a, const hion::model::TrainingConfig& config,
                  const TrainingState& state, const std::string& parent) {
  TrainingObserver observer;
  if (!a.quiet) observer.on_progress = PrintProgress;
  observer.held_out_samples = a.held_out;
  int snapshots = 0;
  bool snapshot_warned = false;
  std::string rounds_tsv;
  if (!a.quiet || !a.snapshots_dir.empty()) {
    observer.on_round = [&](const RoundCheck& c) {
      if (!a.quiet) PrintRoundCheck(c, config.bars);
      if (a.snapshots_dir.empty()) return;
      std::string e;
      if (!WriteSnapshot(a.snapshots_dir, config, parent, c, snapshots++, &rounds_tsv, &e) &&
          !snapshot_warned) {
        tool.Warn("snapshot not written (no more warnings): " + e);
        snapshot_warned = true;
      }
    };
  }
  CheckpointLog log;
  const bool resuming_in_place =
      !a.resume_path.empty() && hion::model::SamePath(a.resume_path, a.checkpoint_path);
  if (resuming_in_place) log.Remember(a.checkpoint_path);
  SetInterruptMessage(resuming_in_place
                          ? "\nhion-train: interrupted; the checkpoint " + a.checkpoint_path +
                                " is intact: resume with\n  " + ResumeCommand(a) + "\n"
                          : "\nhion-train: interrupted before the first checkpoint; no weights "
                            "written, nothing to resume (run again)\n");
  std::signal(SIGINT, OnInterrupt);
  std::signal(SIGTERM, OnInterrupt);
  observer.on_checkpoint = [&](const TrainingState& s) {
    std::string e;
    if (!SaveCheckpoint(a.checkpoint_path, {config, parent, s}, &e)) {
      tool.Warn("checkpoint not written: " + e);
      log.failed = true;
    } else {
      log.written = true;
      log.Remember(a.checkpoint_path);
      const bool done = s.stage >= static_cast<int>(config.schedule.size());
      if (!a.quiet && !done)
        std::fprintf(stderr, "hion-train: checkpoint %s written (next: stage %d, round %d)\n",
                     a.checkpoint_path.c_str(), s.stage + 1, s.round + 1);
      SetInterruptMessage("\nhion-train: interrupted; no weights written; the checkpoint " +
                          a.checkpoint_path + " (next: stage " + std::to_string(s.stage + 1) +
                          ", round " + std::to_string(s.round + 1) +
                          ") is intact: resume with\n  " + ResumeCommand(a) + "\n");
    }
  };
  std::string error;
  hion::model::WeightsFile weights;
  if (!Train(config, state, parent, observer, &weights, &error)) {
    // Checkpoints are written only after rounds that stayed finite, so the last one is good.
    const bool have_checkpoint =
        log.written || (!a.resume_path.empty() && hion::model::SamePath(a.resume_path, a.checkpoint_path));
    return tool.Fail(error + "; no weights written" +
                     (log.failed        ? std::string()
                      : have_checkpoint ? "; the last good checkpoint " + a.checkpoint_path + " is intact"
                                        : std::string("; no checkpoint was written")));
  }
  if (!hion::model::SaveWeightsFile(a.out_path, weights, &error)) {
    // The training is done: keep its result (the checkpoint stays too).
    std::string kept;
    const bool saved = hion::cli::SaveElsewhere(
        "hion-train", a.out_path,
        [&](const std::string& path, std::string* e) {
          return hion::model::SaveWeightsFile(path, weights, e);
        },
        &kept);
    return tool.Fail(error + "; " + kept +
                     (log.written && !saved
                          ? "; the checkpoint " + a.checkpoint_path +
                                " of the last round is intact: --resume it to redo only what followed"
                          : std::string()));
  }
  log.RemoveIfOurs(a.checkpoint_path);
  const auto& r = weights.provenance.residuals;
  std::fprintf(stderr,
               "hion-train: wrote %s after %d iterations; rms terminal %.2e costate %.2e "
               "terminal-costate %.2e stationarity %.2e\n",
               a.out_path.c_str(), weights.provenance.iterations, r.terminal_state, r.costate,
               r.terminal_costate, r.stationarity);
  return 0;
}

int Main(int argc, char** argv) {
  Arguments a;
  const hion::cli::Tool tool = MakeTool(&a);
  int status = 0;
  if (!tool.ParseOrExit(argc, argv, &status)) return status;
  if (a.checkpoint_path.empty()) a.checkpoint_path = a.out_path + ".checkpoint";
  if (const std::string problem = CheckPaths(a); !problem.empty()) return tool.UsageError(problem);

  std::string error;
  hion::model::TrainingConfig config;
  if (!hion::model::LoadTrainingConfig(a.config_path, &config, &error)) return tool.Fail(error);
  TrainingState state;
  std::string parent;
  if (!LoadStart(a, config, &state, &parent, &error)) return tool.Fail(error);
  // Before the work, not after it: a missing directory or a directory at -o fails now.
  if (!hion::cli::CheckOutputs({a.out_path, a.checkpoint_path}, hion::model::CheckOutputPath, &error))
    return tool.Fail(error);
  if (!CheckCheckpointPath(a, config, &error)) return tool.Fail(error);
  if (!a.snapshots_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(a.snapshots_dir, ec);
    if (!std::filesystem::is_directory(a.snapshots_dir, ec))
      return tool.Fail("--snapshots: " + a.snapshots_dir + " is not a directory and cannot be made one");
  }
  return TrainAndWrite(tool, a, config, state, parent);
}

}  // namespace

int main(int argc, char** argv) {
  // Nothing may escape as an abort: an allocation that fails (a network too large for the
  // machine) or any other exception becomes one line and exit status 1.
  return hion::cli::RunMain("hion-train", [&] { return Main(argc, argv); });
}
