// hion::cli (tools/include/hion/cli/cli.h): the parser against hand-written expectations, the
// generated help against the declarations it must show, --version against the project() line of
// the top-level CMakeLists.txt.
#include "hion/cli/cli.h"

#include <gtest/gtest.h>

#include <fstream>
#include <new>
#include <ostream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using hion::cli::ParseResult;

// A tool with every kind of argument, the way the real tools declare theirs.
struct Demo {
  std::string input, output, mode = "fast";
  bool quiet = false;
  long long count = 7;
  std::vector<std::string> defines;
  hion::cli::Tool tool{MakeInfo()};

  static hion::cli::ToolInfo MakeInfo() {
    hion::cli::ToolInfo info;
    info.name = "demo";
    info.summary = "Demonstrates the parser.";
    info.examples = {"demo in.json -o out.json --count 3"};
    info.failure = "the work failed";
    info.reads = {{"demo-input", 3, "--in"}};
    info.writes = {{"demo-output", 4, ""}};
    return info;
  }

  Demo() {
    tool.Add(hion::cli::Positional("INPUT.json", "the input", &input)
                 .Required("no input given")
                 .TooMany("more than one input ('{previous}', '{value}')"));
    tool.Add(hion::cli::Value("--output", "OUT.json", "the output", &output)
                 .Alias("-o")
                 .Required("no output given")
                 .MissingValue("{flag} needs a path"));
    tool.Add(hion::cli::Value("--mode", "NAME", "how to run", &mode).Default("fast"));
    tool.Add(hion::cli::Value("--count", "N", "how many",
                              hion::cli::IntegerIn(1, 100, &count, "{flag}: expected 1..100; found '{value}'"))
                 .Default("7"));
    tool.Add(hion::cli::Repeatable("--define", "K=V", "a definition", &defines));
    tool.Add(hion::cli::Switch("--quiet", "no progress", &quiet));
  }

  ParseResult Parse(std::vector<const char*> args) {
    args.insert(args.begin(), "demo");
    return tool.Parse(static_cast<int>(args.size()), args.data());
  }
};

TEST(CliParse, StoresEveryKindOfArgument) {
  Demo d;
  const ParseResult r = d.Parse({"in.json", "-o", "out.json", "--mode", "slow", "--count", "12",
                                 "--define", "a=1", "--define=b=2", "--quiet"});
  ASSERT_EQ(r.outcome, ParseResult::kRun) << r.error;
  EXPECT_EQ(d.input, "in.json");
  EXPECT_EQ(d.output, "out.json");
  EXPECT_EQ(d.mode, "slow");
  EXPECT_EQ(d.count, 12);
  EXPECT_EQ(d.defines, (std::vector<std::string>{"a=1", "b=2"}));
  EXPECT_TRUE(d.quiet);
}

TEST(CliParse, LongFlagsTakeTheEqualsForm) {
  Demo d;
  ASSERT_EQ(d.Parse({"--output=o.json", "in.json", "--mode="}).outcome, ParseResult::kRun);
  EXPECT_EQ(d.output, "o.json");
  EXPECT_EQ(d.mode, "");  // an explicit empty value is a value
}

TEST(CliParse, ValuesMayStartWithADash) {
  Demo d;
  ASSERT_EQ(d.Parse({"in.json", "-o", "-x.json", "--mode", "--quiet"}).outcome, ParseResult::kRun);
  EXPECT_EQ(d.output, "-x.json");
  EXPECT_EQ(d.mode, "--quiet");
  EXPECT_FALSE(d.quiet);
}

TEST(CliParse, DefaultsStayWhenFlagsAreAbsent) {
  Demo d;
  ASSERT_EQ(d.Parse({"in.json", "-o", "o"}).outcome, ParseResult::kRun);
  EXPECT_EQ(d.mode, "fast");
  EXPECT_EQ(d.count, 7);
  EXPECT_FALSE(d.quiet);
  EXPECT_TRUE(d.defines.empty());
}

