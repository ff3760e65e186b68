// Hion — the command line every tool shares (hion::cli): flags declared once, parsed strictly,
// --help and --version generated from the declarations, one format for errors.
//
//   hion::cli::Tool tool({"hion-codegen", "a weights file to one controller header"});
//   std::string weights, out;
//   tool.Add(hion::cli::Positional("WEIGHTS.json", "the weights file", &weights).Required("no weights file given"));
//   tool.Add(hion::cli::Value("--output", "HEADER", "the header to write", &out).Alias("-o"));
//   int status = 0;
//   if (!tool.ParseOrExit(argc, argv, &status)) return status;  // --help, --version, usage error
//
// Exit statuses, the same in every tool: 0 done (also --help, --version), 1 the work failed
// (a bad input file, an output that cannot be written), 2 a usage error (unknown flag, missing
// or bad value, a flag given twice, a missing argument). A tool that needs arguments, run with
// none, prints its usage error and the synopsis to stderr and exits 2.
//
// Pure C++17 standard library: no dependency on the trainer or a JSON library, so the format
// versions a tool reads and writes are passed in (ToolInfo::reads, ToolInfo::writes).
#pragma once

#include <functional>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

namespace hion::cli {

/// The project version (CMake's PROJECT_VERSION), e.g. "0.1.0".
const char* ProjectVersion();

/// What a declared argument is.
enum class Kind {
  kSwitch,      ///< a flag without a value: --quiet
  kValue,       ///< a flag with one value, at most once: --init WEIGHTS.json, --init=WEIGHTS.json
  kRepeatable,  ///< a flag with a value that may be given again: --define K=V --define L=W
  kPositional,  ///< an argument without a flag, at most once: CONFIG.json
};

/// Called with a value (kValue, kRepeatable, kPositional). `flag` is the flag as typed ("-o" or
/// "--output"; the placeholder for a positional). On a bad value: false, and *error the whole
/// usage-error message (it should name the flag).
using ValueHandler =
    std::function<bool(const std::string& flag, const std::string& value, std::string* error)>;

/// Replaces every "{key}" in `text` by its value.
std::string Substitute(std::string text,
                       std::initializer_list<std::pair<const char*, std::string>> values);

/// One declared argument. Made by Switch(), Value(), Repeatable() or Positional(), refined by the
/// chained setters. Messages may hold "{flag}" (the flag as typed), "{value}" (the value) and,
/// for a positional given twice, "{previous}" (the first one).
struct Flag {
  Kind kind = Kind::kSwitch;
  std::string name;         ///< "--init"; for a positional its placeholder
  std::string alias;        ///< a short spelling, "-o"; empty: none
  std::string placeholder;  ///< the value's name in the help, "WEIGHTS.json"
  std::string help;         ///< what it means, one or more sentences
  std::string default_text; ///< shown as "(default: ...)"; empty: none shown
  bool required = false;
  std::string missing_message;        ///< the usage error when required and absent
  std::string missing_value_message;  ///< overrides ToolInfo::missing_value_message
  std::string too_many_message;       ///< a positional given twice; "{previous}", "{value}"
  ValueHandler on_value;              ///< kValue, kRepeatable, kPositional
  std::function<void()> on_switch;    ///< kSwitch

