// Hion model — reading and writing training configs and weights files (docs/formats.md).
//
// The readers are strict. They accept exactly one format string and version, reject unknown
// fields (a typo must not silently fall back to a default), check every size against the
// named system, and stop at the first problem with a message that names the field by its JSON
// path:
//
//   problem.cost.state_weight: expected 2 numbers (one per state of van_der_pol); found 3
//
// The writers emit every field, including defaults, so a file never depends on the defaults of
// the build that reads it. Output is deterministic (same data, same bytes), and every double
// reads back bit for bit.
//
// Host only. The functions that return bool never throw: nlohmann's exceptions (and even
// std::bad_alloc) become messages in `error`, which may be null. A failed Parse/Load leaves
// `*out` unchanged. The ...ToJson functions only build a document and throw nothing but
// std::bad_alloc.
#ifndef HION_MODEL_FORMATS_H_
#define HION_MODEL_FORMATS_H_

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "hion/model/spec.h"

namespace hion::model {

/// Value of the top-level "format" field of a training config.
inline constexpr const char* kConfigFormat = "hion-config";
/// Value of the top-level "format" field of a weights file.
inline constexpr const char* kWeightsFormat = "hion-weights";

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

/// Parses JSON text strictly: rejects duplicate keys (nlohmann would silently keep the last),
/// nesting deeper than 64 levels, trailing content and numbers that overflow a double. The
/// message names the byte position and the field being read, e.g.
///   problem.cost: not valid JSON at byte 412: ... unexpected end of input; expected '}'
bool ParseJsonText(const std::string& text, nlohmann::json* out, std::string* error);

/// Formats `j` as a file, deterministically: two-space indentation; in objects "format" and
/// "version" first, then the other keys sorted; arrays of scalars packed into lines of at most
/// 100 columns; a final newline. Doubles are written as nlohmann writes them (Grisu2: at most
/// 17 significant digits, usually the shortest), which reads back to the same bits. Fails
/// (instead of throwing) on strings that are not valid UTF-8.
bool FormatJson(const nlohmann::json& j, std::string* text, std::string* error);

/// Validates a "hion-config" document and stores it in `*out`, with the documented defaults
/// for absent optional fields (docs/formats.md). Duplicate keys cannot be seen in a parsed
/// document; LoadTrainingConfig() rejects them.
bool ParseTrainingConfig(const nlohmann::json& j, TrainingConfig* out, std::string* error);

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

/// Replaces the file at `path` by `contents` so that readers see either the old file or the
/// whole new one: writes a temporary file in the same directory, fsyncs it and renames it over
/// `path` (then fsyncs the directory, best effort). On failure nothing is created at `path`, an
/// existing file there is untouched and the temporary file is removed. The new file gets mode
/// 0666 minus the umask; a symbolic link at `path` is replaced, not followed. Refuses a `path`
/// that is a directory, device, FIFO or socket. The temporary file is ".NAME.tmp-PID-N"; one left
/// by a killed writer is removed by the next successful write of the same file.
bool WriteFileAtomically(const std::string& path, const std::string& contents, std::string* error);

/// Whether WriteFileAtomically(path, ...) can work, asked before a long computation: the path
/// names a file (not a directory, device, FIFO or socket) and a temporary file can be created
/// next to it (created and removed at once). Messages as WriteFileAtomically() gives them.
bool CheckOutputPath(const std::string& path, std::string* error);

/// Whether `a` and `b` name the same file: the same inode when both exist, else the same
/// path after resolving "." , ".." and symbolic links of the existing part.
bool SamePath(const std::string& a, const std::string& b);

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