TEST(CliParse, ASingleDashIsAPositional) {
  Demo d;
  ASSERT_EQ(d.Parse({"-", "-o", "o"}).outcome, ParseResult::kRun);
  EXPECT_EQ(d.input, "-");
}

// Each usage error names the flag (or the argument) it is about.
struct UsageCase {
  std::vector<const char*> args;
  std::string error;
};

// A short, stable name for CTest (the default prints the bytes, pointers included).
void PrintTo(const UsageCase& c, std::ostream* os) {
  for (const char* a : c.args) *os << a << ' ';
  *os << "-> " << c.error;
}

class CliUsageError : public ::testing::TestWithParam<UsageCase> {};

TEST_P(CliUsageError, NamesTheFlag) {
  Demo d;
  const ParseResult r = d.Parse(GetParam().args);
  EXPECT_EQ(r.outcome, ParseResult::kUsageError);
  EXPECT_EQ(r.error, GetParam().error);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliUsageError,
    ::testing::Values(
        UsageCase{{"in.json", "-o", "o", "--bogus"}, "unknown option '--bogus'"},
        UsageCase{{"in.json", "-o", "o", "--bogus=1"}, "unknown option '--bogus'"},
        UsageCase{{"in.json", "-o", "o", "-x"}, "unknown option '-x'"},
        UsageCase{{"in.json", "-o"}, "-o needs a path"},          // the flag's own message
        UsageCase{{"in.json", "--output"}, "--output needs a path"},  // as typed
        UsageCase{{"in.json", "-o", "o", "--mode"}, "--mode needs a value"},  // the tool's default
        UsageCase{{"in.json", "-o", "o", "--mode", "a", "--mode", "b"}, "--mode: given twice"},
        UsageCase{{"in.json", "-o", "o", "--output", "p"}, "--output: given twice"},
        UsageCase{{"in.json", "-o", "o", "--quiet", "--quiet"}, "--quiet: given twice"},
        UsageCase{{"in.json", "-o", "o", "--quiet=yes"}, "--quiet takes no value"},
        UsageCase{{"in.json", "-o", "o", "--count", "0"}, "--count: expected 1..100; found '0'"},
        UsageCase{{"in.json", "-o", "o", "--count", "101"}, "--count: expected 1..100; found '101'"},
        UsageCase{{"in.json", "-o", "o", "--count", "5x"}, "--count: expected 1..100; found '5x'"},
        UsageCase{{"in.json", "-o", "o", "--count="}, "--count: expected 1..100; found ''"},
        UsageCase{{"a.json", "b.json", "-o", "o"}, "more than one input ('a.json', 'b.json')"},
        UsageCase{{"-o", "o"}, "no input given"},
        UsageCase{{"in.json"}, "no output given"},
        UsageCase{{}, "no input given"},  // positionals are checked first
        UsageCase{{"--help=1"}, "--help takes no value"}));

TEST(CliParse, TheFirstProblemInArgvOrderWins) {
  Demo d;
  EXPECT_EQ(d.Parse({"--bogus", "--quiet=1"}).error, "unknown option '--bogus'");
  EXPECT_EQ(d.Parse({"--count", "0", "--bogus"}).error, "--count: expected 1..100; found '0'");
}

TEST(CliParse, HelpAndVersionNeedNoOtherArgument) {
  Demo d;
  EXPECT_EQ(d.Parse({"--help"}).outcome, ParseResult::kHelp);
  EXPECT_EQ(d.Parse({"-h"}).outcome, ParseResult::kHelp);
  EXPECT_EQ(d.Parse({"--version"}).outcome, ParseResult::kVersion);
  EXPECT_EQ(d.Parse({"in.json", "--help", "--bogus"}).outcome, ParseResult::kHelp);
  // An error before --help is reported: the command line is read in order.
  EXPECT_EQ(d.Parse({"--bogus", "--help"}).outcome, ParseResult::kUsageError);
}

