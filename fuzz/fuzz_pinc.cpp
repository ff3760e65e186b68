// Fuzz target: the PINC readers (baselines/src/pinc_io.cpp; docs/formats.md, "PINC"): the same
// text as a training config (ParsePincTrainingConfig, what LoadPincTrainingConfig does after
// reading the file) and as a weights file (LoadPincWeightsFile, on a scratch file: the format
// has no reader from text).
//
// Invariants besides "no crash, no sanitizer report" (fuzz_common.h): the JSON layer round-trips
// any document; text that is not JSON is rejected by both readers; a rejected file has a message
// naming a field and leaves the output as it was; an accepted config has a known system with all
// of its constants and finite values, a window in [kPincMinWindow, kPincMaxWindow], one finite
// interval lo < hi per state and per control, the network bounds of the T-mano formats, a
// non-empty schedule in bounds whose iterations fit an int, a seed below 2^63 and threads in
// [1, kMaxThreads]; an accepted weights file has such a header, exactly the runtime network's
// parameter count (PincNetwork), finite parameters, a provenance config equal to its header and
// accepted on its own by the config reader with the same result, and held-out vectors of one
// number per state. For both: every field the text gave is in the re-written document with the
// same value, and write -> read gives the same value bit for bit and the same bytes again.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_common.h"
#include "hion/baselines/pinc.h"

namespace {

using namespace hion;
using baselines::PincInterval;
using baselines::PincModel;
using baselines::PincTrainingConfig;
using baselines::PincWeightsFile;
using fuzz::Json;
using fuzz::SameBits;

// ---- exact equality ----------------------------------------------------------------------------

bool Same(const std::vector<PincInterval>& a, const std::vector<PincInterval>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!SameBits(a[i].lo, b[i].lo) || !SameBits(a[i].hi, b[i].hi)) return false;
  return true;
}

bool Same(const std::map<std::string, double>& a, const std::map<std::string, double>& b) {
  if (a.size() != b.size()) return false;
  for (auto i = a.begin(), j = b.begin(); i != a.end(); ++i, ++j)
    if (i->first != j->first || !SameBits(i->second, j->second)) return false;
  return true;
}

bool SameHeader(const std::string& system_a, const std::map<std::string, double>& constants_a,
                double window_a, const baselines::PincDomain& domain_a,
                const model::NetworkSpec& network_a, const std::string& system_b,
                const std::map<std::string, double>& constants_b, double window_b,
                const baselines::PincDomain& domain_b, const model::NetworkSpec& network_b) {
  return system_a == system_b && Same(constants_a, constants_b) && SameBits(window_a, window_b) &&
         Same(domain_a.state, domain_b.state) && Same(domain_a.control, domain_b.control) &&
         fuzz::Same(network_a, network_b);
}

bool Same(const PincTrainingConfig& a, const PincTrainingConfig& b) {
  if (!fuzz::SameSchedule(a.schedule, b.schedule)) return false;
  return SameHeader(a.system, a.constants, a.window, a.domain, a.network, b.system, b.constants,
                    b.window, b.domain, b.network) &&
         a.seed == b.seed && a.threads == b.threads;
}

bool Same(const PincWeightsFile& a, const PincWeightsFile& b) {
  const PincModel &m = a.model, &n = b.model;
  const baselines::PincProvenance &p = a.provenance, &q = b.provenance;
  const baselines::PincAccuracy &h = p.held_out, &k = q.held_out;
  return SameHeader(m.system, m.constants, m.window, m.domain, m.network, n.system, n.constants,
                    n.window, n.domain, n.network) &&
         fuzz::Same(m.params, n.params) && Same(p.config, q.config) &&
         p.iterations == q.iterations && SameBits(p.residual_rms, q.residual_rms) &&
         h.samples == k.samples && h.seed == k.seed && h.windows == k.windows &&
         fuzz::Same(h.window_rms, k.window_rms) && fuzz::Same(h.window_max, k.window_max) &&
         fuzz::Same(h.rollout_rms, k.rollout_rms) && fuzz::Same(h.rollout_max, k.rollout_max);
}