  Flag& Alias(std::string a) { alias = std::move(a); return *this; }
  Flag& Default(std::string text) { default_text = std::move(text); return *this; }
  /// Absent → the usage error `message`.
  Flag& Required(std::string message) { required = true; missing_message = std::move(message); return *this; }
  Flag& MissingValue(std::string message) { missing_value_message = std::move(message); return *this; }
  Flag& TooMany(std::string message) { too_many_message = std::move(message); return *this; }
  /// Replaces the handler; the value is checked (and stored) by `handler`.
  Flag& OnValue(ValueHandler handler) { on_value = std::move(handler); return *this; }
};

/// A flag without a value; sets *target to true.
Flag Switch(std::string name, std::string help, bool* target);
/// A flag with one value, stored in *target.
Flag Value(std::string name, std::string placeholder, std::string help, std::string* target);
/// A flag with one value, checked and stored by `handler` (e.g. IntegerIn, FiniteNumber).
Flag Value(std::string name, std::string placeholder, std::string help, ValueHandler handler);
/// A flag with one value per occurrence, appended to *target.
Flag Repeatable(std::string name, std::string placeholder, std::string help,
                std::vector<std::string>* target);
/// An argument without a flag, stored in *target.
Flag Positional(std::string placeholder, std::string help, std::string* target);

/// Whether `text` is a decimal integer in [lo, hi] (nothing after it, no overflow); sets *out.
bool ParseInteger(const std::string& text, long long lo, long long hi, long long* out);

/// A handler that accepts a decimal integer in [lo, hi] (ParseInteger) and stores it in
/// *target; else the usage error `message` ("{flag}", "{value}" substituted).
template <class Int>
ValueHandler IntegerIn(long long lo, long long hi, Int* target, std::string message) {
  return [=](const std::string& flag, const std::string& value, std::string* error) {
    long long v = 0;
    if (!ParseInteger(value, lo, hi, &v)) {
      *error = Substitute(message, {{"flag", flag}, {"value", value}});
      return false;
    }
    *target = static_cast<Int>(v);
    return true;
  };
}
/// A handler that accepts a finite decimal number and stores it; else the usage error `message`.
ValueHandler FiniteNumber(double* target, std::string message);

/// A file format and the version a tool reads or writes, for --version.
struct Format {
  std::string name;  ///< "hion-weights"
  int version = 0;
  std::string note;  ///< e.g. "--init"; empty: none
};

/// How a tool prints a usage error (exit 2). Tools keep the form they had, which the rejected-
/// input tests (tests/rejected/) and docs/rejected-inputs.md record.
enum class UsageStyle {
  kMessageThenSynopsis,  ///< "TOOL: MESSAGE", then the synopsis ("usage: ...")
  kErrorWithHelpHint,    ///< "TOOL: error: MESSAGE (TOOL --help shows the usage)" alone
};

/// What a tool says about itself: its help, version and message formats.
struct ToolInfo {
  ToolInfo() = default;
  /// The three texts every tool has; `description` may start with a line break (dropped), so
  /// that a raw string literal can hold it as it reads in --help.
  ToolInfo(std::string name_, std::string summary_, std::string description_ = "")
      : name(std::move(name_)), summary(std::move(summary_)),
        description(description_.rfind('\n', 0) == 0 ? description_.substr(1)
                                                      : std::move(description_)) {}

  std::string name;                   ///< "hion-train": the program name and message prefix
  std::string summary;                ///< one line, after the synopsis in --help
  std::string description;            ///< paragraphs after the summary; may be empty
  std::vector<std::string> synopsis;  ///< the usage forms without "usage: NAME "; empty: generated
  std::vector<std::string> examples;  ///< command lines for --help
  std::string success = "success";    ///< what exit status 0 means
  std::string failure;                ///< what exit status 1 means; empty: not used
  /// Exit statuses above 2 and what each means (a firmware loop's verdicts), for --help.
  std::vector<std::pair<int, std::string>> other_statuses;
  std::vector<Format> reads, writes;  ///< for --version
  UsageStyle usage_style = UsageStyle::kMessageThenSynopsis;
  std::string unknown_flag_message = "unknown option '{flag}'";
  std::string missing_value_message = "{flag} needs a value";
  std::string repeated_message = "{flag}: given twice";
  std::string unexpected_value_message = "{flag} takes no value";
};

/// The result of parsing a command line, without printing anything.
struct ParseResult {
  enum Outcome { kRun, kHelp, kVersion, kUsageError } outcome = kRun;
  std::string error;  ///< kUsageError: the message (no tool name)
};

/// A tool's command line: the declarations, the parser, and the printers.
class Tool {
 public:
  explicit Tool(ToolInfo info);

  /// Declares one argument. Positionals are matched in the order they are added.
  Tool& Add(Flag flag);

