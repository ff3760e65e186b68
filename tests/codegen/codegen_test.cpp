// Tests of the code generator (codegen/, docs/codegen.md).
//
// Oracles: the runtime's template T-mano model (hion::TMano, the same templates the trainer
// differentiates) evaluated on the same weights file for every output and derivative of every
// generated header; the file itself for the metadata; strtod/strtof for the hexadecimal
// literals; FIPS 180-4 test vectors for SHA-256; the systems' own Control<double>() for the
// recorded F_u graphs; the file system for the CLI's no-output-on-error promise.
//
// The generated headers are made at build time by hion_add_controller() (tests/codegen/
// CMakeLists.txt) from random-weight files written by the trainer's SaveWeightsFile, and for
// the two test-only systems of codegen/exotic_systems.h through the library API.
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

// The generated headers under test.
#include "cg_di_k2.hpp"
#include "cg_di_k3_costate_f.hpp"
#include "cg_di_k4_costate.hpp"
#include "cg_jerk_k3_costate_f.hpp"
#include "cg_jerk_k5_costate.hpp"
#include "cg_pend_k2_costate.hpp"
#include "cg_pend_k2_f.hpp"
#include "cg_pend_k5.hpp"
#include "cg_planar_k2_costate_f.hpp"
#include "cg_planar_k3_costate.hpp"
#include "cg_vdp_k2_costate.hpp"
#include "cg_vdp_k2_costate_f.hpp"
#include "vdp_k3.h"
#if __has_include("cg_shipped_vdp_compare.hpp")
#include "cg_shipped_vdp_compare.hpp"
#include "cg_shipped_vdp_compare_f.hpp"
#define HION_CODEGEN_HAVE_SHIPPED 1
#endif
#include "cg_jerk_k8_costate.hpp"

#include "exotic_systems.h"
#include "hion/codegen/expression.h"
#include "hion/codegen/generator.h"
#include "hion/receding_controller.h"
#include "hion/systems/damped_pendulum.h"
#include "hion/systems/double_integrator.h"
#include "hion/systems/van_der_pol.h"
#include "hion/tmano.h"
#include "hion/tmano_planner.h"
#include "hion/train/collocation.h"
#include "hion/model/formats.h"
#include "hion/model/systems.h"

namespace hion {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

const std::string kFixtures = HION_CODEGEN_FIXTURES;

model::WeightsFile LoadPath(const std::string& path) {
  model::WeightsFile w;
  std::string error;
  EXPECT_TRUE(model::LoadWeightsFile(path, &w, &error)) << error;
  return w;
}
model::WeightsFile Load(const std::string& name) { return LoadPath(kFixtures + "/" + name); }

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// ---------------------------------------------------------------------------------------------
// The cases: a generated header, its system and the weights it was made from.

// float_tolerance: the bar for a float header against the template model in double.
#define HION_CASE_TOL(Name, Namespace, System, R, source, float_tolerance) \
  struct Name {                                                            \
    using Gen = Namespace::Model;                                          \
    using Sys = System;                                                    \
    static constexpr int kR = R;                                           \
    static constexpr double kFloatTolerance = float_tolerance;             \
    static constexpr const char* kSource = source;                         \
    static model::WeightsFile Weights() {                                  \
      const std::string s = source;                                        \
      return s == "jerk"     ? codegen_test::JerkWeights()                 \
             : s == "planar" ? codegen_test::PlanarWeights()               \
             : s[0] == '/'   ? LoadPath(s)                                 \
                             : Load(s);                                    \
    }                                                                      \
  }
#define HION_CASE(Name, Namespace, System, R, source) \
  HION_CASE_TOL(Name, Namespace, System, R, source, 1e-5)

HION_CASE(DiK2, cg_di_k2, DoubleIntegrator, 1, "di.json");
HION_CASE(DiK4Costate, cg_di_k4_costate, DoubleIntegrator, 1, "di.json");
HION_CASE(VdpK2Costate, cg_vdp_k2_costate, VanDerPol, 1, "vdp.json");
HION_CASE(VdpK3, hion_test::vdp_k3, VanDerPol, 1, "vdp.json");
HION_CASE(PendK2Costate, cg_pend_k2_costate, DampedPendulum, 1, "pend.json");
HION_CASE(PendK5, cg_pend_k5, DampedPendulum, 1, "pend.json");
HION_CASE(JerkK5Costate, cg_jerk_k5_costate, codegen_test::JerkTestSystem, 1, "jerk");
HION_CASE(JerkK8Costate, cg_jerk_k8_costate, codegen_test::JerkTestSystem, 1, "jerk");
HION_CASE(PlanarK3Costate, cg_planar_k3_costate, codegen_test::PlanarTestSystem, 2, "planar");
HION_CASE(DiK3CostateFloat, cg_di_k3_costate_f, DoubleIntegrator, 1, "di.json");
HION_CASE(VdpK2CostateFloat, cg_vdp_k2_costate_f, VanDerPol, 1, "vdp.json");
HION_CASE(PendK2Float, cg_pend_k2_f, DampedPendulum, 1, "pend.json");
HION_CASE(JerkK3CostateFloat, cg_jerk_k3_costate_f, codegen_test::JerkTestSystem, 1, "jerk");
HION_CASE(PlanarK2CostateFloat, cg_planar_k2_costate_f, codegen_test::PlanarTestSystem, 2,
          "planar");
#ifdef HION_CODEGEN_HAVE_SHIPPED
HION_CASE(ShippedVdpCompare, cg_shipped_vdp_compare, VanDerPol, 1, HION_CODEGEN_SHIPPED);
// A trained network amplifies float rounding more than random weights do: the template model
// evaluated in float is itself 1.0e-5 off the double model there (the test prints both), so
// the bar is 3e-5 for this case; "no less accurate than the template in float" still holds.
HION_CASE_TOL(ShippedVdpCompareFloat, cg_shipped_vdp_compare_f, VanDerPol, 1,
              HION_CODEGEN_SHIPPED, 3e-5);
#define HION_SHIPPED_CASES , ShippedVdpCompare, ShippedVdpCompareFloat
#else
#define HION_SHIPPED_CASES
#endif

/// The template model of a weights file (dynamic widths, as the trainer builds it).
template <class Case>
struct Oracle {
  using System = typename Case::Sys;
  static constexpr int P = System::kPrimitives, N = System::kStates, R = Case::kR;
  using Model = TMano<System, R, Eigen::Dynamic>;

