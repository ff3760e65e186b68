// The oracles and the case machinery of taylor_test.cpp (see its file comment): the Cauchy
// integral on std::complex<long double>, error bookkeeping, scalar plumbing for nested Jets.
// Included by taylor_test.cpp only (it defines the test binary's global environment).
#ifndef HION_TESTS_TAYLOR_ORACLE_H_
#define HION_TESTS_TAYLOR_ORACLE_H_

#include "hion/taylor.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>


namespace {

using hion::Taylor;
using Complex = std::complex<long double>;
using Jet1 = ceres::Jet<double, 1>;
using Jet2 = ceres::Jet<Jet1, 1>;  // second-order forward AD: f, f', f''

constexpr int kMaxDegree = 4;                  // the tests cover K = 0..kMaxDegree
constexpr int kOracleDegree = kMaxDegree + 3;  // Evaluate() checks the next three terms
using Coeffs = std::array<long double, kOracleDegree + 1>;

// ---- tolerances (each is justified where it is used) ---------------------------------------------

constexpr double kOracleTol = 1e-12;        // Taylor<double> vs the Cauchy oracle, relative
constexpr double kNestedJetTol = 1e-12;     // Taylor<double, 2> vs nested Jet, relative
constexpr double kFloatTol = 1e-5;          // Taylor<float> vs Taylor<double>, relative
constexpr double kJetValueTol = 2e-14;      // .a parts of Taylor<Jet> vs Taylor<double>
constexpr double kFiniteDiffTol = 1e-7;     // .v parts of Taylor<Jet> vs central differences
constexpr double kStructuralTol = 1e-14;    // identities that hold up to a few roundings
constexpr double kRoundTripTol = 1e-13;     // exp(log(x)), log(exp(x)): see the test

// ---- error bookkeeping ---------------------------------------------------------------------------

std::map<std::string, double>& WorstRelativeErrors() {
  static std::map<std::string, double> worst;
  return worst;
}

class WorstErrorReport : public ::testing::Environment {
 public:
  void TearDown() override {
    if (std::getenv("HION_TAYLOR_TEST_REPORT") == nullptr) return;
    std::printf("worst relative error per check and rule:\n");
    for (const auto& [key, error] : WorstRelativeErrors()) {
      std::printf("  %-36s %.2e\n", key.c_str(), error);
    }
  }
};
[[maybe_unused]] ::testing::Environment* const kWorstErrorReport =
    ::testing::AddGlobalTestEnvironment(new WorstErrorReport);

std::string Where(const std::string& check, const std::string& name, int degree, int m) {
  std::ostringstream s;
  s << "[" << check << "] " << name << " | K=" << degree << " | c[" << m << "]";
  return s.str();
}

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// Expects |got - want| <= rel_tol |want| + abs_floor and records the relative error under
/// report_key (only where the relative part of the bound dominates, so floors do not pollute it).
void ExpectClose(long double got, long double want, double rel_tol, double abs_floor,
                 const std::string& where, const std::string& report_key) {
  const long double error = std::fabs(got - want);
  const long double allowed = rel_tol * std::fabs(want) + abs_floor;
  const long double relative = want != 0 ? error / std::fabs(want) : error;
  if (want != 0 && rel_tol * std::fabs(want) >= abs_floor) {
    double& worst = WorstRelativeErrors()[report_key];
    worst = std::max(worst, static_cast<double>(relative));
  }
  EXPECT_LE(error, allowed) << where << ": got " << std::setprecision(20) << got << ", want "
                            << want << " (relative error " << std::setprecision(3) << relative
                            << ", allowed " << allowed << ")";
}

// ---- scalar plumbing for the generic test functions ---------------------------------------------

/// In a generic test function, `const auto c = ConstantsLike(p);` makes c(0.3) a constant of the
/// scalar type of p (double, float, Jet, or nested Jet).
template <class P>
auto ConstantsLike(const P&) {
  return [](double v) { return hion::Constant<P>(v); };
}

// The generic test functions call sigmoid/silu/tanh/pow unqualified. On hion::Taylor these resolve
// by ADL to taylor.h; on nested Jets they resolve to the declarations below.
using hion::sigmoid;
using hion::silu;

/// tanh on nested Jets for the second oracle. ceres::tanh differentiates as 1 - tanh(a)^2, which
/// rounds to exactly 0 for |a| > ~19, so it cannot serve as a reference at |a| = 50. This form
/// only ever exponentiates -2|a|, and the Jet quotient rule then keeps full relative precision.
Jet2 tanh(const Jet2& a) {
  const Jet2 one(Jet1(1.0));
  const Jet2 two(Jet1(2.0));
  if (a.a.a >= 0) {
    const Jet2 e = exp(-two * a);
    return (one - e) / (one + e);
  }
  const Jet2 e = exp(two * a);
  return (e - one) / (e + one);
}

/// Integer power on nested Jets by plain repeated multiplication (ceres has only real powers).
Jet2 pow(const Jet2& a, int n) {
  Jet2 r(Jet1(1.0));
  for (int j = 0; j < n; ++j) r = r * a;
  return r;
}

// ---- the oracle: Cauchy integral on std::complex<long double> ------------------------------------

Complex Logistic(const Complex& z) { return 1.0L / (1.0L + std::exp(-z)); }
Complex Silu(const Complex& z) { return z * Logistic(z); }
Complex IntPow(const Complex& z, int n) {
  Complex r = 1.0L;
  for (int j = 0; j < n; ++j) r *= z;
  return r;
}

/// Taylor coefficients a_0..a_kOracleDegree of an analytic f about the real point t0:
///   a_m = (1/N) sum_j f(t0 + r w^j) (r w^j)^(-m),   w = e^(2 pi i / N).
/// The trapezoidal rule is exact up to the aliased terms a_{m+N} r^N, i.e. (r/R)^N relative for a
/// convergence radius R; with N = 256 and r <= R/2 that is below 1e-77. What remains is rounding,
/// ~1e-19 max|f| / |a_m r^m| in long double, far below the 1e-12 the tests ask of double.
constexpr int kNodes = 256;

struct UnitRoots {
  std::array<Complex, kNodes> node;                                     // w^j
  std::array<std::array<Complex, kOracleDegree + 1>, kNodes> inverse;  // w^(-j m)
};

const UnitRoots& Roots() {
  static const UnitRoots roots = [] {
    const long double kPi = 3.141592653589793238462643383279502884L;
    UnitRoots r;
    for (int j = 0; j < kNodes; ++j) {
      const long double theta = 2 * kPi * j / kNodes;
      r.node[j] = std::polar(1.0L, theta);
      for (int m = 0; m <= kOracleDegree; ++m) r.inverse[j][m] = std::polar(1.0L, -m * theta);
    }
    return r;
  }();
  return roots;
}

template <class F>
Coeffs CauchyCoefficients(const F& f, long double t0, long double radius) {
  const UnitRoots& roots = Roots();
  std::array<Complex, kOracleDegree + 1> sums{};
  for (int j = 0; j < kNodes; ++j) {
    const Complex value = f(t0 + radius * roots.node[j]);
    for (int m = 0; m <= kOracleDegree; ++m) sums[m] += value * roots.inverse[j][m];
  }
  Coeffs a;
  for (int m = 0; m <= kOracleDegree; ++m) {
    a[m] = sums[m].real() / (kNodes * std::pow(radius, static_cast<long double>(m)));
  }
  return a;
}

/// offset + scale * g, coefficientwise (the offset is a constant: it only enters a_0).
Coeffs Affine(long double offset, long double scale, const Coeffs& g) {
  Coeffs r;
  for (int m = 0; m <= kOracleDegree; ++m) r[m] = scale * g[m];
  r[0] += offset;
  return r;
}

// ---- test cases ----------------------------------------------------------------------------------
//
// A FunctionCase is one function f(t; p) written twice: `series` is generic code run on
// hion::Taylor (and on nested Jets for the second oracle); `f` is the same formula written
// separately on std::complex<long double> with std:: functions, from which the oracle takes its
// coefficients. The parameter p enters every function, for the Jet sensitivity test.

template <class Series, class Function>
struct FunctionCase {
  std::string rule;     // the rule(s) exercised, for the error report
  std::string name;     // printed on failure
  double t0;            // expansion point
  double p;             // parameter value
  long double radius;   // oracle circle radius (well inside the convergence radius; see cases)
  Series series;        // (x, p) -> f, x = Taylor::Variable(t0) or a Jet seeded at t0
  Function f;           // (Complex t, long double p) -> f(t; p)
};

template <class Series, class Function>
FunctionCase<Series, Function> MakeCase(std::string rule, std::string name, double t0, double p,
                                        long double radius, Series series, Function f) {
  return {std::move(rule), std::move(name), t0, p, radius, series, f};
}

/// A case whose oracle is not a plain Cauchy integral of f but is assembled from small tails via
/// exact identities (the large-argument cases below).
template <class Series, class Oracle>
struct TailCase {
  std::string rule;
  std::string name;
  double t0;
  double p;
  long double radius;
  Series series;
  Oracle oracle;  // (long double radius) -> Coeffs
};

template <class Series, class Oracle>
TailCase<Series, Oracle> MakeTailCase(std::string rule, std::string name, double t0, double p,
                                      long double radius, Series series, Oracle oracle) {
  return {std::move(rule), std::move(name), t0, p, radius, series, oracle};
}

template <class S, class F>
Coeffs OracleCoefficients(const FunctionCase<S, F>& c, long double radius) {
  return CauchyCoefficients([&](const Complex& t) { return c.f(t, c.p); }, c.t0, radius);
}
template <class S, class O>
Coeffs OracleCoefficients(const TailCase<S, O>& c, long double radius) {
  return c.oracle(radius);
}
template <class Case>
Coeffs OracleCoefficients(const Case& c) {
  return OracleCoefficients(c, c.radius);
}

template <class Tuple, class F>
void ForEachCase(const Tuple& cases, const F& check) {
  std::apply([&](const auto&... c) { (check(c), ...); }, cases);
}

/// The case's function on Taylor<T, K> at its own t0 and p.
template <class T, int K, class Case>
Taylor<T, K> SeriesOf(const Case& c, const T& p) {
  return c.series(Taylor<T, K>::Variable(T(c.t0)), p);
}
template <class T, int K, class Case>
Taylor<T, K> SeriesOf(const Case& c) {
  return SeriesOf<T, K>(c, T(c.p));
}

// Radii: the oracle needs r inside the convergence disc of f about t0 (the distance to the nearest
// complex singularity); each case states that distance. Entire functions take r = 0.5, which keeps
// |f| on the circle within a small factor of the coefficients being measured.

template <int n>
auto PowCase() {
  return MakeCase(
      "pow", "pow(0.9 + p t - 0.2 t^2, " + std::to_string(n) + ")", 0.5, 0.7, 0.5L,  // entire
      [](auto x, auto p) {
        const auto c = ConstantsLike(p);
        return pow(c(0.9) + p * x - c(0.2) * x * x, n);
      },
      [](Complex t, long double p) { return IntPow(0.9L + p * t - 0.2L * t * t, n); });
}


}  // namespace

#endif  // HION_TESTS_TAYLOR_ORACLE_H_
