// Tests of the code generator's library (codegen/, docs/codegen.md): hexadecimal literals,
// SHA-256, namespace names, and the F_u graphs recorded from the systems.
//
// Oracles: strtod/strtof for the hexadecimal literals; FIPS 180-4 test vectors for SHA-256; the
// systems' own Control<double>() for the recorded F_u graphs, evaluated by an interpreter
// written here.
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

#include "exotic_systems.h"
#include "hion/codegen/expression.h"
#include "hion/codegen/generator.h"
#include "hion/systems/damped_pendulum.h"
#include "hion/systems/double_integrator.h"
#include "hion/systems/van_der_pol.h"

#include "codegen_support.h"

namespace hion {
namespace {  // the names of codegen_support.h, unqualified

// ---------------------------------------------------------------------------------------------
// The library: literals, hashes, names, the recorded F_u.

std::uint64_t Bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

TEST(HexFloat, KnownLiterals) {
  EXPECT_EQ(codegen::HexFloat(3.0), "0x1.8p+1");
  EXPECT_EQ(codegen::HexFloat(1.0), "0x1p+0");
  EXPECT_EQ(codegen::HexFloat(0.1), "0x1.999999999999ap-4");
  EXPECT_EQ(codegen::HexFloat(-0.0), "-0x0p+0");
  EXPECT_EQ(codegen::HexFloat(0.0), "0x0p+0");
  EXPECT_EQ(codegen::HexFloat(5e-324), "0x0.0000000000001p-1022");
  EXPECT_EQ(codegen::HexFloat(DBL_MAX), "0x1.fffffffffffffp+1023");
  EXPECT_EQ(codegen::HexFloat(DBL_MIN), "0x1p-1022");
  EXPECT_EQ(codegen::HexFloat(-0.5), "-0x1p-1");
}

TEST(HexFloat, RoundTripsEveryDoubleAndFloatExactly) {
  std::mt19937_64 engine(5);
  for (int i = 0; i < 200000; ++i) {
    std::uint64_t bits = engine();
    if (i % 4 == 0) bits &= 0x800fffffffffffffULL;  // subnormals too
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isfinite(v)) continue;
    const std::string text = codegen::HexFloat(v);
    ASSERT_EQ(Bits(std::strtod(text.c_str(), nullptr)), Bits(v)) << text;
    // A float, written through its double value (as the generator does after rounding once).
    const float f = static_cast<float>(v);
    if (!std::isfinite(f)) continue;
    const std::string ftext = codegen::HexFloat(static_cast<double>(f));
    const float back = std::strtof(ftext.c_str(), nullptr);
    ASSERT_EQ(std::memcmp(&back, &f, sizeof f), 0) << ftext;
  }
}

TEST(Sha256, Fips180Vectors) {
  EXPECT_EQ(codegen::Sha256Hex(""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(codegen::Sha256Hex("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(codegen::Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(codegen::Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Namespace, AcceptsIdentifiersAndNestedNames) {
  for (const char* ok : {"vdp", "a::b", "hion_controller", "A1", "x_", "foo::bar::baz2",
                         "hion::controllers"}) {
    std::string error;
    EXPECT_TRUE(codegen::ValidateNamespace(ok, &error)) << ok << ": " << error;
  }
}

TEST(Namespace, RejectsWhatCannotNameANamespace) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"foo;int x", "character ';'"},
      {"class", "'class' is a C++ keyword"},
      {"int", "keyword"},
      {"and", "keyword"},
      {"requires", "keyword"},
      {"1abc", "starts with a digit"},
      {"", "empty"},
      {"a::", "empty identifier"},
      {"::a", "empty identifier"},
      {"a:b", "character ':'"},
      {"a b", "character ' '"},
      {"a-b", "character '-'"},
      {"__x", "reserved"},
      {"a__b", "reserved"},
      {"_Foo", "reserved"},
      {"_foo", "starts with _"},
      {"std", "standard library"},
      {"std::x", "standard library"},
      {"hion", "the runtime's namespace"},
      {"caf\xc3\xa9", "byte 195"},
  };
  for (const auto& [name, why] : cases) {
    std::string error;
    EXPECT_FALSE(codegen::ValidateNamespace(name, &error)) << name;
    EXPECT_THAT(error, HasSubstr(why)) << name;
    EXPECT_THAT(error, HasSubstr("--namespace")) << name;
  }
}

// Evaluates a recorded graph in double: an interpreter independent of the emitted code.
double Interpret(const codegen::Tape& tape, int node, const std::vector<double>& inputs,
                 std::map<int, double>* memo) {
  using codegen::Op;
  if (const auto it = memo->find(node); it != memo->end()) return it->second;
  const codegen::Node& n = tape.node(node);
  const auto a = [&] { return Interpret(tape, n.a, inputs, memo); };
  const auto b = [&] { return Interpret(tape, n.b, inputs, memo); };
  double v = 0;
  switch (n.op) {
    case Op::kInput: v = inputs[static_cast<std::size_t>(n.n)]; break;
    case Op::kConstant: v = n.value; break;
    case Op::kNeg: v = -a(); break;
    case Op::kAdd: v = a() + b(); break;
    case Op::kSub: v = a() - b(); break;
    case Op::kMul: v = a() * b(); break;
    case Op::kDiv: v = a() / b(); break;
    case Op::kExp: v = std::exp(a()); break;
    case Op::kLog: v = std::log(a()); break;
    case Op::kSigmoid: v = 1 / (1 + std::exp(-a())); break;
    case Op::kTanh: v = std::tanh(a()); break;
    case Op::kSin: v = std::sin(a()); break;
    case Op::kCos: v = std::cos(a()); break;
    case Op::kPow: v = std::pow(a(), n.n); break;
  }
  (*memo)[node] = v;
  return v;
}

template <class System>
void ExpectRecordingMatchesControl(System system) {
  constexpr int P = System::kPrimitives, K = System::kOrder, M = System::kControls;
  const codegen::SystemModel model = codegen::DescribeSystem(system);
  EXPECT_EQ(model.name, System::kName);
  ASSERT_EQ(model.control.size(), static_cast<std::size_t>(M));
  // Folding: no operation whose operands are all constants survives.
  for (const codegen::Node& n : model.tape.nodes()) {
    if (n.op == codegen::Op::kInput || n.op == codegen::Op::kConstant) continue;
    const bool a_constant = model.tape.IsConstant(n.a);
    const bool b_constant = n.b < 0 || model.tape.IsConstant(n.b);
    EXPECT_FALSE(a_constant && b_constant) << System::kName;
  }
  std::mt19937_64 engine(3);
  std::uniform_real_distribution<double> uniform(-2, 2);
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<double> inputs;
    const double t = uniform(engine) + 2;
    inputs.push_back(t);
    DerivativeVector<double, P, K> xbar;
    for (int j = 0; j < P * (K + 1); ++j) inputs.push_back(xbar[j] = uniform(engine));
    const auto u = system.Control(t, xbar);
    std::map<int, double> memo;
    for (int c = 0; c < M; ++c) {
      const double recorded = Interpret(model.tape, model.control[static_cast<std::size_t>(c)],
                                        inputs, &memo);
      EXPECT_NEAR(recorded, u[c], 1e-12 * (1 + std::abs(u[c]))) << System::kName;
    }
  }
}

TEST(Recording, TheRecordedFuIsTheSystemsControl) {
  DampedPendulum pendulum;
  pendulum.mass = 1.5;
  VanDerPol vdp;
  vdp.mu = 1.3;
  ExpectRecordingMatchesControl(DoubleIntegrator{});
  ExpectRecordingMatchesControl(vdp);
  ExpectRecordingMatchesControl(pendulum);
  ExpectRecordingMatchesControl(codegen_test::JerkTestSystem{});
  ExpectRecordingMatchesControl(codegen_test::PlanarTestSystem{});
}

TEST(Recording, ConstantsFoldAndSharedSubexpressionsShareANode) {
  codegen::Tape tape;
  const codegen::Tape::Scope scope(&tape);
  const codegen::Expr x = codegen::Expr::Input(1);
  const codegen::Expr c = Constant<codegen::Expr>(2.0) * Constant<codegen::Expr>(3.0);
  ASSERT_TRUE(tape.IsConstant(c.node()));
  EXPECT_EQ(tape.node(c.node()).value, 6.0);
  EXPECT_EQ((x * c).node(), (x * c).node());
  EXPECT_EQ((x * Constant<codegen::Expr>(1)).node(), x.node());
  EXPECT_EQ((x + Constant<codegen::Expr>(0)).node(), x.node());
  EXPECT_NE((x - x).node(), x.node());  // not simplified: NaN - NaN is NaN, not 0
}

}  // namespace
}  // namespace hion