  explicit Oracle(const model::WeightsFile& w) {
    System system;
    model::ApplyConstants(w.problem.constants, &system);
    ReferencedStates<R> referenced;
    for (int j = 0; j < R; ++j) referenced[j] = w.problem.cost.referenced[static_cast<std::size_t>(j)];
    std::array<bool, P> invariant;
    for (int i = 0; i < P; ++i) invariant[i] = w.problem.invariant[static_cast<std::size_t>(i)];
    model.emplace(system, referenced,
                  typename Model::StateGenerator(w.state_network.width, w.state_network.depth,
                                                 w.state_network.blocks),
                  typename Model::CostateGenerator(w.costate_network.width,
                                                   w.costate_network.depth,
                                                   w.costate_network.blocks),
                  invariant);
    params = hion::model::FlatParams(w);
    params_float.assign(params.begin(), params.end());
    params_long.assign(params.begin(), params.end());
  }

  std::optional<Model> model;
  std::vector<double> params;
  std::vector<float> params_float;
  std::vector<long double> params_long;  ///< for the "exact" reference
};

/// Every output of one evaluation, flattened with names: the generated header's and the
/// oracle's, in the same order.
template <class Gen>
std::vector<std::pair<std::string, double>> Flatten(const typename Gen::Output& o) {
  std::vector<std::pair<std::string, double>> v;
  for (int i = 0; i < Gen::kStates; ++i) v.emplace_back("x[" + std::to_string(i) + "]", o.state[i]);
  for (int d = 0; d <= Gen::kDegree; ++d)
    for (int i = 0; i < Gen::kPrimitives; ++i)
      v.emplace_back("q" + std::to_string(i) + "^(" + std::to_string(d) + ")",
                     static_cast<double>(o.state_derivative[d][i]));
  for (int d = 0; d <= Gen::kControlDegree; ++d)
    for (int c = 0; c < Gen::kControls; ++c)
      v.emplace_back("u" + std::to_string(c) + "^(" + std::to_string(d) + ")",
                     static_cast<double>(o.control[d][c]));
  if constexpr (Gen::kWithCostate) {
    for (int d = 0; d <= Gen::kControlDegree; ++d)
      for (int i = 0; i < Gen::kStates; ++i)
        v.emplace_back("lambda" + std::to_string(i) + "^(" + std::to_string(d) + ")",
                       static_cast<double>(o.costate[d][i]));
  }
  return v;
}

template <class Gen, class Prediction>
std::vector<double> FlattenOracle(const Prediction& p) {
  std::vector<double> v;
  const auto x = p.State();
  for (int i = 0; i < Gen::kStates; ++i) v.push_back(static_cast<double>(x[i]));
  for (int d = 0; d <= Gen::kDegree; ++d)
    for (int i = 0; i < Gen::kPrimitives; ++i)
      v.push_back(static_cast<double>(p.primitive[i].derivative(d)));
  for (int d = 0; d <= Gen::kControlDegree; ++d)
    for (int c = 0; c < Gen::kControls; ++c)
      v.push_back(static_cast<double>(p.control[c].derivative(d)));
  if constexpr (Gen::kWithCostate) {
    for (int d = 0; d <= Gen::kControlDegree; ++d)
      for (int i = 0; i < Gen::kStates; ++i)
        v.push_back(static_cast<double>(p.costate[i].derivative(d)));
  }
  return v;
}

/// Worst error per output over many samples. The error of a value is |gen - ref| relative to
/// max(|ref|, floor) with floor = the RMS of that output over all samples (numpy's allclose
/// with atol = rtol x RMS): relative where the output has its usual size or more, absolute
/// (in units of its usual size) where it crosses zero, as there the outputs are differences
/// of larger terms and no two roundings agree to more than the terms' size allows.
struct ErrorTable {
  std::vector<std::string> names;
  std::vector<std::vector<std::pair<double, double>>> values;  // (gen, ref) per output

