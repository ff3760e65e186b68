// Tests of hion-codegen's command line (codegen/, docs/codegen.md): the same input gives the same
// bytes (those hion_add_controller() wrote), one form per header, and every bad input refused
// without leaving a file behind.
//
// Oracles: the headers the build generated; the file system for the no-output-on-error promise.
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hion/codegen/generator.h"

#include "codegen_support.h"

namespace hion {
namespace {  // the names of codegen_support.h, unqualified

// ---------------------------------------------------------------------------------------------
// The command line: same bytes, and every bad input refused without leaving a file behind.

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct RunResult {
  int status = -1;
  std::string error;
};

class CodegenCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hion_codegen_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "out");
    fs::copy_file(kFixtures + "/di.json", dir_ / "di.json");
  }
  void TearDown() override { fs::remove_all(dir_); }

  RunResult Run(const std::vector<std::string>& args) {
    std::string command = Quote(HION_CODEGEN_EXE);
    for (const std::string& a : args) command += " " + Quote(a);
    const std::string err = (dir_ / "stderr.txt").string();
    command += " 2>" + Quote(err) + " >/dev/null";
    RunResult r;
    const int raw = std::system(command.c_str());
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.error = ReadText(err);
    fs::remove(err);
    return r;
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::string Out() const { return (dir_ / "out" / "controller.hpp").string(); }
  std::vector<std::string> OutFiles() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_ / "out")) names.push_back(e.path().filename());
    return names;
  }
  void Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
  }
  // Expects failure with `why` in the one-line message and nothing in out/.
  void ExpectRefused(const std::vector<std::string>& args, const std::string& why) {
    const RunResult r = Run(args);
    std::string all;
    for (const auto& a : args) all += a + " ";
    EXPECT_NE(r.status, 0) << all;
    EXPECT_THAT(r.error, HasSubstr("hion-codegen: error: ")) << all;
    EXPECT_THAT(r.error, HasSubstr(why)) << all;
    EXPECT_TRUE(OutFiles().empty()) << all << ": left " << ::testing::PrintToString(OutFiles());
  }

  fs::path dir_;
};

TEST_F(CodegenCli, SameInputGivesTheSameBytesAndTheBuildsHeader) {
  fs::create_directories(dir_ / "a");
  fs::create_directories(dir_ / "b");
  fs::copy_file(Path("di.json"), dir_ / "a" / "di.json");
  fs::copy_file(Path("di.json"), dir_ / "b" / "di.json");
  const std::vector<std::string> flags = {"--namespace", "cg_di_k2", "--target",
                                          HION_CODEGEN_TARGET_FORM};
  auto args = flags;
  args.insert(args.begin(), {Path("a/di.json"), "-o", Path("a/one.hpp")});
  ASSERT_EQ(Run(args).status, 0);
  args = flags;
  args.insert(args.begin(), {Path("b/di.json"), "-o", Path("b/two.hpp")});
  ASSERT_EQ(Run(args).status, 0);
  const std::string one = ReadText(Path("a/one.hpp")), two = ReadText(Path("b/two.hpp"));
  EXPECT_FALSE(one.empty());
  EXPECT_EQ(one, two);
  // hion_add_controller(cg_di_k2 WEIGHTS .../di.json) ran the same command.
  EXPECT_EQ(one, ReadText(HION_CODEGEN_DI_K2_HEADER));
  // Flags in --flag=value form are the same flags.
  ASSERT_EQ(Run({Path("a/di.json"), "--output=" + Path("a/three.hpp"), "--namespace=cg_di_k2",
                 std::string("--target=") + HION_CODEGEN_TARGET_FORM}).status, 0);
  EXPECT_EQ(ReadText(Path("a/three.hpp")), one);
  // Without --target, the host form; and hion_add_controller() without TARGET_FORM in a host
  // build ran the same command.
  ASSERT_EQ(Run({Path("a/di.json"), "-o", Path("a/default.hpp"), "--namespace", "cg_di_k2"}).status, 0);
  ASSERT_EQ(Run({Path("a/di.json"), "-o", Path("a/host.hpp"), "--namespace", "cg_di_k2",
                 "--target", "host"}).status, 0);
  EXPECT_EQ(ReadText(Path("a/default.hpp")), ReadText(Path("a/host.hpp")));
  EXPECT_EQ(ReadText(Path("a/default.hpp")), ReadText(HION_CODEGEN_DI_K2_DEFAULT_FORM_HEADER));
  ASSERT_EQ(Run({Path("a/di.json"), "-o", Path("a/f.hpp"), "--scalar=float", "--derivatives=3",
                 "--costate", "--namespace=a::b"}).status, 0);
  EXPECT_THAT(ReadText(Path("a/f.hpp")), HasSubstr("namespace a::b {"));
}

