// hion-train: fits a T-mano controller to the PMP conditions of a config.
//
//   hion-train CONFIG.json -o OUT.json [--init WEIGHTS.json] [--resume CHECKPOINT.json]
//              [--checkpoint PATH] [--quiet]
//
// --init fine-tunes existing weights under the config (another cost, constants, horizon or
// distribution; the architecture must match). Checkpoints go to PATH (default OUT.checkpoint)
// between rounds; --resume continues one exactly. Progress goes to stderr. Exit status: 0 done,
// 1 training or I/O failure (no weights written), 2 usage.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <string>
#include <utility>

#include "hion/train/checkpoint.h"
#include "hion/model/formats.h"
#include "hion/train/trainer.h"

namespace {

using namespace hion::train;

constexpr const char* kUsage =
    "usage: hion-train CONFIG.json -o OUT.json [--init WEIGHTS.json] [--resume CHECKPOINT.json]\n"
    "                  [--checkpoint PATH] [--quiet]\n";

int Usage(const std::string& message) {
  std::fprintf(stderr, "hion-train: %s\n%s", message.c_str(), kUsage);
  return 2;
}
int Fail(const std::string& message) {
  std::fprintf(stderr, "hion-train: error: %s\n", message.c_str());
  return 1;
}

std::string Duration(double seconds) {
  char buf[32];
  if (seconds < 120) std::snprintf(buf, sizeof buf, "%.0fs", seconds);
  else if (seconds < 7200) std::snprintf(buf, sizeof buf, "%.1fmin", seconds / 60);
  else std::snprintf(buf, sizeof buf, "%.1fh", seconds / 3600);
  return buf;
}

}  // namespace

