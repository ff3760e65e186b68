// Hion model — reading and writing training configs and weights files (docs/formats.md).
//
// The readers are strict. They accept exactly one format string and version, reject unknown
// fields (a typo must not silently fall back to a default), check every size against the
// named system, and stop at the first problem with a message that names the field by its JSON
// path:
//
//   problem.cost.state_weight: expected 2 numbers (one per state of van_der_pol); found 3
//
// The reader is the one all Hion formats share (hion/model/json_reader.h); text goes through
// hion/model/json_text.h and files through hion/model/files.h, included here for callers.
//
// The writers emit every field, including defaults, so a file never depends on the defaults of
// the build that reads it. Output is deterministic (same data, same bytes), and every double
// reads back bit for bit.
//
// Host only. The functions that return bool never throw: nlohmann's exceptions (and even
// std::bad_alloc) become messages in `error`, which may be null. A failed Parse/Load leaves
// `*out` unchanged. The ...ToJson functions only build a document and throw nothing but
// std::bad_alloc. ReadCostBlock(), for other formats' readers, throws InvalidDocument.
#ifndef HION_MODEL_FORMATS_H_
#define HION_MODEL_FORMATS_H_

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hion/model/files.h"        // ReadFile, WriteFileAtomically, CheckOutputPath, SamePath
#include "hion/model/json_reader.h"  // InvalidDocument (ReadCostBlock)
#include "hion/model/json_text.h"    // ParseJsonText, FormatJson
#include "hion/model/spec.h"

