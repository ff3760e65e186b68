// hion-reader-limits: the largest input each Hion reader accepts, its peak memory and its time
// (issue #14: resources bounded before work). For each format, the input is grown from a shipped
// file to just under the reader's size cap (files.h, formats.h, scenario.h) in the way a real
// file grows — more schedule stages, a wider network, a longer reference schedule — written with
// the format's own writer, and loaded in a forked child: the child resets its peak RSS
// (/proc/self/clear_refs), loads, and reports the growth of VmHWM over its RSS before the load
// and the wall time. Prints a Markdown table (docs/rejected-inputs.md, "Resource limits").
//
//   hion-reader-limits REPO_DIR WORK_DIR        (--help: what it does, exit statuses)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "hion/baselines/pinc.h"
#include "hion/cli/cli.h"
#include "hion/experiments/scenario.h"
#include "hion/model/formats.h"
#include "hion/model/json_text.h"
#include "hion/train/checkpoint.h"
#include "hion/train/trainer.h"

namespace {

using Json = nlohmann::json;

[[noreturn]] void Die(const std::string& what) {
  std::fprintf(stderr, "hion-reader-limits: %s\n", what.c_str());
  std::exit(1);
}

long StatusKb(const char* field) {  // a "VmRSS:   123 kB" line of /proc/self/status
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string key = std::string(field) + ":";
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) return std::atol(line.c_str() + key.size());
  return -1;
}

struct Measurement {
  double seconds = 0.0;
  long peak_kb = 0;  ///< VmHWM during the load minus VmRSS before it
  bool ok = false;
};

/// Runs `load` in a child; its time and peak memory.
Measurement Measure(const std::function<bool()>& load) {
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) Die("pipe failed");
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(pipe_fds[0]);
    { std::ofstream("/proc/self/clear_refs") << "5"; }  // resets VmHWM to the current RSS
    const long before = StatusKb("VmRSS");
    const auto start = std::chrono::steady_clock::now();
    Measurement m;
    m.ok = load();
    m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    m.peak_kb = StatusKb("VmHWM") - before;
    if (::write(pipe_fds[1], &m, sizeof m) != sizeof m) ::_exit(2);
    ::_exit(0);
  }
  ::close(pipe_fds[1]);
  Measurement m;
  if (::read(pipe_fds[0], &m, sizeof m) != sizeof m) m.ok = false;
  ::close(pipe_fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return m;
}

std::string Bytes(double b) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, b >= 1 << 20 ? "%.1f MiB" : "%.0f KiB",
                b >= 1 << 20 ? b / (1 << 20) : b / 1024);
  return buffer;
}

long FileSize(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  return static_cast<long>(in.tellg());
}

void Row(const char* format, const char* reader, const std::string& path, std::size_t cap,
         const std::string& grown, const std::function<bool()>& load) {
  const Measurement m = Measure(load);
  if (!m.ok) Die(std::string(format) + ": the grown file was not accepted: " + path + " (load it with its tool for the message)");
  std::printf("| %s | `%s` | %s | %s (%s) | %s | %.2f s | %.1f× |\n", format, reader,
              Bytes(double(cap)).c_str(), Bytes(double(FileSize(path))).c_str(), grown.c_str(),
              Bytes(m.peak_kb * 1024.0).c_str(), m.seconds,
              m.peak_kb * 1024.0 / double(FileSize(path)));
  std::fflush(stdout);
}

std::string Text(const Json& j) {
  std::string text, error;
  if (!hion::model::FormatJson(j, &text, &error)) Die(error);
  return text;
}