// One form per header: the other form's code and weights are absent, and no macro can switch
// anything (the only preprocessor lines are the include guard and the includes). Nor does the
// text cite test tooling.
TEST_F(CodegenCli, AHeaderHoldsOneFormOnly) {
  for (const char* scalar : {"float", "double"}) {
    std::map<std::string, std::string> text;
    for (const char* form : {"host", "cortex-m"}) {
      const std::string out = Path(std::string("out-") + form + "-" + scalar + ".hpp");
      ASSERT_EQ(Run({Path("di.json"), "-o", out, "--scalar", scalar, "--derivatives", "3",
                     "--costate", "--target", form}).status, 0);
      text[form] = ReadText(out);
      fs::remove(out);
    }
    const std::string& host = text["host"];
    const std::string& cortex_m = text["cortex-m"];
    SCOPED_TRACE(scalar);
    for (const std::string* t : {&host, &cortex_m}) {
      EXPECT_THAT(*t, Not(HasSubstr("HION_CODEGEN_BLOCKED_LAYERS")));
      EXPECT_THAT(*t, Not(HasSubstr("__ARM_ARCH")));
      std::istringstream lines(*t);
      int conditionals = 0;
      for (std::string line; std::getline(lines, line);)
        if (line.rfind("#if", 0) == 0 || line.rfind("#else", 0) == 0 || line.rfind("#elif", 0) == 0)
          ++conditionals;
      EXPECT_EQ(conditionals, 1);  // #ifndef HION_GENERATED_..._HPP_
      const std::regex tooling("\\b(tests?|ctest|gtest|bench\\w*|fuzz\\w*|callgrind|valgrind|qemu|sanitizers?)\\b",
                               std::regex::icase);
      EXPECT_FALSE(std::regex_search(*t, tooling));
    }
    // The host form: transposed weights, column loops; no row-major weights, no blocked rows.
    EXPECT_THAT(host, HasSubstr("// Layer form: host"));
    EXPECT_THAT(host, HasSubstr("--target host"));
    EXPECT_THAT(host, HasSubstr("inline constexpr Scalar kStateW0T["));
    EXPECT_THAT(host, HasSubstr("LinearColumns<"));
    EXPECT_THAT(host, Not(HasSubstr("inline constexpr Scalar kStateW0[")));
    EXPECT_THAT(host, Not(HasSubstr("inline constexpr Scalar kCostateW0[")));
    EXPECT_THAT(host, Not(HasSubstr("LinearTimeInput<")));
    EXPECT_THAT(host, Not(HasSubstr("Store&& store")));
    EXPECT_THAT(host, Not(HasSubstr("kExp2Negative")));
    // The cortex-m form: row-major weights, blocked rows; nothing of the host form.
    EXPECT_THAT(cortex_m, HasSubstr("// Layer form: cortex-m"));
    EXPECT_THAT(cortex_m, HasSubstr("--target cortex-m"));
    EXPECT_THAT(cortex_m, HasSubstr("inline constexpr Scalar kStateW0["));
    EXPECT_THAT(cortex_m, HasSubstr("LinearTimeInput<"));
    EXPECT_THAT(cortex_m, Not(HasSubstr("W0T[")));
    EXPECT_THAT(cortex_m, Not(HasSubstr("LinearColumns")));
    EXPECT_THAT(cortex_m, Not(HasSubstr("alignas(16)")));
    EXPECT_THAT(cortex_m, Not(HasSubstr("BitsOf")));
    if (std::string(scalar) == "float") {
      EXPECT_THAT(cortex_m, HasSubstr("kExp2Negative"));
    }
  }
}

TEST_F(CodegenCli, RefusesBadWeightsFiles) {
  const std::string good = ReadText(Path("di.json"));
  Write("malformed.json", "{\"format\": \"hion-weights\", \"version\": 1,,}");
  Write("truncated.json", good.substr(0, good.size() / 2));
  Write("empty.json", "");
  nlohmann::json j = nlohmann::json::parse(good);
  j["state_generator"]["params"].erase(0);
  Write("shape.json", j.dump());
  j = nlohmann::json::parse(good);
  j["costate_generator"]["params"][3] = 12345.678;
  std::string text = j.dump();
  text.replace(text.find("12345.678"), 9, "1e999");
  Write("nonfinite.json", text);
  j = nlohmann::json::parse(good);
  j["problem"]["system"] = "foo";
  j["provenance"]["config"]["problem"]["system"] = "foo";
  Write("system.json", j.dump());
  j = nlohmann::json::parse(good);
  j["problem"]["invariant"] = {true, false};
  Write("mask.json", j.dump());
  j = nlohmann::json::parse(good)["provenance"]["config"];
  Write("config.json", j.dump());
  fs::create_directories(dir_ / "adir");

  ExpectRefused({Path("malformed.json"), "-o", Out()}, "not valid JSON");
  ExpectRefused({Path("truncated.json"), "-o", Out()}, "not valid JSON");
  ExpectRefused({Path("empty.json"), "-o", Out()}, "not valid JSON");
  ExpectRefused({Path("shape.json"), "-o", Out()}, "state_generator.params: expected 1161 numbers");
  ExpectRefused({Path("nonfinite.json"), "-o", Out()}, "number out of range");
  ExpectRefused({Path("system.json"), "-o", Out()}, "unknown system \"foo\"");
  ExpectRefused({Path("mask.json"), "-o", Out()}, "problem.invariant");
  ExpectRefused({Path("config.json"), "-o", Out()}, "expected \"hion-weights\"");
  ExpectRefused({Path("missing.json"), "-o", Out()}, "missing.json: cannot open");
  ExpectRefused({Path("adir"), "-o", Out()}, "is a directory");
  for (const char* name : {"malformed.json", "shape.json", "system.json"})
    EXPECT_THAT(Run({Path(name), "-o", Out()}).error, HasSubstr(name));  // names the file
}