TEST(CliParse, RepeatableFlagsAccumulate) {
  Demo d;
  ASSERT_EQ(d.Parse({"in", "-o", "o", "--define", "x", "--define", "x", "--define", "y"}).outcome,
            ParseResult::kRun);
  EXPECT_EQ(d.defines, (std::vector<std::string>{"x", "x", "y"}));
}

TEST(CliParse, AToolWithoutPositionalsRejectsOne) {
  hion::cli::ToolInfo info;
  info.name = "bare";
  hion::cli::Tool tool(info);
  const char* args[] = {"bare", "stray"};
  const ParseResult r = tool.Parse(2, args);
  EXPECT_EQ(r.outcome, ParseResult::kUsageError);
  EXPECT_EQ(r.error, "unexpected argument 'stray'");
}

TEST(CliNumbers, ParseIntegerChecksRangeAndSyntax) {
  long long v = -1;
  EXPECT_TRUE(hion::cli::ParseInteger("0", 0, 5, &v));
  EXPECT_EQ(v, 0);
  EXPECT_TRUE(hion::cli::ParseInteger("5", 0, 5, &v));
  EXPECT_EQ(v, 5);
  EXPECT_TRUE(hion::cli::ParseInteger("-3", -3, 5, &v));
  EXPECT_EQ(v, -3);
  for (const char* bad : {"6", "-1", "", "1.5", "2 ", "0x3", "abc", "99999999999999999999"})
    EXPECT_FALSE(hion::cli::ParseInteger(bad, 0, 5, &v)) << bad;
  EXPECT_FALSE(hion::cli::ParseInteger("99999999999999999999", 0, 9223372036854775807LL, &v));
}

TEST(CliNumbers, FiniteNumberRejectsNonFiniteAndTrailingText) {
  double x = 0;
  std::string error;
  const auto handler = hion::cli::FiniteNumber(&x, "{flag}: bad '{value}'");
  EXPECT_TRUE(handler("--x", "-0.25", &error));
  EXPECT_EQ(x, -0.25);
  EXPECT_TRUE(handler("--x", "1e3", &error));
  EXPECT_EQ(x, 1000.0);
  for (const char* bad : {"nan", "inf", "-inf", "1e999", "", "1,5", "2x"}) {
    EXPECT_FALSE(handler("--x", bad, &error)) << bad;
    EXPECT_EQ(error, std::string("--x: bad '") + bad + "'");
  }
  EXPECT_EQ(x, 1000.0);  // unchanged by the rejected values
}

TEST(CliHelp, ShowsEveryFlagWithItsPlaceholderAndDefault) {
  Demo d;
  const std::string help = d.tool.HelpText();
  for (const char* expected :
       {"usage: demo INPUT.json -o OUT.json [--mode NAME] [--count N] [--define K=V]... [--quiet]",
        "Demonstrates the parser.", "INPUT.json", "-o, --output OUT.json", "the output (required)",
        "--mode NAME", "how to run (default: fast)", "--count N", "how many (default: 7)",
        "--define K=V", "(may be given more than once)", "--quiet", "no progress", "-h, --help",
        "--version", "0  success", "1  the work failed", "2  usage error",
        "demo in.json -o out.json --count 3"})
    EXPECT_NE(help.find(expected), std::string::npos) << "missing: " << expected << "\n" << help;
}

