// Tests of the code generator (codegen/, docs/codegen.md): the generated headers against the
// template model, and their metadata. The generator's library parts are in generator_test.cpp,
// its command line in codegen_cli_test.cpp.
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

#include "codegen_support.h"

namespace hion {
namespace {  // the names of codegen_support.h, unqualified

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
// within 1e-12 (double) or 1e-5 (float) of the template model in double — relative to
// max(|value|, the output's rms). Where the scalar type itself cannot give that (an output much
// smaller than the terms it is computed from, e.g. a co-state near 0: the template model in the
// same type misses the long-double truth by more than the bar), the bar for that output is twice
// the template's own error: the generated code may not be less accurate than the template.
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
  const auto bar_rows = against_double.Rows(), own_rows = truth_template.Rows();
  for (std::size_t i = 0; i < bar_rows.size(); ++i) {
    const double bar = std::max(tolerance, 2 * own_rows[i].max_floored);
    EXPECT_LE(bar_rows[i].max_floored, bar)
        << bar_rows[i].name << " (the template's own error against long double: "
        << own_rows[i].max_floored << ")\n" << against_double.Describe();
  }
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

}  // namespace
}  // namespace hion
