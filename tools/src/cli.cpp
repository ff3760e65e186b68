// hion::cli: the parser, --help and --version generated from the declarations (cli.h).
#include "hion/cli/cli.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>

#ifndef HION_PROJECT_VERSION
#error "HION_PROJECT_VERSION must be defined (tools/CMakeLists.txt passes CMake's PROJECT_VERSION)"
#endif

namespace hion::cli {
namespace {

// Help and synopsis lines are wrapped to this many columns.
constexpr std::size_t kWidth = 100;
// The flag column of the help is at most this wide; a longer flag puts its help on the next line.
constexpr std::size_t kMaxFlagColumn = 30;

bool StartsWith(const std::string& s, const char* prefix) {
  return s.compare(0, std::char_traits<char>::length(prefix), prefix) == 0;
}

// `text` wrapped at word boundaries to lines of kWidth columns, each line after the first
// indented by `indent` spaces; the first line continues after `first_used` columns.
std::string Wrap(const std::string& text, std::size_t indent, std::size_t first_used) {
  std::string out;
  std::size_t column = first_used;
  std::size_t i = 0;
  bool line_empty = true;
  while (i < text.size()) {
    if (text[i] == '\n') {  // an explicit line break keeps the indentation
      out += '\n' + std::string(indent, ' ');
      column = indent;
      line_empty = true;
      ++i;
      continue;
    }
    if (text[i] == ' ') {
      ++i;
      continue;
    }
    std::size_t end = text.find_first_of(" \n", i);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(i, end - i);
    if (!line_empty && column + 1 + word.size() > kWidth) {
      out += '\n' + std::string(indent, ' ');
      column = indent;
      line_empty = true;
    }
    if (!line_empty) {
      out += ' ';
      ++column;
    }
    out += word;
    column += word.size();
    line_empty = false;
    i = end;
  }
  return out;
}

// "-o, --output OUT.json" for the help's flag column.
std::string Spelling(const Flag& f) {
  if (f.kind == Kind::kPositional) return f.name;
  std::string s = f.alias.empty() ? f.name : f.alias + ", " + f.name;
  if (f.kind != Kind::kSwitch) s += ' ' + f.placeholder;
  return s;
}

// The flag's token in a generated synopsis: "-o OUT.json", "[--quiet]", "[--define K=V]...".
std::string SynopsisToken(const Flag& f) {
  std::string token = f.kind == Kind::kPositional ? f.name : (f.alias.empty() ? f.name : f.alias);
  if (f.kind == Kind::kValue || f.kind == Kind::kRepeatable) token += ' ' + f.placeholder;
  if (!f.required) token = '[' + token + ']';
  if (f.kind == Kind::kRepeatable) token += "...";
  return token;
}

std::string FormatList(const std::vector<Format>& formats) {
  std::string s;
  for (const Format& f : formats) {
    if (!s.empty()) s += ", ";
    s += f.name + " version " + std::to_string(f.version);
    if (!f.note.empty()) s += " (" + f.note + ")";
  }
  return s;
}

// One row of the help's flag table.
std::string HelpRow(const std::string& spelled, const std::string& help, std::size_t column) {
  std::string row = "  " + spelled;
  if (row.size() + 2 > column) {
    row += '\n' + std::string(column, ' ');
  } else {
    row += std::string(column - row.size(), ' ');
  }
  return row + Wrap(help, column, column) + '\n';
}

std::string FlagHelp(const Flag& f) {
  std::string help = f.help;
  if (f.required) help += " (required)";
  if (!f.default_text.empty()) help += " (default: " + f.default_text + ")";
  return help;
}

}  // namespace

const char* ProjectVersion() { return HION_PROJECT_VERSION; }

std::string Substitute(std::string text,
                       std::initializer_list<std::pair<const char*, std::string>> values) {
  for (const auto& [key, value] : values) {
    const std::string pattern = std::string("{") + key + "}";
    for (std::size_t at = text.find(pattern); at != std::string::npos;
         at = text.find(pattern, at + value.size()))
      text.replace(at, pattern.size(), value);
  }
  return text;
}

// ---------------------------------------------------------------------------------------------
// Declarations

namespace {
Flag MakeFlag(Kind kind, std::string name, std::string placeholder, std::string help) {
  Flag f;
  f.kind = kind;
  f.name = std::move(name);
  f.placeholder = std::move(placeholder);
  f.help = std::move(help);
  return f;
}
}  // namespace

Flag Switch(std::string name, std::string help, bool* target) {
  Flag f = MakeFlag(Kind::kSwitch, std::move(name), "", std::move(help));
  f.on_switch = [target] { *target = true; };
  return f;
}

Flag Value(std::string name, std::string placeholder, std::string help, std::string* target) {
  return Value(std::move(name), std::move(placeholder), std::move(help),
               [target](const std::string&, const std::string& value, std::string*) {
                 *target = value;
                 return true;
               });
}

Flag Value(std::string name, std::string placeholder, std::string help, ValueHandler handler) {
  Flag f = MakeFlag(Kind::kValue, std::move(name), std::move(placeholder), std::move(help));
  f.on_value = std::move(handler);
  return f;
}

Flag Repeatable(std::string name, std::string placeholder, std::string help,
                std::vector<std::string>* target) {
  Flag f = MakeFlag(Kind::kRepeatable, std::move(name), std::move(placeholder), std::move(help));
  f.on_value = [target](const std::string&, const std::string& value, std::string*) {
    target->push_back(value);
    return true;
  };
  return f;
}

Flag Positional(std::string placeholder, std::string help, std::string* target) {
  Flag f = MakeFlag(Kind::kPositional, placeholder, placeholder, std::move(help));
  f.on_value = [target](const std::string&, const std::string& value, std::string*) {
    *target = value;
    return true;
  };
  return f;
}

bool ParseInteger(const std::string& text, long long lo, long long hi, long long* out) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || end == text.c_str() || *end != '\0' || errno != 0 || v < lo || v > hi)
    return false;
  *out = v;
  return true;
}