PincTrainingConfig SentinelConfig() {
  PincTrainingConfig c;
  c.system = "(sentinel)";
  c.seed = 0x5eed;
  c.schedule.assign(2, model::StageSpec{});
  c.domain.state.assign(3, PincInterval{-0.0, 5e-324});
  return c;
}

PincWeightsFile SentinelWeights() {
  PincWeightsFile w;
  w.model.system = "(sentinel)";
  w.model.params = {1.0, -0.0};
  w.provenance.config = SentinelConfig();
  w.provenance.iterations = 7;
  w.provenance.held_out.window_rms = {3.0};
  return w;
}

// ---- what an accepted file promises -------------------------------------------------------------

/// The header both formats share, for a system with n states and m controls (its sizes).
void CheckHeader(const std::string& system, const std::map<std::string, double>& constants,
                 double window, const baselines::PincDomain& domain,
                 const model::NetworkSpec& network, int* n_out, int* m_out) {
  int n = -1, m = -1;
  std::map<std::string, double> defaults;
  const bool known = model::DispatchSystem(system, [&](auto s) {
    n = decltype(s)::kStates;
    m = decltype(s)::kControls;
    defaults = model::DefaultConstants(s);
  });
  HION_FUZZ_CHECK(known, "accepted an unknown system \"" + system + "\"");
  // All of the system's constants, after defaults: the writer writes them in full.
  HION_FUZZ_CHECK(constants.size() == defaults.size(), "constants: not the system's set");
  for (const auto& [name, value] : constants) {
    HION_FUZZ_CHECK(defaults.count(name) == 1, "constants: unknown " + name);
    HION_FUZZ_CHECK(fuzz::Finite(value), "constants." + name + ": not finite");
  }
  HION_FUZZ_CHECK(window >= baselines::kPincMinWindow && window <= baselines::kPincMaxWindow,
                  "window " + std::to_string(window));
  HION_FUZZ_CHECK(domain.state.size() == static_cast<std::size_t>(n), "domain.state: size");
  HION_FUZZ_CHECK(domain.control.size() == static_cast<std::size_t>(m), "domain.control: size");
  for (const auto* v : {&domain.state, &domain.control})
    for (const PincInterval& r : *v)
      HION_FUZZ_CHECK(
          fuzz::Finite(r.lo) && fuzz::Finite(r.hi) && r.lo < r.hi && fuzz::Finite(r.hi - r.lo),
          "domain: interval [" + std::to_string(r.lo) + ", " + std::to_string(r.hi) + "]");
  HION_FUZZ_CHECK(network.width >= model::kMinWidth && network.width <= model::kMaxWidth &&
                      network.depth >= model::kMinDepth && network.depth <= model::kMaxDepth &&
                      network.blocks >= model::kMinBlocks && network.blocks <= model::kMaxBlocks,
                  "network out of bounds");
  *n_out = n;
  *m_out = m;
}

void CheckConfig(const PincTrainingConfig& c) {
  int n, m;
  CheckHeader(c.system, c.constants, c.window, c.domain, c.network, &n, &m);
  HION_FUZZ_CHECK(!c.schedule.empty(), "empty schedule");
  long long total = 0;
  for (const model::StageSpec& s : c.schedule) {
    HION_FUZZ_CHECK(s.rounds >= 1 && s.rounds <= model::kMaxRounds, "rounds");
    HION_FUZZ_CHECK(s.iterations >= 1 && s.iterations <= model::kMaxIterations, "iterations");
    HION_FUZZ_CHECK(s.points >= 1 && s.points <= model::kMaxPoints, "points");
    total += static_cast<long long>(s.rounds) * s.iterations;
  }
  // The provenance counts the iterations of all stages in an int.
  HION_FUZZ_CHECK(total <= std::numeric_limits<int>::max(),
                  "the schedule's iterations overflow an int");
  HION_FUZZ_CHECK(c.seed <= static_cast<std::uint64_t>(std::numeric_limits<long long>::max()),
                  "seed");
  HION_FUZZ_CHECK(c.threads >= 1 && c.threads <= model::kMaxThreads, "threads");
}

