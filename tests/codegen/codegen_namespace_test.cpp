// Issue #14 class 7: the names `hion-codegen --namespace` refuses, each class with a message
// naming the problem (codegen_namespace_compile.cmake shows that the accepted classes compile
// and that the names refused here break a header; namespace_globals_test.py that every name the
// compilers show to break one is refused).
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hion/codegen/generator.h"

namespace {

using ::testing::HasSubstr;

std::string Refusal(const std::string& name) {
  std::string error;
  if (hion::codegen::ValidateNamespace(name, &error)) return "<accepted>";
  return error;
}

TEST(NamespaceName, RefusesMacrosOfTheStandardLibraryAndTheCompiler) {
  for (const char* name : {"NULL", "NAN", "INFINITY", "HUGE_VAL", "EOF", "BUFSIZ", "assert",
                           "errno", "offsetof", "stdin", "stdout", "EXIT_SUCCESS", "RAND_MAX",
                           "CHAR_BIT", "INT_MAX", "SIZE_MAX", "isnan", "math_errhandling",
                           "linux", "unix", "a::NULL", "ctrl::EOF"}) {
    EXPECT_THAT(Refusal(name), HasSubstr("is a macro of the standard library or the compiler"))
        << name;
  }
}

TEST(NamespaceName, RefusesTheFamiliesReservedForMacros) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"M_PI", "M_ (macros"},       {"M_E", "M_ (macros"},    {"M_SQRT2", "M_ (macros"},
      {"EDOM", "E followed by"},    {"E2BIG", "E followed by"}, {"SIGINT", "SIG and a capital"},
      {"SIG_DFL", "SIG_"},          {"PRId64", "PRI or SCN"}, {"SCNx32", "PRI or SCN"},
      {"INT32_MAX", "INT or UINT"}, {"UINT64_C", "INT or UINT"}, {"FLT_MAX", "FLT_"},
      {"DBL_EPSILON", "DBL_"},      {"FE_ALL_EXCEPT", "FE_"},  {"LC_ALL", "LC_"},
      {"HION_GENERATED_CTRL", "include guards"},
  };
  for (const auto& [name, why] : cases) {
    const std::string error = Refusal(name);
    EXPECT_THAT(error, HasSubstr("reserved for macros")) << name;
    EXPECT_THAT(error, HasSubstr(why)) << name;
  }
}

TEST(NamespaceName, RefusesCLibraryNamesAtGlobalScopeOnly) {
  for (const char* name : {"exp", "expf", "sqrtl", "sin", "fabs", "size_t", "uint8_t",
                           "int_fast32_t", "memcpy", "strlen", "abs", "exp::ctrl"}) {
    EXPECT_THAT(Refusal(name), HasSubstr("a function or type the C library declares at global"))
        << name;
  }
  for (const char* name : {"ctrl::exp", "a::size_t", "Exp", "memcpy_x"})
    EXPECT_EQ(Refusal(name), "<accepted>") << name;
}

// Issue #27: `--namespace main` was accepted and broke every program including the header; so
// did the C library's other global names (namespace_globals_test.py finds them all with the
// compilers). Each rule here: main, std + digits, the C library's names with their variants.
TEST(NamespaceName, RefusesWhatEveryProgramOrTheCLibraryHoldsAtGlobalScope) {
  EXPECT_THAT(Refusal("main"), HasSubstr("'main' is the program's own function at global scope"));
  EXPECT_THAT(Refusal("main::ctrl"), HasSubstr("'main' is the program's own function"));
  EXPECT_THAT(Refusal("std2"), HasSubstr("reserved for the standard library"));
  EXPECT_THAT(Refusal("std17"), HasSubstr("reserved for the standard library"));
  for (const char* name : {"system", "exit", "random", "select", "index", "free", "malloc",
                           "timespec", "uint", "strtok_r", "strcoll_l", "expf128", "lgammaf_r",
                           "f32addf64", "daddl", "pid_t", "state_t", "pthread_x", "getenv"}) {
    EXPECT_THAT(Refusal(name), HasSubstr("a function or type the C library declares at global"))
        << name;
  }
  for (const char* name : {"WNOHANG", "BIG_ENDIAN", "FD_SETSIZE", "FP_INT_UPWARD", "SNANF",
                           "HUGE_VAL_F32", "INT8_WIDTH", "SIZE_WIDTH"})
    EXPECT_NE(Refusal(name), "<accepted>") << name;
  for (const char* name : {"ctrl::main", "mains", "std_x", "stdx", "a::system", "systems",
                           "randomised", "controller", "tools", "stream", "memory", "state"})
    EXPECT_EQ(Refusal(name), "<accepted>") << name;
}

TEST(NamespaceName, RefusesTheGeneratedHeadersOwnNames) {
  for (const char* name : {"Scalar", "ctrl::Output", "Evaluate", "a::detail", "kStates",
                           "ctrl::kHorizon", "Distribution"}) {
    EXPECT_THAT(Refusal(name), HasSubstr("is a name the generated header declares")) << name;
  }
  EXPECT_EQ(Refusal("kalman"), "<accepted>");  // k and a lower-case letter: not a k-constant
}

TEST(NamespaceName, RefusesStdAtAnyLevelAndTheRuntimesNames) {
  EXPECT_THAT(Refusal("a::std"), HasSubstr("'std' is the standard library's namespace"));
  EXPECT_THAT(Refusal("std"), HasSubstr("standard library"));
  EXPECT_THAT(Refusal("hion"), HasSubstr("the runtime's namespace"));
  EXPECT_NE(Refusal("hion::kStatusOk"), "<accepted>");  // refused as a k-constant first
  for (const char* name : {"hion::RecedingController", "hion::AllFinite", "hion::internal",
                           "hion::model", "hion::codegen::x", "hion::hion"}) {
    EXPECT_THAT(Refusal(name), HasSubstr("could be a name of the runtime or of Hion's libraries"))
        << name;
  }
  for (const char* name : {"hion::controllers", "hion::vdp_2", "a::hion", "hion_ctrl"})
    EXPECT_EQ(Refusal(name), "<accepted>") << name;
}

TEST(NamespaceName, BoundsNestingAndLength) {
  std::string sixteen = "a";
  for (int i = 1; i < 16; ++i) sixteen += "::a";
  EXPECT_EQ(Refusal(sixteen), "<accepted>");
  EXPECT_THAT(Refusal(sixteen + "::a"), HasSubstr("nests more than 16 namespaces"));
  std::string deep = "a";
  for (int i = 1; i < 100000; ++i) deep += "::a";  // answered without splitting it all
  EXPECT_THAT(Refusal(deep), HasSubstr("nests more than 16 namespaces"));
  EXPECT_EQ(Refusal(std::string(63, 'x')), "<accepted>");
  EXPECT_THAT(Refusal(std::string(64, 'x')), HasSubstr("at most 63 per identifier"));
  std::string long_name = std::string(60, 'a');
  for (int i = 0; i < 4; ++i) long_name += "::" + std::string(60, 'b');
  EXPECT_THAT(Refusal(long_name), HasSubstr("at most 255"));
}

TEST(NamespaceName, StillRefusesKeywordsAndReservedIdentifiers) {
  EXPECT_THAT(Refusal("app::class"), HasSubstr("'class' is a C++ keyword"));
  EXPECT_THAT(Refusal("_Foo"), HasSubstr("reserved for the implementation"));
  EXPECT_THAT(Refusal("a__b"), HasSubstr("reserved for the implementation"));
  EXPECT_EQ(Refusal("ctrl"), "<accepted>");
}

}  // namespace