ValueHandler FiniteNumber(double* target, std::string message) {
  return [=](const std::string& flag, const std::string& value, std::string* error) {
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (end == value.c_str() || *end != '\0' || !std::isfinite(v)) {
      *error = Substitute(message, {{"flag", flag}, {"value", value}});
      return false;
    }
    *target = v;
    return true;
  };
}

// ---------------------------------------------------------------------------------------------
// Parsing

Tool::Tool(ToolInfo info) : info_(std::move(info)) {}

Tool& Tool::Add(Flag flag) {
  flags_.push_back(std::move(flag));
  return *this;
}

namespace {

// One run of Tool::Parse(): which declarations were seen, and the positionals' values.
class Parser {
 public:
  Parser(const ToolInfo& info, const std::vector<Flag>& flags)
      : info_(info), flags_(flags), seen_(flags.size(), false), values_(flags.size()) {}

  // A positional argument: the next positional declaration not yet given takes it.
  bool Positional(const std::string& arg, std::string* error) {
    std::size_t index = flags_.size(), last = flags_.size();
    for (std::size_t k = 0; k < flags_.size(); ++k) {
      if (flags_[k].kind != Kind::kPositional) continue;
      last = k;
      if (!seen_[k]) {
        index = k;
        break;
      }
    }
    if (index == flags_.size()) {
      if (last == flags_.size()) return Error("unexpected argument '" + arg + "'", error);
      const Flag& p = flags_[last];
      const std::string message =
          p.too_many_message.empty() ? "more than one " + p.name + " given" : p.too_many_message;
      return Error(Substitute(message, {{"previous", values_[last]}, {"value", arg}}), error);
    }
    seen_[index] = true;
    values_[index] = arg;
    return Handle(flags_[index], flags_[index].name, arg, error);
  }