  void Add(const std::vector<std::pair<std::string, double>>& gen, const std::vector<double>& ref) {
    if (names.empty()) {
      for (const auto& g : gen) names.push_back(g.first);
      values.resize(gen.size());
    }
    for (std::size_t i = 0; i < gen.size(); ++i) values[i].emplace_back(gen[i].second, ref[i]);
  }

  struct Row {
    std::string name;
    double rms = 0, max_abs = 0, max_rel = 0, max_floored = 0;
  };
  std::vector<Row> Rows() const {
    std::vector<Row> rows;
    for (std::size_t i = 0; i < names.size(); ++i) {
      Row row;
      row.name = names[i];
      double sum = 0;
      for (const auto& [g, r] : values[i]) sum += r * r;
      row.rms = std::sqrt(sum / static_cast<double>(values[i].size()));
      const double floor = std::max(row.rms, 1e-300);
      for (const auto& [g, r] : values[i]) {
        const double e = std::abs(g - r);
        if (!(e <= row.max_abs)) row.max_abs = e;  // also catches NaN
        row.max_rel = std::max(row.max_rel, e / std::max(std::abs(r), 1e-300));
        const double f = e / std::max(std::abs(r), floor);
        if (!(f <= row.max_floored)) row.max_floored = f;
      }
      rows.push_back(row);
    }
    return rows;
  }
  double Worst() const {
    double w = 0;
    for (const Row& r : Rows())
      if (!(r.max_floored <= w)) w = r.max_floored;
    return w;
  }
  double MaxAbs(std::size_t i) const { return Rows()[i].max_abs; }
  std::string Describe() const {
    std::ostringstream s;
    s.precision(3);
    for (const Row& r : Rows())
      s << "  " << r.name << ": rms " << r.rms << ", max |err| " << r.max_abs
        << ", max |err|/max(|ref|, rms) " << r.max_floored << " (pure relative " << r.max_rel
        << ")\n";
    return s.str();
  }
};

template <class Case>
class GeneratedModelTest : public ::testing::Test {
 protected:
  using Gen = typename Case::Gen;
  using Scalar = typename Gen::Scalar;
  static constexpr bool kFloat = std::is_same_v<Scalar, float>;
  static constexpr int N = Gen::kStates, R = Gen::kReferenced;

  GeneratedModelTest() : weights_(Case::Weights()), oracle_(weights_) {}