TEST(CliHelp, LinesFitAHundredColumnsAndFlagsAreNotSplit) {
  hion::cli::ToolInfo info;
  info.name = "wide";
  info.description = std::string(30, 'x') + " " + std::string(60, 'y') + " " + std::string(40, 'z');
  hion::cli::Tool tool(info);
  std::string sink;
  for (int i = 0; i < 12; ++i)
    tool.Add(hion::cli::Value("--flag-number-" + std::to_string(i), "VALUE", "a flag with a long help text "
                              "that has to wrap onto a second line of the help because it is long", &sink));
  std::istringstream lines(tool.HelpText());
  std::string line;
  int synopsis_lines = 0;
  while (std::getline(lines, line)) {
    EXPECT_LE(line.size(), 100u) << line;
    if (line.rfind("usage: wide", 0) == 0 || line.rfind("            [", 0) == 0) {
      ++synopsis_lines;
      // Every "[" closes on its own line.
      int depth = 0;
      for (char c : line) depth += c == '[' ? 1 : c == ']' ? -1 : 0;
      EXPECT_EQ(depth, 0) << line;
    }
  }
  EXPECT_GE(synopsis_lines, 3);
}

TEST(CliHelp, ExplicitSynopsisFormsAreAligned) {
  hion::cli::ToolInfo info;
  info.name = "sim";
  info.synopsis = {"A -o DIR", "--check A"};
  hion::cli::Tool tool(info);
  EXPECT_EQ(tool.SynopsisText(), "usage: sim A -o DIR\n       sim --check A\n");
}

// The version comes from CMake's project(): read it from the top-level CMakeLists.txt.
std::string ProjectVersionFromCMake() {
  std::ifstream in(HION_SOURCE_DIR "/CMakeLists.txt");
  std::stringstream text;
  text << in.rdbuf();
  std::smatch m;
  const std::string s = text.str();
  if (!std::regex_search(s, m, std::regex(R"(project\(hion VERSION ([0-9]+\.[0-9]+\.[0-9]+))")))
    return "(no project() line)";
  return m[1];
}

TEST(CliVersion, ShowsTheProjectVersionAndTheFormats) {
  Demo d;
  const std::string version = ProjectVersionFromCMake();
  EXPECT_EQ(hion::cli::ProjectVersion(), version);
  EXPECT_EQ(d.tool.VersionText(), "demo (hion " + version + ")\n"
                                  "reads:  demo-input version 3 (--in)\n"
                                  "writes: demo-output version 4\n");
}

TEST(CliOutput, UsageErrorsInBothStyles) {
  Demo d;
  const std::string synopsis = d.tool.SynopsisText();
  EXPECT_EQ(synopsis.rfind("usage: demo ", 0), 0u);
  EXPECT_EQ(d.tool.UsageErrorText("no input given"), "demo: no input given\n" + synopsis);

  hion::cli::ToolInfo info = Demo::MakeInfo();
  info.usage_style = hion::cli::UsageStyle::kErrorWithHelpHint;
  const hion::cli::Tool hinted(info);
  EXPECT_EQ(hinted.UsageErrorText("bad"), "demo: error: bad (demo --help shows the usage)\n");
  // Run without arguments, every style shows the usage.
  EXPECT_EQ(hinted.UsageErrorText("bad", true),
            "demo: error: bad (demo --help shows the usage)\n" + hinted.SynopsisText());
}

TEST(CliOutput, ParseOrExitPrintsWhereItShouldAndReturnsTheStatus) {
  Demo d;
  int status = -1;
  const char* help[] = {"demo", "--help"};
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  EXPECT_FALSE(d.tool.ParseOrExit(2, help, &status));
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(testing::internal::GetCapturedStdout(), d.tool.HelpText());
  EXPECT_EQ(status, 0);

  const char* version[] = {"demo", "--version"};
  testing::internal::CaptureStdout();
  EXPECT_FALSE(d.tool.ParseOrExit(2, version, &status));
  EXPECT_EQ(testing::internal::GetCapturedStdout(), d.tool.VersionText());
  EXPECT_EQ(status, 0);

  const char* none[] = {"demo"};
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  EXPECT_FALSE(d.tool.ParseOrExit(1, none, &status));
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "demo: no input given\n" + d.tool.SynopsisText());
  EXPECT_EQ(status, 2);

  const char* good[] = {"demo", "in", "-o", "out"};
  status = -1;
  EXPECT_TRUE(d.tool.ParseOrExit(4, good, &status));
  EXPECT_EQ(status, -1);
}