void CheckWeightsFile(const PincWeightsFile& w) {
  const PincModel& model = w.model;
  int n, m;
  CheckHeader(model.system, model.constants, model.window, model.domain, model.network, &n, &m);
  // The parameter count of the network the controller builds (runtime/include/hion/mlp.h).
  int expected = -1;
  model::DispatchSystem(model.system, [&](auto s) {
    using System = decltype(s);
    expected = baselines::PincNetwork<System::kStates, System::kControls>(model).num_params();
  });
  HION_FUZZ_CHECK(model.params.size() == static_cast<std::size_t>(expected),
                  "params: " + std::to_string(model.params.size()) + " numbers for a network of " +
                      std::to_string(expected));
  for (const double p : model.params) HION_FUZZ_CHECK(fuzz::Finite(p), "params: not finite");
  const PincTrainingConfig& c = w.provenance.config;
  CheckConfig(c);
  HION_FUZZ_CHECK(
      c.system == model.system && c.window == model.window && fuzz::Same(c.network, model.network),
      "provenance.config records another model");
  for (const auto& [name, value] : c.constants)
    HION_FUZZ_CHECK(model.constants.at(name) == value, "provenance.config.constants." + name);
  for (std::size_t i = 0; i < c.domain.state.size(); ++i)
    HION_FUZZ_CHECK(c.domain.state[i].lo == model.domain.state[i].lo &&
                        c.domain.state[i].hi == model.domain.state[i].hi,
                    "provenance.config.domain.state");
  for (std::size_t i = 0; i < c.domain.control.size(); ++i)
    HION_FUZZ_CHECK(c.domain.control[i].lo == model.domain.control[i].lo &&
                        c.domain.control[i].hi == model.domain.control[i].hi,
                    "provenance.config.domain.control");
  HION_FUZZ_CHECK(w.provenance.iterations >= 0, "provenance.iterations < 0");
  HION_FUZZ_CHECK(fuzz::Finite(w.provenance.residual_rms), "provenance.residual_rms");
  const baselines::PincAccuracy& a = w.provenance.held_out;
  HION_FUZZ_CHECK(a.samples >= 0 && a.samples <= model::kMaxPoints, "held_out.samples");
  HION_FUZZ_CHECK(a.windows >= 1 && a.windows <= 1000, "held_out.windows");
  for (const auto* v : {&a.window_rms, &a.window_max, &a.rollout_rms, &a.rollout_max}) {
    HION_FUZZ_CHECK(v->size() == static_cast<std::size_t>(n), "held_out: not one per state");
    for (const double x : *v) HION_FUZZ_CHECK(fuzz::Finite(x), "held_out: not finite");
  }
}

// ---- the readers --------------------------------------------------------------------------------

/// The message of a rejection, which must name a field unless the text was not JSON.
void CheckMessage(const std::string& error, bool json) {
  HION_FUZZ_CHECK(!error.empty(), "rejected without a message");
  if (json) {
    const std::size_t colon = error.find(": ");
    HION_FUZZ_CHECK(colon != std::string::npos && colon > 0, "message names no field: " + error);
  }
}

/// The scratch file LoadPincWeightsFile reads: a temporary file unlinked as soon as it is made and
/// reached through /proc/self/fd, so that nothing is left behind when the fuzzer stops at a crash
/// or a timeout (libFuzzer then exits without running atexit handlers). Its descriptor stays open.
struct ScratchFile {
  int fd = -1;
  std::string path;

  static const ScratchFile& Get() {
    static const ScratchFile file = [] {
      const char* dir = std::getenv("TMPDIR");
      std::string name =
          std::string(dir != nullptr && *dir != '\0' ? dir : "/tmp") + "/hion-fuzz-pinc-XXXXXX";
      ScratchFile f;
      f.fd = mkstemp(name.data());
      if (f.fd < 0 || unlink(name.c_str()) != 0) {
        std::perror("fuzz_pinc: scratch file");
        std::abort();
      }
      f.path = "/proc/self/fd/" + std::to_string(f.fd);
      return f;
    }();
    return file;
  }
};