TEST_F(CodegenCli, RefusesBadFlags) {
  const std::string in = Path("di.json");
  ExpectRefused({in, "-o", Out(), "--scalar", "half"}, "--scalar: expected float or double; found 'half'");
  ExpectRefused({in, "-o", Out(), "--scalar"}, "--scalar: missing");
  ExpectRefused({in, "-o", Out(), "--namespace", "foo;int x"}, "character ';'");
  ExpectRefused({in, "-o", Out(), "--namespace", "class"}, "'class' is a C++ keyword");
  ExpectRefused({in, "-o", Out(), "--namespace", "9lives"}, "starts with a digit");
  ExpectRefused({in, "-o", Out(), "--namespace", ""}, "--namespace: the name is empty");
  ExpectRefused({in, "-o", Out(), "--namespace", "a::"}, "empty identifier");
  ExpectRefused({in, "-o", Out(), "--derivatives", "x"}, "--derivatives: expected an integer");
  ExpectRefused({in, "-o", Out(), "--derivatives", "2.5"}, "--derivatives: expected an integer");
  ExpectRefused({in, "-o", Out(), "--derivatives", "-1"}, "--derivatives: expected an integer");
  ExpectRefused({in, "-o", Out(), "--derivatives", "9"}, "found '9'");
  ExpectRefused({in, "-o", Out(), "--derivatives", "1"},
                "--derivatives: expected an integer in [2, 8] for double_integrator");
  ExpectRefused({in, "-o", Out(), "--frobnicate"}, "unknown option '--frobnicate'");
  ExpectRefused({in, "-o", Out(), "--costate=yes"}, "--costate takes no value");
  ExpectRefused({in, "-o", Out(), "--costate", "--costate"}, "--costate: given twice");
  ExpectRefused({in, "-o", Out(), "--target", "arm"}, "--target: expected host or cortex-m; found 'arm'");
  ExpectRefused({in, "-o", Out(), "--target"}, "--target: missing");
  ExpectRefused({in, "-o", Out(), "--target", "host", "--target=host"}, "--target: given twice");
  ExpectRefused({in, "-o", Out(), "-o", Out()}, "given twice");
  ExpectRefused({in}, "no output header given");
  ExpectRefused({"-o", Out()}, "no weights file given");
  ExpectRefused({in, in, "-o", Out()}, "more than one weights file");
  ExpectRefused({in, "-o"}, "-o: missing");
  ExpectRefused({in, "-o", Path("out/no/such/dir/x.hpp")}, "cannot create a temporary file");
  ExpectRefused({in, "-o", in}, "is the weights file itself");
  EXPECT_EQ(ReadText(in), ReadText(kFixtures + "/di.json"));
}

TEST_F(CodegenCli, AFailedRunLeavesAnExistingHeaderUntouched) {
  Write("out/controller.hpp", "old");
  const RunResult r = Run({Path("di.json"), "-o", Out(), "--namespace", "class"});
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(ReadText(Out()), "old");
  Write("bad.json", "{");
  EXPECT_NE(Run({Path("bad.json"), "-o", Out()}).status, 0);
  EXPECT_EQ(ReadText(Out()), "old");
  EXPECT_EQ(OutFiles(), std::vector<std::string>{"controller.hpp"});
  // And a good run replaces it.
  EXPECT_EQ(Run({Path("di.json"), "-o", Out()}).status, 0);
  EXPECT_THAT(ReadText(Out()), HasSubstr("namespace hion_controller {"));
}

TEST_F(CodegenCli, HelpAndUsage) {
  const RunResult r = Run({"--help"});
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(Run({}).status, 2);
}

}  // namespace
}  // namespace hion