TEST(CliOutput, FailAndWarnPrintOneLine) {
  Demo d;
  testing::internal::CaptureStderr();
  EXPECT_EQ(d.tool.Fail("x.json: cannot open"), 1);
  d.tool.Warn("checkpoint not written");
  EXPECT_EQ(d.tool.UsageError("no input given"), 2);
  EXPECT_EQ(testing::internal::GetCapturedStderr(),
            "demo: error: x.json: cannot open\ndemo: warning: checkpoint not written\n"
            "demo: no input given\n" + d.tool.SynopsisText());
}

TEST(CliOutput, RunMainTurnsExceptionsIntoStatusOne) {
  testing::internal::CaptureStderr();
  EXPECT_EQ(hion::cli::RunMain("t", [] { return 0; }), 0);
  EXPECT_EQ(hion::cli::RunMain("t", [] { return 2; }), 2);
  EXPECT_EQ(hion::cli::RunMain("t", []() -> int { throw std::bad_alloc(); }), 1);
  EXPECT_EQ(hion::cli::RunMain("t", []() -> int { throw std::runtime_error("boom"); }), 1);
  EXPECT_EQ(hion::cli::RunMain("t", []() -> int { throw 3; }), 1);
  EXPECT_EQ(testing::internal::GetCapturedStderr(),
            "t: error: out of memory\nt: error: internal error: boom\n"
            "t: error: internal error: unknown exception\n");
}

TEST(CliOutputs, OverwrittenInputFindsTheFirstOneInOrder) {
  const auto same = [](const std::string& a, const std::string& b) {
    return a == b || a == "./" + b || b == "./" + a;  // a stand-in for SamePath
  };
  const std::vector<hion::cli::NamedInput> inputs = {
      {"the config", "c.json"}, {"the --init weights", ""}, {"the checkpoint", "k.json"}};
  EXPECT_EQ(hion::cli::OverwrittenInput("out.json", inputs, same), nullptr);
  EXPECT_EQ(hion::cli::OverwrittenInput("", inputs, same), nullptr);  // an empty input is none
  const hion::cli::NamedInput* hit = hion::cli::OverwrittenInput("./k.json", inputs, same);
  ASSERT_NE(hit, nullptr);
  EXPECT_EQ(hit, &inputs[2]);
  EXPECT_EQ(hion::cli::OverwriteMessage("-o", "./k.json", *hit),
            "-o ./k.json would overwrite the checkpoint k.json");
}

TEST(CliOutputs, CheckOutputsStopsAtTheFirstFailure) {
  std::vector<std::string> asked;
  const auto check = [&](const std::string& path, std::string* error) {
    asked.push_back(path);
    if (path == "bad") *error = "bad: is a directory";
    return path != "bad";
  };
  std::string error;
  EXPECT_TRUE(hion::cli::CheckOutputs({"a", "", "b"}, check, &error));
  EXPECT_EQ(asked, (std::vector<std::string>{"a", "b"}));  // empty paths are not outputs
  asked.clear();
  EXPECT_FALSE(hion::cli::CheckOutputs({"a", "bad", "c"}, check, &error));
  EXPECT_EQ(error, "bad: is a directory");
  EXPECT_EQ(asked, (std::vector<std::string>{"a", "bad"}));
}

TEST(CliSubstitute, ReplacesEveryOccurrence) {
  EXPECT_EQ(hion::cli::Substitute("{a}-{b}-{a}", {{"a", "x"}, {"b", "{a}"}}), "x-{a}-x");
  EXPECT_EQ(hion::cli::Substitute("{flag}", {{"flag", "{flag}"}}), "{flag}");  // no loop
}

}  // namespace