int Main(int argc, char** argv) {
  std::string config_path, out_path, init_path, resume_path, checkpoint_path;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](std::string* dst) {
      if (i + 1 >= argc) return false;
      *dst = argv[++i];
      return true;
    };
    if (arg == "-o" || arg == "--output") {
      if (!value(&out_path)) return Usage(arg + " needs a path");
    } else if (arg == "--init") {
      if (!value(&init_path)) return Usage("--init needs a weights file");
    } else if (arg == "--resume") {
      if (!value(&resume_path)) return Usage("--resume needs a checkpoint file");
    } else if (arg == "--checkpoint") {
      if (!value(&checkpoint_path)) return Usage("--checkpoint needs a path");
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
  if (!init_path.empty() && !resume_path.empty())
    return Usage("--init and --resume exclude each other (a checkpoint knows its start)");
  if (checkpoint_path.empty()) checkpoint_path = out_path + ".checkpoint";
  // An output over an input would destroy it (the config, the weights to fine-tune); the
  // weights over the checkpoint would be deleted with it at the end.
  const std::pair<const char*, const std::string*> inputs[] = {
      {"the config", &config_path}, {"the --init weights", &init_path},
      {"the --resume checkpoint", &resume_path}};
  for (const auto& [name, path] : inputs) {
    if (path->empty()) continue;
    if (hion::model::SamePath(out_path, *path))
      return Usage("-o " + out_path + " would overwrite " + name + " " + *path);
    if (path != &resume_path && hion::model::SamePath(checkpoint_path, *path))
      return Usage("the checkpoint " + checkpoint_path + " would overwrite " + name + " " + *path);
  }
  if (hion::model::SamePath(out_path, checkpoint_path))
    return Usage("-o and --checkpoint name the same file (" + out_path + ")");

  std::string error;
  hion::model::TrainingConfig config;
  if (!hion::model::LoadTrainingConfig(config_path, &config, &error)) return Fail(error);

  TrainingState state;
  std::string parent;
  if (!resume_path.empty()) {
    Checkpoint c;
    if (!LoadCheckpoint(resume_path, &c, &error)) return Fail(error);
    if (hion::model::TrainingConfigToJson(c.config) != hion::model::TrainingConfigToJson(config))
      return Fail(resume_path + ": the checkpoint was made with a different config than " + config_path);
    state = c.state;
    parent = c.parent;
  } else if (!init_path.empty()) {
    hion::model::WeightsFile init;
    if (!hion::model::LoadWeightsFile(init_path, &init, &error)) return Fail(error);
    if (init.problem.system != config.problem.system)
      return Fail("--init: weights are for system '" + init.problem.system + "', the config trains '" +
                  config.problem.system + "'");
    auto same = [](const hion::model::NetworkSpec& a, const hion::model::NetworkSpec& b) {
      return a.width == b.width && a.depth == b.depth && a.blocks == b.blocks;
    };
    if (!same(init.state_network, config.state_network) ||
        !same(init.costate_network, config.costate_network))
      return Fail("--init: the weights' network architecture differs from the config's");
    state.params = hion::model::FlatParams(init);
    parent = init_path;
  } else if (!CheckTrainingMemory(config, &error) ||
             !InitialParams(config, &state.params, &error)) {
    return Fail(config_path + ": " + error);
  }
  // Before the work, not after it: a missing directory or a directory at -o fails now.
  if (!hion::model::CheckOutputPath(out_path, &error) || !hion::model::CheckOutputPath(checkpoint_path, &error))
    return Fail(error);

  TrainingObserver observer;
  if (!quiet) {
    observer.on_progress = [](const TrainingProgress& p) {
      if (!p.has_groups) return;
      std::fprintf(stderr,
                   "[stage %d/%d round %d/%d iter %3d] cost %.3e | rms terminal %.2e costate %.2e "
                   "terminal-costate %.2e stationarity %.2e | %s elapsed, ETA %s\n",
                   p.stage + 1, p.stages, p.round + 1, p.rounds, p.iteration, p.cost,
                   p.groups.terminal_state, p.groups.costate, p.groups.terminal_costate,
                   p.groups.stationarity, Duration(p.elapsed).c_str(), Duration(p.eta).c_str());
    };
  }
  bool checkpoint_failed = false, checkpoint_written = false;
  observer.on_checkpoint = [&](const TrainingState& s) {
    std::string e;
    if (!SaveCheckpoint(checkpoint_path, {config, parent, s}, &e)) {
      std::fprintf(stderr, "hion-train: warning: checkpoint not written: %s\n", e.c_str());
      checkpoint_failed = true;
    } else {
      checkpoint_written = true;
    }
  };

  hion::model::WeightsFile weights;
  if (!Train(config, state, parent, observer, &weights, &error)) {
    // Checkpoints are written only after rounds that stayed finite, so the last one is good.
    const bool have_checkpoint =
        checkpoint_written || (!resume_path.empty() && hion::model::SamePath(resume_path, checkpoint_path));
    return Fail(error + "; no weights written" +
                (checkpoint_failed    ? std::string()
                 : have_checkpoint    ? "; the last good checkpoint " + checkpoint_path + " is intact"
                                      : std::string("; no checkpoint was written")));
  }
  if (!hion::model::SaveWeightsFile(out_path, weights, &error)) return Fail(error);
  std::remove(checkpoint_path.c_str());
  const auto& r = weights.provenance.residuals;
  std::fprintf(stderr,
               "hion-train: wrote %s after %d iterations; rms terminal %.2e costate %.2e "
               "terminal-costate %.2e stationarity %.2e\n",
               out_path.c_str(), weights.provenance.iterations, r.terminal_state, r.costate,
               r.terminal_costate, r.stationarity);
  return 0;
}

int main(int argc, char** argv) {
  // Nothing may escape as an abort: an allocation that fails (a network too large for the
  // machine) or any other exception becomes one line and exit status 1.
  try {
    return Main(argc, argv);
  } catch (const std::bad_alloc&) {
    return Fail("out of memory");
  } catch (const std::exception& e) {
    return Fail(std::string("internal error: ") + e.what());
  }
}