  // The flag at argv[*i] ("--name=value" split at '='); a value flag without '=' takes the next
  // argument, whatever it looks like. --help / --version set *outcome.
  bool Option(int argc, const char* const* argv, int* i, ParseResult::Outcome* outcome,
              std::string* error) {
    std::string arg = argv[*i], value;
    const bool has_inline = StartsWith(arg, "--") && arg.find('=') != std::string::npos;
    if (has_inline) {
      value = arg.substr(arg.find('=') + 1);
      arg.resize(arg.find('='));
    }
    const bool help = arg == "--help" || arg == "-h";
    if (help || arg == "--version") {
      if (has_inline) return Error(Substitute(info_.unexpected_value_message, {{"flag", arg}}), error);
      *outcome = help ? ParseResult::kHelp : ParseResult::kVersion;
      return true;
    }
    const std::size_t index = Find(arg);
    if (index == flags_.size())
      return Error(Substitute(info_.unknown_flag_message, {{"flag", arg}}), error);
    const Flag& flag = flags_[index];
    if (flag.kind == Kind::kSwitch) {
      if (has_inline) return Error(Substitute(info_.unexpected_value_message, {{"flag", arg}}), error);
      if (!Once(index, arg, error)) return false;
      if (flag.on_switch) flag.on_switch();
      return true;
    }
    if (!has_inline) {
      if (*i + 1 >= argc) {
        const std::string& message = flag.missing_value_message.empty() ? info_.missing_value_message
                                                                        : flag.missing_value_message;
        return Error(Substitute(message, {{"flag", arg}}), error);
      }
      value = argv[++*i];
    }
    if (flag.kind == Kind::kValue && !Once(index, arg, error)) return false;
    seen_[index] = true;
    return Handle(flag, arg, value, error);
  }

  // Required arguments: positionals first, then flags, each in declaration order.
  bool CheckRequired(std::string* error) const {
    for (const bool positionals : {true, false}) {
      for (std::size_t k = 0; k < flags_.size(); ++k) {
        const Flag& f = flags_[k];
        if ((f.kind == Kind::kPositional) != positionals || !f.required || seen_[k]) continue;
        return Error(f.missing_message.empty() ? "no " + f.name + " given" : f.missing_message, error);
      }
    }
    return true;
  }

 private:
  static bool Error(std::string message, std::string* error) {
    *error = std::move(message);
    return false;
  }

  // The index of the flag spelled `spelled` (its name or alias); flags_.size() if none.
  std::size_t Find(const std::string& spelled) const {
    for (std::size_t k = 0; k < flags_.size(); ++k) {
      const Flag& f = flags_[k];
      if (f.kind != Kind::kPositional && (f.name == spelled || (!f.alias.empty() && f.alias == spelled)))
        return k;
    }
    return flags_.size();
  }

  // Runs the flag's handler; a handler that rejects without a message gets a generic one.
  static bool Handle(const Flag& flag, const std::string& spelled, const std::string& value,
                     std::string* error) {
    if (!flag.on_value || flag.on_value(spelled, value, error)) return true;
    if (error->empty()) *error = "bad value for " + spelled + ": '" + value + "'";
    return false;
  }

  // Marks flag `index` seen; false (a usage error) if it was already.
  bool Once(std::size_t index, const std::string& spelled, std::string* error) {
    if (seen_[index]) return Error(Substitute(info_.repeated_message, {{"flag", spelled}}), error);
    seen_[index] = true;
    return true;
  }

  const ToolInfo& info_;
  const std::vector<Flag>& flags_;
  std::vector<bool> seen_;
  std::vector<std::string> values_;
};

}  // namespace

ParseResult Tool::Parse(int argc, const char* const* argv) const {
  ParseResult result;
  Parser parser(info_, flags_);
  for (int i = 1; i < argc && result.outcome == ParseResult::kRun; ++i) {
    const std::string arg = argv[i];
    const bool ok = arg.size() < 2 || arg[0] != '-'  // a positional ("-" too: it names a file)
                        ? parser.Positional(arg, &result.error)
                        : parser.Option(argc, argv, &i, &result.outcome, &result.error);
    if (!ok) result.outcome = ParseResult::kUsageError;
  }
  if (result.outcome == ParseResult::kRun && !parser.CheckRequired(&result.error))
    result.outcome = ParseResult::kUsageError;
  return result;
}