void Write(const std::string& path, const std::string& text) {
  std::string error;  // through the tools' writer: no link planted in OUTDIR is followed
  if (!hion::model::WriteFileAtomically(path, text, &error)) Die(error);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace hion;
  std::string repo, work;
  cli::ToolInfo info("hion-reader-limits",
      "The largest input each Hion reader accepts, its peak memory and its time.", R"(
For each format, grows a shipped file (REPO_DIR's weights/, examples/) to just under the reader's
size cap the way a real file grows (more schedule stages, a wider network, a longer reference
schedule), writes it to WORK_DIR with the format's own writer and loads it in a forked child that
reports its peak memory (VmHWM) and time. Prints the Markdown table of docs/rejected-inputs.md,
"Resource limits".)");
  info.examples = {"hion-reader-limits . /tmp/limits"};
  info.success = "the table was printed";
  info.failure = "a shipped file could not be read, a grown one not written, or a load failed";
  cli::Tool tool(info);
  tool.Add(cli::Positional("REPO_DIR", "Hion's source tree (its weights/ and examples/)", &repo)
               .Required("no REPO_DIR given"));
  tool.Add(cli::Positional("WORK_DIR", "an existing directory for the grown files", &work)
               .Required("no WORK_DIR given"));
  int status = 0;
  if (!tool.ParseOrExit(argc, argv, &status)) return status;
  std::string error;
  std::printf("| format | reader | cap | largest accepted (grown as) | peak memory | time | peak / size |\n");
  std::printf("|---|---|---|---|---|---|---|\n");

  // Training config: schedule stages appended until the next would pass the cap.
  model::TrainingConfig config;
  if (!model::LoadTrainingConfig(repo + "/weights/vdp-compare.config.json", &config, &error)) Die(error);
  {
    model::TrainingConfig big = config;
    const model::StageSpec stage = big.schedule.front();
    while (Text(model::TrainingConfigToJson(big)).size() + 200 < model::kMaxConfigBytes)
      big.schedule.push_back(stage);
    const std::string path = work + "/config.json";
    Write(path, Text(model::TrainingConfigToJson(big)));
    Row("training config", "LoadTrainingConfig", path, model::kMaxConfigBytes,
        std::to_string(big.schedule.size()) + " stages", [&] {
          model::TrainingConfig c;
          return model::LoadTrainingConfig(path, &c, &error);
        });
  }

  // Weights and checkpoint: the state network widened until its file would pass the cap.
  model::WeightsFile weights;
  if (!model::LoadWeightsFile(repo + "/weights/vdp-compare.json", &weights, &error)) Die(error);
  {
    model::WeightsFile big = weights;
    std::vector<double> params;
    int width = big.state_network.width;
    auto grow = [&](int w) {
      model::TrainingConfig c = big.provenance.config;
      c.state_network.width = w;
      if (!train::InitialParams(c, &params, &error)) Die(error);
      return static_cast<double>(params.size()) * model::kWeightsBytesPerParam;
    };
    while (grow(width * 2) < 0.9 * double(model::kMaxWeightsBytes)) width *= 2;
    while (grow(width + 16) < 0.95 * double(model::kMaxWeightsBytes)) width += 16;
    grow(width);
    big.state_network.width = width;
    big.provenance.config.state_network.width = width;
    const std::size_t costate = big.costate_params.size();
    big.state_params.assign(params.begin(), params.end() - static_cast<long>(costate));
    big.costate_params.assign(params.end() - static_cast<long>(costate), params.end());
    const std::string path = work + "/weights.json";
    if (!model::SaveWeightsFile(path, big, &error)) Die(error);
    const std::string grown = "state network width " + std::to_string(width) + ", " +
                              std::to_string(params.size()) + " parameters";
    Row("weights", "LoadWeightsFile", path, model::kMaxWeightsBytes, grown, [&] {
      model::WeightsFile w;
      return model::LoadWeightsFile(path, &w, &error);
    });
    train::Checkpoint checkpoint{big.provenance.config, "", {}};
    checkpoint.state.params = params;
    const std::string checkpoint_path = work + "/checkpoint.json";
    if (!train::SaveCheckpoint(checkpoint_path, checkpoint, &error)) Die(error);
    Row("checkpoint", "LoadCheckpoint", checkpoint_path, model::kMaxWeightsBytes, grown, [&] {
      train::Checkpoint c;
      return train::LoadCheckpoint(checkpoint_path, &c, &error);
    });
  }

  // Scenario: the comparison scenario's reference schedule lengthened (one step a millisecond).
  {
    std::string text;
    if (!model::ReadFile(repo + "/examples/experiments/scenarios/fig11-comparison.json", &text, &error))
      Die(error);
    Json j;
    if (!model::ParseJsonText(text, &j, &error)) Die(error);
    j["runs"] = Json::array({j["runs"][1]});
    auto with_steps = [&](std::size_t n) {
      Json steps = Json::array();
      for (std::size_t k = 0; k < n; ++k)  // k / 1000: times that print short and exact
        steps.push_back(Json::array({double(k) / 1000.0, k % 2 ? -0.5 : 0.5}));
      j["references"] = steps;
      j["duration"] = double(n) / 1000.0;
      return Text(j).size();
    };
    std::size_t fits = 1, passes = 1;  // the most steps whose file is within the cap
    while (with_steps(passes) <= experiments::kMaxScenarioBytes) fits = passes, passes *= 2;
    while (passes - fits > 1) {
      const std::size_t middle = fits + (passes - fits) / 2;
      (with_steps(middle) <= experiments::kMaxScenarioBytes ? fits : passes) = middle;
    }
    const std::size_t n = fits;
    with_steps(n);
    const std::string path = work + "/scenario.json";
    Write(path, Text(j));
    Row("scenario", "LoadScenario", path, experiments::kMaxScenarioBytes,
        std::to_string(n) + " reference steps", [&] {
          experiments::Scenario s;
          return experiments::LoadScenario(path, &s, &error);
        });
  }

  // PINC config and weights, grown the same ways.
  baselines::PincTrainingConfig pinc;
  if (!baselines::LoadPincTrainingConfig(repo + "/weights/pinc-vdp.config.json", &pinc, &error))
    Die(error);
  {
    baselines::PincTrainingConfig big = pinc;
    const model::StageSpec stage = big.schedule.front();
    std::string text;
    for (;;) {
      big.schedule.push_back(stage);
      if (!baselines::PincTrainingConfigToText(big, &text, &error)) Die(error);
      if (text.size() + 200 > model::kMaxConfigBytes) break;
    }
    big.schedule.pop_back();
    if (!baselines::PincTrainingConfigToText(big, &text, &error)) Die(error);
    const std::string path = work + "/pinc-config.json";
    Write(path, text);
    Row("PINC config", "LoadPincTrainingConfig", path, model::kMaxConfigBytes,
        std::to_string(big.schedule.size()) + " stages", [&] {
          baselines::PincTrainingConfig c;
          return baselines::LoadPincTrainingConfig(path, &c, &error);
        });
  }
  {
    baselines::PincWeightsFile w;
    if (!baselines::LoadPincWeightsFile(repo + "/weights/pinc-vdp.json", &w, &error)) Die(error);
    baselines::PincTrainingConfig c = w.provenance.config;
    std::vector<double> params;
    int width = c.network.width;
    auto grow = [&](int next) {
      c.network.width = next;
      if (!baselines::InitialPincParams(c, &params, &error)) Die(error);
      return static_cast<double>(params.size()) * model::kWeightsBytesPerParam;
    };
    while (grow(width * 2) < 0.9 * double(model::kMaxWeightsBytes)) width *= 2;
    while (grow(width + 16) < 0.95 * double(model::kMaxWeightsBytes)) width += 16;
    grow(width);
    w.provenance.config = c;
    w.model.network = c.network;
    w.model.params = params;
    const std::string path = work + "/pinc-weights.json";
    if (!baselines::SavePincWeightsFile(path, w, &error)) Die(error);
    Row("PINC weights", "LoadPincWeightsFile", path, model::kMaxWeightsBytes,
        "width " + std::to_string(width) + ", " + std::to_string(params.size()) + " parameters",
        [&] {
          baselines::PincWeightsFile loaded;
          return baselines::LoadPincWeightsFile(path, &loaded, &error);
        });
  }
  return 0;
}