namespace hion::model {

/// Value of the top-level "format" field of a training config.
inline constexpr const char* kConfigFormat = "hion-config";
/// Value of the top-level "format" field of a weights file.
inline constexpr const char* kWeightsFormat = "hion-weights";

/// The largest file each reader takes (ReadFile's cap): a config is a page of text (the shipped
/// ones are 1–2 KB; 1 MiB holds thousands of schedule stages); a weights file or checkpoint holds
/// ~25 bytes per parameter (60 KB shipped), so 64 MiB holds ~2.5 million parameters, and
/// hion-train refuses an architecture whose weights would not fit.
inline constexpr std::size_t kMaxConfigBytes = std::size_t{1} << 20;
inline constexpr std::size_t kMaxWeightsBytes = kMaxInputBytes;
/// Bytes a parameter takes in a weights file: "-0.12345678901234567, " at most.
inline constexpr double kWeightsBytesPerParam = 24.0;

/// Bounds the readers enforce on network architectures (inclusive).
inline constexpr int kMinWidth = 2;
inline constexpr int kMaxWidth = 4096;
inline constexpr int kMinDepth = 1;
inline constexpr int kMaxDepth = 64;
inline constexpr int kMinBlocks = 0;
inline constexpr int kMaxBlocks = 64;
/// At most this many parameters per generator network (800 MB of doubles). Also keeps every
/// count well inside `int`, which Mlp::num_params() returns.
inline constexpr std::int64_t kMaxNetworkParams = 100'000'000;

/// Sanity bounds on the training schedule and the run (inclusive upper bounds; all start at 1).
inline constexpr int kMaxRounds = 1'000'000;
inline constexpr int kMaxIterations = 100'000'000;
inline constexpr int kMaxPoints = 10'000'000;
inline constexpr int kMaxThreads = 1024;

/// Fails, naming `networks` (e.g. "state_network, costate_network"), when `params` weights
/// would make a weights file larger than every reader takes (kMaxWeightsBytes): checked before
/// training, so that what is trained can be read.
bool CheckWeightsFileSize(double params, const std::string& networks, std::string* error);

/// Reads a stage's "solver" value at `path` (both trainers' schedules); throws InvalidDocument
/// naming the known solvers.
StageSpec::Solver ReadSolver(const nlohmann::json& value, const std::string& path);

/// Throws InvalidDocument at `path` when a schedule's iterations in all (rounds × iterations,
/// summed over the stages) exceed what the int iteration counter of checkpoints and of the
/// weights' provenance holds. For the schedules of both trainers.
void CheckScheduleLength(const std::vector<StageSpec>& schedule, const std::string& path);

/// Bounds on a horizon t_f in seconds, wherever one is read (problem.horizon of configs and
/// weights, a scenario's controller.horizon, PINC's 5 windows). From a millisecond (the
/// firmware's control tick: a shorter plan would expire before the next command) to 10^4 s;
/// outside them the receding loop re-plans from a prediction once per horizon elapsed between
/// observation and command (millions of times per call at 1e-300 s), and the network's time
/// input t̂ ∈ [0, t_f] loses its resolution in the floats firmware stamps time with.
inline constexpr double kMinHorizon = 1e-3;
inline constexpr double kMaxHorizon = 1e4;

/// A horizon in [kMinHorizon, kMaxHorizon] seconds at `path` (throws InvalidDocument).
double ReadHorizon(const nlohmann::json& j, const std::string& path);

/// Validates a "hion-config" document and stores it in `*out`, with the documented defaults
/// for absent optional fields (docs/formats.md). Duplicate keys cannot be seen in a parsed
/// document; LoadTrainingConfig() rejects them.
bool ParseTrainingConfig(const nlohmann::json& j, TrainingConfig* out, std::string* error);

/// Reads the "cost" block of a problem of `system` found at `path` of another document (a
/// scenario's), with the rules and messages of a config's problem.cost. For readers built on
/// hion/model/json_reader.h: throws InvalidDocument (naming the field under `path`).
CostSpec ReadCostBlock(const nlohmann::json& j, const std::string& path, const std::string& system);

/// Reads a "control_bounds" block ({"min": [..], "max": [..]}, null for an unbounded side) of a
/// problem of `system` found at `path` of another document, with the rules and messages of a
/// config's problem.control_bounds: `*min` and `*max` get one value per control, ±infinity where
/// unbounded. Throws InvalidDocument.
void ReadControlBoundsBlock(const nlohmann::json& j, const std::string& path, const std::string& system,
                            std::vector<double>* min, std::vector<double>* max);

/// Reads and validates a config file; messages start with `path`.
bool LoadTrainingConfig(const std::string& path, TrainingConfig* out, std::string* error);

/// The config as a "hion-config" document, every field written out. The inverse of
/// ParseTrainingConfig() for any config that parser accepts.
nlohmann::json TrainingConfigToJson(const TrainingConfig& config);

/// Validates a "hion-weights" document: besides the config's checks, both "params" arrays must
/// have exactly the length the architecture gives for the problem's system, and
/// provenance.config must describe the same problem and architectures as the file.
bool ParseWeightsFile(const nlohmann::json& j, WeightsFile* out, std::string* error);

/// Reads and validates a weights file; messages start with `path`.
bool LoadWeightsFile(const std::string& path, WeightsFile* out, std::string* error);

/// The weights as a "hion-weights" document. The inverse of ParseWeightsFile().
nlohmann::json WeightsFileToJson(const WeightsFile& weights);

/// Validates `config` as ParseTrainingConfig() would (an invalid config is never written), then
/// writes it atomically.
bool SaveTrainingConfig(const std::string& path, const TrainingConfig& config, std::string* error);

/// Validates `weights` as ParseWeightsFile() would (NaN parameters, wrong counts, ... are never
/// written), then writes it atomically.
bool SaveWeightsFile(const std::string& path, const WeightsFile& weights, std::string* error);

/// Parameter count of the state generator (Mlp with 1 + n + R inputs, p outputs) of `problem`'s
/// system under `network`, from the runtime's own Mlp. -1 if the system is unknown, R > n, a
/// size is outside the bounds above or the count exceeds kMaxNetworkParams.
int StateGeneratorParams(const ProblemSpec& problem, const NetworkSpec& network);

/// Parameter count of the co-state generator (1 + n + R + n + p + m inputs, n outputs); -1 as
/// for StateGeneratorParams().
int CostateGeneratorParams(const ProblemSpec& problem, const NetworkSpec& network);

}  // namespace hion::model

#endif  // HION_MODEL_FORMATS_H_