bool LoadWeightsText(const std::string& text, PincWeightsFile* w, std::string* error) {
  const ScratchFile& file = ScratchFile::Get();
  HION_FUZZ_CHECK(ftruncate(file.fd, 0) == 0, "cannot truncate the scratch file");
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = pwrite(file.fd, text.data() + done, text.size() - done, done);
    HION_FUZZ_CHECK(n > 0, "cannot write the scratch file");
    done += static_cast<std::size_t>(n);
  }
  const std::string& path = file.path;
  const bool ok = baselines::LoadPincWeightsFile(path, w, error);
  if (!ok) {  // "PATH: why", the path being the file's
    HION_FUZZ_CHECK(error->compare(0, path.size() + 2, path + ": ") == 0,
                    "a message without the file's path: " + *error);
    error->erase(0, path.size() + 2);
  }
  return ok;
}

/// What the writer made of `value` keeps every field `document` gave, and reads back the same.
template <class T, class ToText, class Parse>
void CheckWriteRead(const Json& document, const T& value, ToText to_text, Parse parse) {
  std::string text, error;
  HION_FUZZ_CHECK(to_text(value, &text, &error), "an accepted file does not write: " + error);
  Json written;
  HION_FUZZ_CHECK(model::ParseJsonText(text, &written, &error), "written text: " + error);
  const std::string lost =
      fuzz::Uncovered(written, document, "", [](const std::string&, const Json&) { return false; });
  HION_FUZZ_CHECK(lost.empty(), "the writer does not say what the file said: " + lost);
  T back;
  HION_FUZZ_CHECK(parse(text, &back, &error),
                  "the written text is rejected: " + error + "\n" + text);
  HION_FUZZ_CHECK(Same(value, back), "write -> read changes the value:\n" + text);
  std::string again;
  HION_FUZZ_CHECK(to_text(back, &again, &error), error);
  HION_FUZZ_CHECK(again == text, "write -> read -> write changes the bytes");
}

}  // namespace

extern "C" int HION_FUZZ_ENTRY(const std::uint8_t* data, std::size_t size) {
  const std::string text = fuzz::Text(data, size);
  Json document;
  const bool json = fuzz::CheckJsonText(text, &document);

  // As a training config.
  const PincTrainingConfig config_sentinel = SentinelConfig();
  PincTrainingConfig config = config_sentinel;
  std::string error;
  if (baselines::ParsePincTrainingConfig(text, &config, &error)) {
    HION_FUZZ_CHECK(json, "a config that is not JSON was accepted");
    CheckConfig(config);
    CheckWriteRead(document, config, baselines::PincTrainingConfigToText,
                   baselines::ParsePincTrainingConfig);
  } else {
    CheckMessage(error, json);
    HION_FUZZ_CHECK(Same(config, config_sentinel), "a rejected config changed the output");
  }

  // As a weights file.
  const PincWeightsFile weights_sentinel = SentinelWeights();
  PincWeightsFile weights = weights_sentinel;
  if (!LoadWeightsText(text, &weights, &error)) {
    CheckMessage(error, json);
    HION_FUZZ_CHECK(Same(weights, weights_sentinel), "a rejected weights file changed the output");
    return 0;
  }
  HION_FUZZ_CHECK(json, "a weights file that is not JSON was accepted");
  CheckWeightsFile(weights);
  CheckWriteRead(document, weights, baselines::PincWeightsFileToText, LoadWeightsText);
  // The provenance's config, given the config format, is a config of its own: the same one.
  Json config_document = document["provenance"]["config"];
  config_document["format"] = baselines::kPincConfigFormat;
  config_document["version"] = baselines::kPincFormatVersion;
  std::string config_text;
  HION_FUZZ_CHECK(model::FormatJson(config_document, &config_text, &error), error);
  PincTrainingConfig provenance;
  HION_FUZZ_CHECK(baselines::ParsePincTrainingConfig(config_text, &provenance, &error),
                  "provenance.config is not a config: " + error);
  HION_FUZZ_CHECK(Same(provenance, weights.provenance.config),
                  "provenance.config reads differently on its own");
  return 0;
}