  model::WeightsFile weights_;
  Oracle<Case> oracle_;
};

struct CaseNames {
  template <class Case>
  static std::string GetName(int) {
    std::string s = Case::kSource;
    if (s[0] == '/') s = "shipped_" + s.substr(s.find_last_of('/') + 1);
    std::replace(s.begin(), s.end(), '.', '_');
    std::replace(s.begin(), s.end(), '-', '_');
    return s + "_K" + std::to_string(Case::Gen::kDegree) +
           (Case::Gen::kWithCostate ? "_costate" : "") +
           (std::is_same_v<typename Case::Gen::Scalar, float> ? "_float" : "_double");
  }
};

using Cases = ::testing::Types<DiK2, DiK4Costate, VdpK2Costate, VdpK3, PendK2Costate, PendK5,
                               JerkK5Costate, JerkK8Costate, PlanarK3Costate, DiK3CostateFloat,
                               VdpK2CostateFloat, PendK2Float, JerkK3CostateFloat,
                               PlanarK2CostateFloat HION_SHIPPED_CASES>;
TYPED_TEST_SUITE(GeneratedModelTest, Cases, CaseNames);

// The bar: 10,000 inputs from the training distribution; every output and derivative
// within 1e-12 (double) or 1e-5 (float) of the template model in double.
TYPED_TEST(GeneratedModelTest, MatchesTheTemplateModelOverTheTrainingDistribution) {
  using Gen = typename TestFixture::Gen;
  using Scalar = typename TestFixture::Scalar;
  constexpr int N = TestFixture::N, R = TestFixture::R;
  constexpr bool kFloat = TestFixture::kFloat;
  const auto points = train::DrawCollocationPoints<N, R>(this->weights_.problem, 10000, 2024);
  // against_double: the bar. truth_gen / truth_template: the generated model and the template
  // model in the same scalar type, each against the template model in long double (64-bit
  // mantissa), so that the generated code is shown to be no less accurate than the template.
  ErrorTable against_double, against_float, truth_gen, truth_template;
  for (const auto& point : points) {
    // The generated model's inputs, and the same values in double for the oracle (so that a
    // float model is not charged for rounding its inputs).
    Scalar x_o[N], x_r[R];
    StateVector<double, N> xo;
    ReferenceVector<double, R> xr;
    StateVector<long double, N> xl;
    ReferenceVector<long double, R> rl;
    for (int i = 0; i < N; ++i) xl[i] = xo[i] = static_cast<double>(x_o[i] = static_cast<Scalar>(point.x_o[i]));
    for (int j = 0; j < R; ++j) rl[j] = xr[j] = static_cast<double>(x_r[j] = static_cast<Scalar>(point.x_r[j]));
    const Scalar t = static_cast<Scalar>(point.t_hat);
    typename Gen::Output out;
    Gen::Evaluate(t, x_o, x_r, &out);
    const auto gen = Flatten<Gen>(out);
    const auto& model = *this->oracle_.model;
    const auto ref = FlattenOracle<Gen>(model.template Evaluate<Gen::kDegree, Gen::kWithCostate>(
        this->oracle_.params.data(), static_cast<double>(t), xo, xr));
    against_double.Add(gen, ref);
    const auto truth = FlattenOracle<Gen>(model.template Evaluate<Gen::kDegree, Gen::kWithCostate>(
        this->oracle_.params_long.data(), static_cast<long double>(t), xl, rl));
    truth_gen.Add(gen, truth);
    std::vector<std::pair<std::string, double>> same_type;
    if constexpr (kFloat) {
      StateVector<float, N> xf;
      ReferenceVector<float, R> rf;
      for (int i = 0; i < N; ++i) xf[i] = x_o[i];
      for (int j = 0; j < R; ++j) rf[j] = x_r[j];
      const auto ref_float = FlattenOracle<Gen>(model.template Evaluate<Gen::kDegree, Gen::kWithCostate>(
          this->oracle_.params_float.data(), t, xf, rf));
      against_float.Add(gen, ref_float);
      for (std::size_t i = 0; i < gen.size(); ++i) same_type.emplace_back(gen[i].first, ref_float[i]);
    } else {
      for (std::size_t i = 0; i < gen.size(); ++i) same_type.emplace_back(gen[i].first, ref[i]);
    }
    truth_template.Add(same_type, truth);
  }
  const double tolerance = kFloat ? TypeParam::kFloatTolerance : 1e-12;
  std::printf("[ %s vs template in double ] worst %.3g; against long double: generated %.3g, "
              "template in %s %.3g\n",
              kFloat ? "float" : "double", against_double.Worst(), truth_gen.Worst(),
              kFloat ? "float" : "double", truth_template.Worst());
  EXPECT_LE(against_double.Worst(), tolerance) << against_double.Describe();
  if constexpr (kFloat) {
    // Same arithmetic type on both sides: only the order of operations differs.
    EXPECT_LE(against_float.Worst(), tolerance) << against_float.Describe();
  }
  // No less accurate than the template model in the same type (per output, with slack for the
  // luck of rounding).
  const auto gen_rows = truth_gen.Rows(), template_rows = truth_template.Rows();
  for (std::size_t i = 0; i < gen_rows.size(); ++i) {
    const double eps = kFloat ? 0x1p-24 : 0x1p-53;
    EXPECT_LE(gen_rows[i].max_abs, 3 * template_rows[i].max_abs + 8 * eps * gen_rows[i].rms)
        << gen_rows[i].name << "\n generated:\n" << truth_gen.Describe() << " template:\n"
        << truth_template.Describe();
  }
}

// The Taylor operator makes x_h(0) = x_o (and q^(d)(0) = x_o's d-th derivative part) exact for
// any weights; the generated code must keep that bit for bit.
TYPED_TEST(GeneratedModelTest, InitialConditionHoldsExactly) {
  using Gen = typename TestFixture::Gen;
  using Scalar = typename TestFixture::Scalar;
  constexpr int N = TestFixture::N, R = TestFixture::R;
  const auto points = train::DrawCollocationPoints<N, R>(this->weights_.problem, 200, 7);
  for (const auto& point : points) {
    Scalar x_o[N], x_r[R];
    for (int i = 0; i < N; ++i) x_o[i] = static_cast<Scalar>(point.x_o[i]);
    for (int j = 0; j < R; ++j) x_r[j] = static_cast<Scalar>(point.x_r[j]);
    typename Gen::Output out;
    Gen::Evaluate(Scalar(0), x_o, x_r, &out);
    for (int i = 0; i < N; ++i) ASSERT_EQ(out.state[i], x_o[i]) << "state " << i;
    for (int d = 0; d < Gen::kOrder; ++d)
      for (int i = 0; i < Gen::kPrimitives; ++i)
        ASSERT_EQ(out.state_derivative[d][i], x_o[d * Gen::kPrimitives + i]);
  }
}

TYPED_TEST(GeneratedModelTest, MetadataDescribesTheWeightsFile) {
  using Case = TypeParam;
  using Gen = typename TestFixture::Gen;
  using Scalar = typename TestFixture::Scalar;
  using System = typename Case::Sys;
  const model::ProblemSpec& problem = this->weights_.problem;
  // The generated namespace's metadata, reached through the Model's namespace-level peers.
  EXPECT_EQ(Gen::kPrimitives, System::kPrimitives);
  EXPECT_EQ(Gen::kOrder, System::kOrder);
  EXPECT_EQ(Gen::kStates, System::kStates);
  EXPECT_EQ(Gen::kControls, System::kControls);
  EXPECT_EQ(Gen::kReferenced, Case::kR);
  EXPECT_EQ(Gen::kControlDegree, Gen::kDegree - Gen::kOrder);
  EXPECT_EQ(Gen{}.Horizon(), static_cast<Scalar>(problem.horizon));
}

// Model::Plan (the RecedingController interface) gives Evaluate's x_h and u_h.
TYPED_TEST(GeneratedModelTest, PlanGivesTheStateAndControlOfEvaluate) {
  using Gen = typename TestFixture::Gen;
  using Scalar = typename TestFixture::Scalar;
  constexpr int N = TestFixture::N, R = TestFixture::R;
  std::array<Scalar, N> x_o{};
  std::array<Scalar, R> x_r{};
  for (int i = 0; i < N; ++i) x_o[static_cast<std::size_t>(i)] = static_cast<Scalar>(0.5 * i - 1);
  x_r[0] = Scalar(0.75);
  std::array<Scalar, N> x_h{};
  std::array<Scalar, Gen::kControls> u_h{};
  const Gen model{};
  model.Plan(Scalar(0.3), x_o, x_r, &x_h, &u_h);
  typename Gen::Output out;
  Gen::Evaluate(Scalar(0.3), x_o.data(), x_r.data(), &out);
  for (int i = 0; i < N; ++i) EXPECT_EQ(x_h[static_cast<std::size_t>(i)], out.state[i]);
  for (int c = 0; c < Gen::kControls; ++c) EXPECT_EQ(u_h[static_cast<std::size_t>(c)], out.control[0][c]);
}

// The generated Model is a Planner for hion::RecedingController: the same closed loop as with
// the template model (a firmware-style loop on the double integrator, q'' = u).
TEST(GeneratedPlanner, RunsTheRecedingControllerLikeTheTemplateModel) {
  const model::WeightsFile w = Load("di.json");
  using Case = DiK4Costate;
  const Oracle<Case> oracle(w);
  using TemplatePlanner = TManoPlanner<Oracle<Case>::Model, double>;
  const ControllerOptions<double, 2, 1> no_hold(0.0);
  RecedingController<TemplatePlanner> reference(
      TemplatePlanner(&*oracle.model, oracle.params.data(), w.problem.horizon), no_hold);
  RecedingController<cg_di_k2::Model> generated{cg_di_k2::Model{}, no_hold};
  std::array<double, 2> x{1.0, 0.0};
  double worst = 0;
  for (int tick = 0; tick < 3000; ++tick) {  // 3 s at 1 kHz, a sample every 0.1 s
    const double t = 1e-3 * tick;
    if (tick == 0 || tick == 1500) {
      const std::array<double, 1> x_r{tick == 0 ? -0.5 : 0.75};
      EXPECT_EQ(reference.SetReference(x_r, t), generated.SetReference(x_r, t));
    }
    if (tick % 100 == 0) {
      EXPECT_EQ(reference.Observe(x, t), generated.Observe(x, t));
    }
    std::array<double, 1> u_ref, u_gen;
    EXPECT_EQ(reference.Command(t, &u_ref), generated.Command(t, &u_gen));
    worst = std::max(worst, std::abs(u_ref[0] - u_gen[0]) / std::max(1.0, std::abs(u_ref[0])));
    x = {x[0] + 1e-3 * x[1], x[1] + 1e-3 * u_ref[0]};  // Euler: the plant, not under test
  }
  std::printf("closed loop, 3000 ticks: worst command difference %.3g\n", worst);
  EXPECT_LE(worst, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Metadata of one header in detail (namespace-level constants).

TEST(GeneratedMetadata, PendulumHeaderCarriesTheFilesProblem) {
  const model::WeightsFile w = Load("pend.json");
  namespace g = cg_pend_k2_costate;
  EXPECT_STREQ(g::kSystemName, "damped_pendulum");
  EXPECT_EQ(g::kHorizon, w.problem.horizon);
  EXPECT_STREQ(g::kSourceName, "pend.json");
  EXPECT_EQ(std::string(g::kSourceSha256), codegen::Sha256Hex(ReadText(kFixtures + "/pend.json")));
  EXPECT_STREQ(g::kGeneratorVersion, codegen::kGeneratorVersion);
  ASSERT_EQ(g::kNumConstants, 4);
  // VisitConstants order, the file's values (not the defaults).
  const char* names[] = {"mass", "length", "damping", "gravity"};
  for (int i = 0; i < 4; ++i) {
    EXPECT_STREQ(g::kConstants[static_cast<std::size_t>(i)].name, names[i]);
    EXPECT_EQ(g::kConstants[static_cast<std::size_t>(i)].value, w.problem.constants.at(names[i]));
  }
  EXPECT_EQ(g::kConstants[0].value, 1.5);
  EXPECT_FALSE(g::kInvariant[0]);
  EXPECT_EQ(g::kReferencedStates[0], 0);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_EQ(g::kStateWeight[i], w.problem.cost.state_weight[i]);
  EXPECT_EQ(g::kErrorWeight[0], w.problem.cost.error_weight[0]);
  EXPECT_EQ(g::kControlWeight[0], w.problem.cost.control_weight[0]);
  EXPECT_TRUE(g::kObserved[0].uniform);
  EXPECT_EQ(g::kObserved[0].a, -5.0);
  EXPECT_FALSE(g::kReferenceNoise[0].uniform);
  EXPECT_EQ(g::kStateGeneratorNetwork, (std::array<int, 4>{{20, 2, 1, 1161}}));
  EXPECT_EQ(g::kCostateGeneratorNetwork[0], 6);
  EXPECT_TRUE(g::kWithCostate);
  EXPECT_FALSE(cg_pend_k5::kWithCostate);
  EXPECT_EQ(cg_pend_k5::kDegree, 5);
  EXPECT_EQ(cg_pend_k5::kControlDegree, 3);
}

TEST(GeneratedMetadata, DoubleIntegratorHasItsMaskAndNoConstants) {
  EXPECT_TRUE(cg_di_k2::kInvariant[0]);
  EXPECT_EQ(cg_di_k2::kNumConstants, 0);
  EXPECT_TRUE(cg_di_k2::kConstants.empty());
  EXPECT_TRUE((std::is_same_v<cg_di_k3_costate_f::Scalar, float>));
  EXPECT_TRUE((std::is_same_v<cg_di_k2::Scalar, double>));
  // Float metadata: the horizon rounded once.
  EXPECT_EQ(cg_vdp_k2_costate_f::kHorizon, 2.5f);
}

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