  /// Parses argv[1..argc): handlers run in argv order; the first problem stops it. --help / -h
  /// and --version come first when they are reached before any error; then required
  /// arguments are checked, positionals first, then flags in declaration order.
  ParseResult Parse(int argc, const char* const* argv) const;

  /// Parse() and, unless the work should run, its output: --help to stdout, --version to
  /// stdout, a usage error to stderr. Returns true to run; false with *exit_status (0 or 2).
  bool ParseOrExit(int argc, const char* const* argv, int* exit_status) const;

  /// The --help text: synopsis, summary, description, arguments and flags with their
  /// defaults, exit statuses, examples.
  std::string HelpText() const;
  /// The --version text: tool, project version, formats read and written.
  std::string VersionText() const;
  /// The synopsis lines, each starting "usage: " or aligned under it, each ending in '\n'.
  std::string SynopsisText() const;
  /// What a usage error prints to stderr (in the tool's UsageStyle); `no_arguments` adds the
  /// synopsis in every style.
  std::string UsageErrorText(const std::string& message, bool no_arguments = false) const;

  /// Prints a usage error (after parsing: conflicting flags, an output over an input); returns 2.
  int UsageError(const std::string& message) const;
  /// Prints "TOOL: error: MESSAGE" (one line) to stderr; returns 1.
  int Fail(const std::string& message) const;
  /// Prints "TOOL: warning: MESSAGE" to stderr.
  void Warn(const std::string& message) const;

  const ToolInfo& info() const { return info_; }
  const std::vector<Flag>& flags() const { return flags_; }

 private:
  std::string Usage() const;  // the synopsis body for one generated form

  ToolInfo info_;
  std::vector<Flag> flags_;
};

/// Prints "TOOL: error: MESSAGE" to stderr; returns 1. For code without the Tool at hand.
int Fail(const std::string& tool, const std::string& message);

/// Runs `main` and turns what escapes it into one line and exit status 1: an allocation that
/// failed becomes "TOOL: error: out of memory", any other exception "TOOL: error: internal
/// error: WHAT".
int RunMain(const std::string& tool, const std::function<int()>& main);

// ---------------------------------------------------------------------------------------------
// Outputs: the checks several tools make before any work.

/// Whether two paths name the same file (the tool passes its own test, e.g. SamePath of
/// hion/model/formats.h, which resolves links and missing files).
using SamePathTest = std::function<bool(const std::string& a, const std::string& b)>;

/// An input of the tool, named for messages: {"the config", "cfg.json"}.
struct NamedInput {
  std::string what;
  std::string path;
};

/// The first input (with a non-empty path) that `output` would overwrite, or nullptr.
const NamedInput* OverwrittenInput(const std::string& output, const std::vector<NamedInput>& inputs,
                                   const SamePathTest& same);

/// "FLAG OUTPUT would overwrite WHAT PATH", the message of the tools for an output over an input.
std::string OverwriteMessage(const std::string& flag, const std::string& output,
                             const NamedInput& input);

/// Checks each output path (non-empty ones) with `check` (e.g. CheckOutputPath of
/// hion/model/formats.h: its directory exists and it is not a directory), before the work so a
/// bad output fails at once, not after it. Stops at the first failure, with *error set by it.
bool CheckOutputs(const std::vector<std::string>& outputs,
                  const std::function<bool(const std::string&, std::string*)>& check,
                  std::string* error);

/// When the finished result of a long run cannot be written to `output` (a disk that filled
/// up, a directory removed or made read-only during the run), saves it with `save` where it can
/// go — $TMPDIR, /tmp, the current directory — under "TOOL-PID-NAME", a name no other run uses,
/// and says in `*sentence`, for the error message, where it is and the `mv` that puts it in
/// place, or, if it could be saved nowhere (false), what each place said.
bool SaveElsewhere(const std::string& tool, const std::string& output,
                   const std::function<bool(const std::string&, std::string*)>& save,
                   std::string* sentence);

}  // namespace hion::cli