bool Tool::ParseOrExit(int argc, const char* const* argv, int* exit_status) const {
  const ParseResult r = Parse(argc, argv);
  switch (r.outcome) {
    case ParseResult::kRun:
      return true;
    case ParseResult::kHelp:
      std::fputs(HelpText().c_str(), stdout);
      *exit_status = 0;
      return false;
    case ParseResult::kVersion:
      std::fputs(VersionText().c_str(), stdout);
      *exit_status = 0;
      return false;
    case ParseResult::kUsageError:
      std::fputs(UsageErrorText(r.error, argc <= 1).c_str(), stderr);
      *exit_status = 2;
      return false;
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Printing

std::string Tool::Usage() const {
  std::string s;
  for (const bool positionals : {true, false})
    for (const Flag& f : flags_)
      if ((f.kind == Kind::kPositional) == positionals) s += (s.empty() ? "" : " ") + SynopsisToken(f);
  return s;
}

std::string Tool::SynopsisText() const {
  const std::string first = "usage: " + info_.name + " ";
  const std::string next = std::string(7, ' ') + info_.name + " ";
  const std::vector<std::string> forms = info_.synopsis.empty() ? std::vector<std::string>{Usage()}
                                                                 : info_.synopsis;
  std::string out;
  for (std::size_t k = 0; k < forms.size(); ++k) {
    const std::string& lead = k == 0 ? first : next;
    // Wrap between tokens, never inside "[--flag VALUE]".
    std::string line = lead;
    std::size_t i = 0;
    bool line_empty = true;
    const std::string& form = forms[k];
    while (i < form.size()) {
      std::size_t end = i;
      int depth = 0;
      while (end < form.size() && (depth > 0 || form[end] != ' ')) {
        if (form[end] == '[') ++depth;
        if (form[end] == ']') --depth;
        ++end;
      }
      const std::string token = form.substr(i, end - i);
      if (!line_empty && line.size() + 1 + token.size() > kWidth) {
        out += line + '\n';
        line = std::string(first.size(), ' ');
        line_empty = true;
      }
      line += (line_empty ? "" : " ") + token;
      line_empty = false;
      i = end < form.size() ? end + 1 : end;
    }
    out += line + '\n';
  }
  return out;
}

std::string Tool::HelpText() const {
  std::string out = SynopsisText();
  if (!info_.summary.empty()) out += '\n' + Wrap(info_.summary, 0, 0) + '\n';
  if (!info_.description.empty()) out += '\n' + Wrap(info_.description, 0, 0) + '\n';

  std::size_t column = 0;
  for (const Flag& f : flags_) column = std::max(column, Spelling(f).size() + 4);
  column = std::min(std::max<std::size_t>(column, 16), kMaxFlagColumn);
  bool any_positional = false;
  for (const Flag& f : flags_) any_positional = any_positional || f.kind == Kind::kPositional;
  if (any_positional) {
    out += "\narguments:\n";
    for (const Flag& f : flags_)
      if (f.kind == Kind::kPositional) out += HelpRow(Spelling(f), FlagHelp(f), column);
  }
  out += "\noptions:\n";
  for (const Flag& f : flags_)
    if (f.kind != Kind::kPositional) {
      std::string help = FlagHelp(f);
      if (f.kind == Kind::kRepeatable) help += " (may be given more than once)";
      out += HelpRow(Spelling(f), help, column);
    }
  out += HelpRow("-h, --help", "print this help to stdout and exit with status 0", column);
  out += HelpRow("--version", "print the version and the file formats read and written, and exit", column);

  out += "\nexit status:\n";
  out += HelpRow("0", info_.success, 5);
  if (!info_.failure.empty()) out += HelpRow("1", info_.failure, 5);
  out += HelpRow("2", std::string("usage error: an unknown flag, a missing or bad value, a flag given "
                                  "twice, a missing argument; ") +
                          (info_.usage_style == UsageStyle::kMessageThenSynopsis
                               ? "the message and the usage go to stderr"
                               : "the message goes to stderr, and the usage too when no argument "
                                 "was given"),
                 5);
  for (const auto& [status, meaning] : info_.other_statuses)
    out += HelpRow(std::to_string(status), meaning, 5);
  if (!info_.examples.empty()) {
    out += "\nexamples:\n";
    for (const std::string& e : info_.examples) out += "  " + e + '\n';
  }
  return out;
}

std::string Tool::VersionText() const {
  std::string out = info_.name + " (hion " + ProjectVersion() + ")\n";
  if (!info_.reads.empty()) out += "reads:  " + FormatList(info_.reads) + '\n';
  if (!info_.writes.empty()) out += "writes: " + FormatList(info_.writes) + '\n';
  return out;
}

std::string Tool::UsageErrorText(const std::string& message, bool no_arguments) const {
  if (info_.usage_style == UsageStyle::kErrorWithHelpHint) {
    std::string out = info_.name + ": error: " + message + " (" + info_.name +
                      " --help shows the usage)\n";
    return no_arguments ? out + SynopsisText() : out;
  }
  return info_.name + ": " + message + '\n' + SynopsisText();
}

int Tool::UsageError(const std::string& message) const {
  std::fputs(UsageErrorText(message).c_str(), stderr);
  return 2;
}

int Tool::Fail(const std::string& message) const { return cli::Fail(info_.name, message); }

void Tool::Warn(const std::string& message) const {
  std::fprintf(stderr, "%s: warning: %s\n", info_.name.c_str(), message.c_str());
}

int Fail(const std::string& tool, const std::string& message) {
  std::fprintf(stderr, "%s: error: %s\n", tool.c_str(), message.c_str());
  return 1;
}

int RunMain(const std::string& tool, const std::function<int()>& main) {
  try {
    return main();
  } catch (const std::bad_alloc&) {
    return Fail(tool, "out of memory");
  } catch (const std::exception& e) {
    return Fail(tool, std::string("internal error: ") + e.what());
  } catch (...) {
    return Fail(tool, "internal error: unknown exception");
  }
}

// ---------------------------------------------------------------------------------------------
// Outputs

const NamedInput* OverwrittenInput(const std::string& output, const std::vector<NamedInput>& inputs,
                                   const SamePathTest& same) {
  for (const NamedInput& input : inputs)
    if (!input.path.empty() && same(output, input.path)) return &input;
  return nullptr;
}

std::string OverwriteMessage(const std::string& flag, const std::string& output,
                             const NamedInput& input) {
  return flag + " " + output + " would overwrite " + input.what + " " + input.path;
}

bool SaveElsewhere(const std::string& tool, const std::string& output,
                   const std::function<bool(const std::string&, std::string*)>& save,
                   std::string* sentence) {
  const std::size_t slash = output.find_last_of('/');
  const std::string name = tool + "-" + std::to_string(::getpid()) + "-" +
                           (slash == std::string::npos ? output : output.substr(slash + 1));
  std::vector<std::string> directories;
  if (const char* tmp = std::getenv("TMPDIR"); tmp != nullptr && *tmp != '\0')
    directories.emplace_back(tmp);
  directories.emplace_back("/tmp");
  directories.emplace_back(".");
  std::string tried;
  for (std::string directory : directories) {
    if (directory.back() != '/') directory += '/';
    const std::string path = directory + name;
    std::string error;
    if (save(path, &error)) {
      *sentence = "the result was saved to " + path + " instead: `mv " + path + " " + output +
                  "` puts it where it was asked for";
      return true;
    }
    tried += (tried.empty() ? "" : "; ") + error;
  }
  *sentence = "the result could not be saved anywhere either (" + tried + ")";
  return false;
}

bool CheckOutputs(const std::vector<std::string>& outputs,
                  const std::function<bool(const std::string&, std::string*)>& check,
                  std::string* error) {
  for (const std::string& path : outputs)
    if (!path.empty() && !check(path, error)) return false;
  return true;
}

}  // namespace hion::cli
