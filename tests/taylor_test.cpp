// Unit tests for hion/taylor.h — truncated Taylor arithmetic Taylor<T, K>, c[m] = a^(m)(t) / m!.
//
// Every rule is checked against references that share no code with the recurrences of taylor.h:
//   1. the primary oracle: the Taylor coefficients of the same function written on
//      std::complex<long double>, by the Cauchy integral evaluated with the trapezoidal rule on a
//      circle (spectrally accurate), for every coefficient and every degree K = 0..4;
//   2. nested ceres::Jet (forward-over-forward AD, through ceres's rules and hion's scalar
//      sigmoid), giving f, f', f'' for K = 2;
//   3. central finite differences in a parameter, for the sensitivities of Taylor<ceres::Jet>;
//   4. closed forms (binomial series, derivatives of e^t) for the structural properties.
//
// Set HION_TAYLOR_TEST_REPORT=1 to print the worst relative error seen per check and rule.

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

/// Functions that also run on nested Jets.
auto GeneralCases() {
  return std::make_tuple(
      MakeCase(
          "+ - * (series, scalar)", "0.7 - 1.3t + p t^2 + 0.25t^3 - t^5/10", -0.6, 0.9,
          0.5L,  // entire
          [](auto x, auto p) {
            const auto c = ConstantsLike(p);
            return c(0.7) - c(1.3) * x + p * x * x + c(0.25) * x * x * x -
                   x * x * x * x * x / c(10.0);
          },
          [](Complex t, long double p) {
            return 0.7L - 1.3L * t + p * t * t + 0.25L * t * t * t - t * t * t * t * t / 10.0L;
          }),
      MakeCase(
          "* (series)", "(p + t^2)(1.5 - t)(0.3 + 2t)", -0.4, 0.6, 0.5L,  // entire
          [](auto x, auto p) {
            const auto c = ConstantsLike(p);
            return (p + x * x) * (c(1.5) - x) * (c(0.3) + c(2.0) * x);
          },
          [](Complex t, long double p) { return (p + t * t) * (1.5L - t) * (0.3L + 2.0L * t); }),
      MakeCase(
          "/ (series)", "(1.5 - t + p t^2) / (2 + t + 0.3t^3)", 0.4, 0.8,
          0.5L,  // nearest zero of the denominator: t = -1.32, distance 1.7
          [](auto x, auto p) {
            const auto c = ConstantsLike(p);
            return (c(1.5) - x + p * x * x) / (c(2.0) + x + c(0.3) * x * x * x);
          },
          [](Complex t, long double p) {
            return (1.5L - t + p * t * t) / (2.0L + t + 0.3L * t * t * t);
          }),
      MakeCase(
          "scalar / series, unary -", "2.5/(1 + p t^2) - t/(3 - t) + 0.2t - t/4", 0.5, 0.6,
          0.5L,  // poles at +-1.29i (distance 1.38) and 3
          [](auto x, auto p) {
            const auto c = ConstantsLike(p);
            return c(2.5) / (c(1.0) + p * x * x) - x / (c(3.0) - x) + x * c(0.2) + (-x) / c(4.0);
          },
          [](Complex t, long double p) {
            return 2.5L / (1.0L + p * t * t) - t / (3.0L - t) + 0.2L * t - t / 4.0L;
          }),
      MakeCase(
          "compound assignment", "-(3/1.7 (t^2 + p - t/2)/(t + 2) - 0.1 - t)^2", 0.7, 0.4,
          0.5L,  // pole at t = -2, distance 2.7
          [](auto x, auto p) {
            const auto c = ConstantsLike(p);
            auto y = x;
            y *= x;
            y += p;
            y -= c(0.5) * x;
            y /= x + c(2.0);
            y *= c(3.0);
            y /= c(1.7);
            y += c(0.1);
            y -= c(0.2);
            y -= x;
            y *= y;
            return -y;
          },
          [](Complex t, long double p) {
            const Complex w = (t * t + p - 0.5L * t) / (t + 2.0L) * 3.0L / 1.7L + 0.1L - 0.2L - t;
            return -(w * w);
          }),
      MakeCase(
          "exp", "exp(0.3 - p t + 0.5t^2)", 0.8, 1.1, 0.5L,  // entire
          [](auto x, auto p) {
            const auto c = ConstantsLike(p);
            return exp(c(0.3) - p * x + c(0.5) * x * x);
          },
          [](Complex t, long double p) { return std::exp(0.3L - p * t + 0.5L * t * t); }),
      MakeCase(
          "log", "log(1.5 + 0.4t + p t^2)", 0.7, 0.3,
          0.5L,  // zeros of the argument at -0.67 +- 2.13i, distance 2.5
          [](auto x, auto p) {
            const auto c = ConstantsLike(p);
            return log(c(1.5) + c(0.4) * x + p * x * x);
          },
          [](Complex t, long double p) { return std::log(1.5L + 0.4L * t + p * t * t); }),
      MakeCase(
          "sigmoid", "sigmoid(p t - 0.8t^2 + 0.3)", 0.9, 1.7,
          0.5L,  // the argument reaches +-i pi at distance ~2
          [](auto x, auto p) {
            const auto c = ConstantsLike(p);
            return sigmoid(p * x - c(0.8) * x * x + c(0.3));
          },
          [](Complex t, long double p) { return Logistic(p * t - 0.8L * t * t + 0.3L); }),
      MakeCase(
          "silu", "silu(1.2 - p t + 0.4t^3)", -0.3, 0.9,
          0.5L,  // the argument reaches +-i pi at distance > 1.5
          [](auto x, auto p) {
            const auto c = ConstantsLike(p);
            return silu(c(1.2) - p * x + c(0.4) * x * x * x);
          },
          [](Complex t, long double p) { return Silu(1.2L - p * t + 0.4L * t * t * t); }),
      MakeCase(
          "tanh", "tanh(0.2 + p t - 0.5t^2)", 0.4, 1.3,
          0.4L,  // the argument reaches +-i pi/2 at distance ~1.5
          [](auto x, auto p) {
            const auto c = ConstantsLike(p);
            return tanh(c(0.2) + p * x - c(0.5) * x * x);
          },
          [](Complex t, long double p) { return std::tanh(0.2L + p * t - 0.5L * t * t); }),
      MakeCase(
          "sin", "sin(p t^2 - 0.7t + 0.1)", 1.1, 0.8, 0.5L,  // entire
          [](auto x, auto p) {
            const auto c = ConstantsLike(p);
            return sin(p * x * x - c(0.7) * x + c(0.1));
          },
          [](Complex t, long double p) { return std::sin(p * t * t - 0.7L * t + 0.1L); }),
      MakeCase(
          "cos", "cos(1.3t + p t^3)", -0.6, 0.5, 0.5L,  // entire
          [](auto x, auto p) {
            const auto c = ConstantsLike(p);
            return cos(c(1.3) * x + p * x * x * x);
          },
          [](Complex t, long double p) { return std::cos(1.3L * t + p * t * t * t); }),
      PowCase<2>(), PowCase<3>(), PowCase<7>(),
      MakeCase(
          "composition", "sigmoid(p tanh t + sin t) e^-t / (1 + t^2) + log(2 + cos t)", 0.35, 1.4,
          0.4L,  // poles of 1/(1+t^2) at +-i, distance 1.06; tanh poles at distance 1.6
          [](auto x, auto p) {
            const auto c = ConstantsLike(p);
            return sigmoid(tanh(x) * p + sin(x)) * exp(-x) / (c(1.0) + x * x) +
                   log(c(2.0) + cos(x));
          },
          [](Complex t, long double p) {
            return Logistic(std::tanh(t) * p + std::sin(t)) * std::exp(-t) / (1.0L + t * t) +
                   std::log(2.0L + std::cos(t));
          }),
      MakeCase(
          "composition", "tiny SiLU network with tanh and sigmoid outputs", 0.25, 0.4,
          0.4L,  // the nearest singularity (a tanh pole) is at distance > 1
          [](auto x, auto p) {
            const auto c = ConstantsLike(p);
            const auto h1 = silu(c(1.1) * x - c(0.3));
            const auto h2 = silu(c(-0.7) * x + p);
            const auto y = tanh(c(0.8) * h1 - c(0.5) * h2 + c(0.2));
            return sigmoid(c(1.5) * y - c(0.4) * h1);
          },
          [](Complex t, long double p) {
            const Complex h1 = Silu(1.1L * t - 0.3L);
            const Complex h2 = Silu(-0.7L * t + p);
            const Complex y = std::tanh(0.8L * h1 - 0.5L * h2 + 0.2L);
            return Logistic(1.5L * y - 0.4L * h1);
          }));
}

/// Functions using TimePower (Taylor only: TimePower needs the series degree).
auto TimePowerCases() {
  return std::make_tuple(
      MakeCase(
          "TimePower", "(t+e)^2 sigmoid(0.4 (t+e)^3 - p t)", 0.8, 1.2,
          0.4L,  // the argument reaches +-i pi at distance > 1
          [](auto x, auto p) {
            using X = decltype(x);
            using S = typename X::Scalar;
            const auto c = ConstantsLike(p);
            const S t = x.value();
            return hion::TimePower<S, X::kDegree>(t, 2) *
                   sigmoid(c(0.4) * hion::TimePower<S, X::kDegree>(t, 3) - p * x);
          },
          [](Complex t, long double p) {
            return IntPow(t, 2) * Logistic(0.4L * IntPow(t, 3) - p * t);
          }),
      MakeCase(
          "TimePower", "exp(-0.3 (t+e)^4) t + p (t+e)^5", -0.9, 0.7, 0.5L,  // entire
          [](auto x, auto p) {
            using X = decltype(x);
            using S = typename X::Scalar;
            const auto c = ConstantsLike(p);
            const S t = x.value();
            return exp(-c(0.3) * hion::TimePower<S, X::kDegree>(t, 4)) * x +
                   p * hion::TimePower<S, X::kDegree>(t, 5);
          },
          [](Complex t, long double p) {
            return std::exp(-0.3L * IntPow(t, 4)) * t + p * IntPow(t, 5);
          }));
}

// ---- large arguments -----------------------------------------------------------------------------
//
// exp, sigmoid, silu and tanh at arguments a(t0) = +-5, +-20, +-50, where the derivative
// coefficients are tiny (sigmoid'(50) ~ 2e-22, tanh'(50) ~ 1.5e-43) and must still be right to
// 1e-12 relative. A plain Cauchy integral of sigmoid(a) for a0 = 50 cannot check that: f ~ 1 on
// the circle, so its rounding (~1e-19 absolute in long double) swamps coefficients of 1e-22. The
// oracle therefore integrates only the small tail and adds the large part through exact identities:
//   sigmoid(a) = 1 - sigmoid(-a)                 (so [sigmoid(a)]_m = -[sigmoid(-a)]_m for m >= 1)
//   tanh(a)    = 1 - 2 sigmoid(-2a)   for a > 0,   -1 + 2 sigmoid(2a)   for a < 0
//   silu(a)    = a - a sigmoid(-a)    for a > 0    (a is a polynomial with exact coefficients)
// For a0 < 0 sigmoid(a) and silu(a) are themselves the small tails; exp needs no identity since
// its relative precision is uniform.
//
// The argument is written in u = t - t0 so that a(t0) = a0 exactly in every scalar type and its
// Taylor coefficients are known exactly: a(t0 + u) = a0 + p u - 0.6 u^2 + 0.2 u^3.
// Radius 0.25: |a - a0| <= 0.37 on the circle, so the tails vary by at most e^(+-0.75) there
// (conditioning), and the singularities (a = i pi (2k+1), or i pi/2 (2k+1) for tanh) need
// |a - a0| >= |a0| >= 5, i.e. |u| > 1.5 (convergence: r/R < 0.17).

constexpr double kLargeT0 = 0.3;
constexpr double kLargeP = 1.3;
constexpr long double kLargeRadius = 0.25L;
constexpr double kLargeArguments[] = {-50.0, -20.0, -5.0, 5.0, 20.0, 50.0};

template <class X, class P>
X LargeArgument(const X& x, const P& p, double a0) {
  const auto c = ConstantsLike(p);
  const X u = x - c(kLargeT0);
  return c(a0) + p * u - c(0.6) * u * u + c(0.2) * u * u * u;
}

Complex LargeArgumentC(const Complex& t, long double a0) {
  const Complex u = t - static_cast<long double>(kLargeT0);
  return a0 + static_cast<long double>(kLargeP) * u - 0.6L * u * u + 0.2L * u * u * u;
}

Coeffs LargeArgumentCoefficients(long double a0) {
  Coeffs a{};
  a[0] = a0;
  a[1] = kLargeP;
  a[2] = -0.6L;
  a[3] = 0.2L;
  return a;
}

template <class F>
Coeffs LargeCauchy(const F& f, long double radius) {
  return CauchyCoefficients(f, kLargeT0, radius);
}

auto LargeExpCase(double a0) {
  return MakeTailCase(
      "exp", "exp(a), a(t0) = " + Num(a0), kLargeT0, kLargeP, kLargeRadius,
      [a0](auto x, auto p) { return exp(LargeArgument(x, p, a0)); },
      [a0](long double r) {
        return LargeCauchy([&](const Complex& t) { return std::exp(LargeArgumentC(t, a0)); }, r);
      });
}

auto LargeSigmoidCase(double a0) {
  return MakeTailCase(
      "sigmoid", "sigmoid(a), a(t0) = " + Num(a0), kLargeT0, kLargeP, kLargeRadius,
      [a0](auto x, auto p) { return sigmoid(LargeArgument(x, p, a0)); },
      [a0](long double r) {
        const long double sign = a0 > 0 ? 1.0L : -1.0L;
        const Coeffs tail = LargeCauchy(
            [&](const Complex& t) { return Logistic(-sign * LargeArgumentC(t, a0)); }, r);
        return a0 > 0 ? Affine(1.0L, -1.0L, tail) : tail;
      });
}

auto LargeTanhCase(double a0) {
  return MakeTailCase(
      "tanh", "tanh(a), a(t0) = " + Num(a0), kLargeT0, kLargeP, kLargeRadius,
      [a0](auto x, auto p) { return tanh(LargeArgument(x, p, a0)); },
      [a0](long double r) {
        const long double sign = a0 > 0 ? 1.0L : -1.0L;  // tanh(a) = sign - 2 sign sigmoid(-2 sign a)
        const Coeffs tail = LargeCauchy(
            [&](const Complex& t) { return Logistic(-2.0L * sign * LargeArgumentC(t, a0)); }, r);
        return Affine(sign, -2.0L * sign, tail);
      });
}

auto LargeSiluCase(double a0) {
  return MakeTailCase(
      "silu", "silu(a), a(t0) = " + Num(a0), kLargeT0, kLargeP, kLargeRadius,
      [a0](auto x, auto p) { return silu(LargeArgument(x, p, a0)); },
      [a0](long double r) {
        if (a0 < 0) {
          return LargeCauchy([&](const Complex& t) { return Silu(LargeArgumentC(t, a0)); }, r);
        }
        const Coeffs tail = LargeCauchy(
            [&](const Complex& t) {
              const Complex a = LargeArgumentC(t, a0);
              return a * Logistic(-a);
            },
            r);
        const Coeffs a = LargeArgumentCoefficients(a0);
        Coeffs silu;
        for (int m = 0; m <= kOracleDegree; ++m) silu[m] = a[m] - tail[m];
        return silu;
      });
}

template <class Factory>
auto AtLargeArguments(Factory make) {
  const auto& a = kLargeArguments;
  return std::make_tuple(make(a[0]), make(a[1]), make(a[2]), make(a[3]), make(a[4]), make(a[5]));
}

auto LargeArgumentCases() {
  return std::tuple_cat(AtLargeArguments(&LargeExpCase), AtLargeArguments(&LargeSigmoidCase),
                        AtLargeArguments(&LargeSiluCase), AtLargeArguments(&LargeTanhCase));
}

/// Everything that runs on Taylor of any scalar.
auto AllTaylorCases() {
  return std::tuple_cat(GeneralCases(), TimePowerCases(), LargeArgumentCases());
}

// ---- typed over the degree K ---------------------------------------------------------------------

template <int K>
using Degree = std::integral_constant<int, K>;
using AllDegrees = ::testing::Types<Degree<0>, Degree<1>, Degree<2>, Degree<3>, Degree<4>>;
using PositiveDegrees = ::testing::Types<Degree<1>, Degree<2>, Degree<3>, Degree<4>>;

struct DegreeName {
  template <class D>
  static std::string GetName(int) {
    return "K" + std::to_string(D::value);
  }
};

template <class D>
class TaylorDegree : public ::testing::Test {};
TYPED_TEST_SUITE(TaylorDegree, AllDegrees, DegreeName);

template <class D>
class TaylorPositiveDegree : public ::testing::Test {};
TYPED_TEST_SUITE(TaylorPositiveDegree, PositiveDegrees, DegreeName);

template <int K, class Case>
void ExpectMatchesOracle(const Case& c, const std::string& check) {
  const Taylor<double, K> s = SeriesOf<double, K>(c);
  const Coeffs want = OracleCoefficients(c);
  for (int m = 0; m <= K; ++m) {
    ExpectClose(s[m], want[m], kOracleTol, 0.0, Where(check, c.name, K, m), check + ": " + c.rule);
  }
}

// Requirement: every rule, every coefficient, every degree, against the Cauchy oracle.
TYPED_TEST(TaylorDegree, EveryRuleMatchesCauchyOracle) {
  ForEachCase(std::tuple_cat(GeneralCases(), TimePowerCases()), [](const auto& c) {
    ExpectMatchesOracle<TypeParam::value>(c, "oracle");
  });
}

// Requirement: full relative precision of the tiny derivative coefficients at |a| up to 50.
TYPED_TEST(TaylorDegree, LargeArgumentsKeepFullRelativePrecision) {
  ForEachCase(LargeArgumentCases(), [](const auto& c) {
    ExpectMatchesOracle<TypeParam::value>(c, "large |a|");
  });
}

// Taylor<float> runs the same recurrences in single precision. It cannot be more accurate than a
// few float roundings amplified by the recurrences (kFloatTol); below FLT_MIN (tanh' at |a| = 50
// is 1.5e-43, a float subnormal) float has no relative precision left, hence the absolute floor.
TYPED_TEST(TaylorDegree, FloatSeriesMatchesDoubleSeries) {
  ForEachCase(AllTaylorCases(), [](const auto& c) {
    constexpr int K = TypeParam::value;
    const Taylor<double, K> d = SeriesOf<double, K>(c);
    const Taylor<float, K> f = SeriesOf<float, K>(c);
    for (int m = 0; m <= K; ++m) {
      ExpectClose(f[m], d[m], kFloatTol, 100 * FLT_MIN, Where("float", c.name, K, m),
                  "float: " + c.rule);
    }
  });
}

// Taylor<ceres::Jet> must compute the same values as Taylor<double> in its .a parts. They differ
// only where ceres rounds differently (its quotient is a * (1/b), not a / b): an ulp of the
// intermediate terms. A coefficient much smaller than the terms it is summed from magnifies that
// relative to itself (tanh's c[4] is ~100x smaller than its terms), hence 2e-14, not 1e-16.
TYPED_TEST(TaylorDegree, JetValuePartsEqualDoubleSeries) {
  ForEachCase(AllTaylorCases(), [](const auto& c) {
    constexpr int K = TypeParam::value;
    const Taylor<double, K> d = SeriesOf<double, K>(c);
    const Taylor<Jet1, K> j = SeriesOf<Jet1, K>(c, Jet1(c.p, 0));
    for (int m = 0; m <= K; ++m) {
      ExpectClose(j[m].a, d[m], kJetValueTol, 0.0, Where("jet .a", c.name, K, m),
                  "jet .a: " + c.rule);
    }
  });
}

// The .v parts are d c[m] / dp. Reference: central difference of the double coefficients, with
// h = 1e-5 |p|: truncation error ~h^2 ~ 1e-10 relative, rounding ~eps/h ~ 2e-11 relative to c[m].
// The absolute floor 1e-9 |c[m]| covers that rounding where dc/dp is (near) zero; for the
// large-argument cases dc[0]/dp is exactly zero since a(t0) does not depend on p.
TYPED_TEST(TaylorDegree, JetDerivativePartsMatchFiniteDifferenceInParameter) {
  ForEachCase(AllTaylorCases(), [](const auto& c) {
    constexpr int K = TypeParam::value;
    const double h = 1e-5 * std::fabs(c.p);
    const Taylor<double, K> d = SeriesOf<double, K>(c);
    const Taylor<double, K> up = SeriesOf<double, K>(c, c.p + h);
    const Taylor<double, K> down = SeriesOf<double, K>(c, c.p - h);
    const Taylor<Jet1, K> j = SeriesOf<Jet1, K>(c, Jet1(c.p, 0));
    for (int m = 0; m <= K; ++m) {
      const double finite_difference = (up[m] - down[m]) / (2 * h);
      ExpectClose(j[m].v[0], finite_difference, kFiniteDiffTol, 1e-9 * std::fabs(d[m]),
                  Where("jet .v", c.name, K, m), "jet .v: " + c.rule);
    }
  });
}

// Evaluate(s, e) = sum_{m<=K} c[m] e^m; its distance to f(t0 + e) (f evaluated directly in long
// double) must be the remainder a_{K+1} e^{K+1} + a_{K+2} e^{K+2} + a_{K+3} e^{K+3} + ... with the
// oracle's coefficients a. With e = r/20 the neglected terms are ~(e/R)^3 < 1e-4 of the kept
// ones (three terms, because a coefficient can be accidentally small: tanh's a_4 is 1/70 of a_5),
// so 1% is loose; the floor covers the double rounding of the Horner sum. A missing or misplaced
// term would leave a residual of order e^K instead.
TYPED_TEST(TaylorDegree, EvaluateLeavesTheOracleRemainder) {
  ForEachCase(std::tuple_cat(GeneralCases(), TimePowerCases()), [](const auto& c) {
    constexpr int K = TypeParam::value;
    const Taylor<double, K> s = SeriesOf<double, K>(c);
    const Coeffs a = OracleCoefficients(c);
    const double r = static_cast<double>(c.radius);
    for (const double e : {r / 20, -r / 20}) {
      const long double exact = c.f(Complex(c.t0 + static_cast<long double>(e)), c.p).real();
      const long double remainder = exact - Evaluate(s, e);
      long double next_terms = 0, next_size = 0;
      for (int m = K + 1; m <= K + 3; ++m) {
        const long double term = a[m] * std::pow(static_cast<long double>(e), m);
        next_terms += term;
        next_size += std::fabs(term);
      }
      long double horner_size = 0;
      for (int m = 0; m <= K; ++m) horner_size += std::fabs(s[m] * std::pow(e, m));
      const double tol = static_cast<double>(0.01 * next_size + 16 * DBL_EPSILON * horner_size);
      EXPECT_NEAR(static_cast<double>(remainder), static_cast<double>(next_terms), tol)
          << "[Evaluate] " << c.name << " | K=" << K << " | e=" << e;
    }
  });
}

// A polynomial of degree K is its own series: Evaluate must reproduce it at any offset.
TYPED_TEST(TaylorDegree, EvaluateIsExactForPolynomialsOfDegreeK) {
  constexpr int K = TypeParam::value;
  constexpr double q[] = {0.5, -1.2, 0.8, -0.3, 0.1};  // q_j t^j
  const double t0 = 0.6;
  const auto x = Taylor<double, K>::Variable(t0);
  Taylor<double, K> s(q[K]);
  for (int j = K - 1; j >= 0; --j) s = s * x + q[j];
  for (const double e : {-0.9, 0.35, 1.7}) {
    long double exact = 0, size = 0;
    for (int j = K; j >= 0; --j) exact = exact * (t0 + static_cast<long double>(e)) + q[j];
    for (int j = 0; j <= K; ++j) size += std::fabs(q[j]) * std::pow(std::fabs(t0) + std::fabs(e), j);
    EXPECT_NEAR(Evaluate(s, e), static_cast<double>(exact), 16 * DBL_EPSILON * static_cast<double>(size))
        << "K=" << K << ", e=" << e;
  }
}

// The coefficients of order <= D never depend on higher orders, so Truncate<D> of a degree-K
// result equals the same function computed at degree D (same operations, up to ulps).
template <int D, int K, class Case>
void ExpectTruncationsConsistent(const Case& c) {
  const Taylor<double, K> full = SeriesOf<double, K>(c);
  const Taylor<double, D> truncated = hion::Truncate<D>(full);
  const Taylor<double, D> direct = SeriesOf<double, D>(c);
  for (int m = 0; m <= D; ++m) {
    EXPECT_DOUBLE_EQ(truncated[m], direct[m]) << Where("Truncate<" + std::to_string(D) + ">",
                                                       c.name, K, m);
  }
  if constexpr (D > 0) ExpectTruncationsConsistent<D - 1, K>(c);
}

TYPED_TEST(TaylorDegree, TruncateKeepsTheLowerOrderCoefficients) {
  ForEachCase(AllTaylorCases(), [](const auto& c) {
    ExpectTruncationsConsistent<TypeParam::value, TypeParam::value>(c);
  });
}

TYPED_TEST(TaylorDegree, VariableIsTheIdentitySeries) {
  constexpr int K = TypeParam::value;
  for (const double t : {-2.5, 0.0, 0.7}) {
    const auto x = Taylor<double, K>::Variable(t);
    EXPECT_EQ(x.value(), t);
    EXPECT_EQ(x.derivative(0), t);
    for (int m = 1; m <= K; ++m) EXPECT_EQ(x.derivative(m), m == 1 ? 1.0 : 0.0) << "m=" << m;
  }
}

// derivative(m) beyond the degree is that of the truncated polynomial: zero (documented in
// taylor.h, also for m < 0), not an out-of-bounds read.
TYPED_TEST(TaylorDegree, DerivativeMethodIsZeroOutsideZeroToK) {
  constexpr int K = TypeParam::value;
  const auto e = exp(Taylor<double, K>::Variable(0.3));
  EXPECT_EQ(e.derivative(-1), 0.0);
  EXPECT_EQ(e.derivative(K + 1), 0.0);
  EXPECT_EQ(e.derivative(K + 2), 0.0);
}

// derivative(m) = m! c[m], checked on functions with closed-form derivatives: every derivative of
// e^t is e^t, and d^m/dt^m t^6 = 6!/(6-m)! t^(6-m).
TYPED_TEST(TaylorDegree, DerivativeMethodGivesTimeDerivatives) {
  constexpr int K = TypeParam::value;
  for (const double t : {-1.3, 0.4, 2.2}) {
    const auto e = exp(Taylor<double, K>::Variable(t));
    const auto t6 = hion::TimePower<double, K>(t, 6);
    long double falling = 1;  // 6!/(6-m)!
    for (int m = 0; m <= K; ++m) {
      ExpectClose(e.derivative(m), std::exp(static_cast<long double>(t)), kStructuralTol, 0.0,
                  "d^" + std::to_string(m) + " e^t at " + Num(t), "derivative(m): exp");
      const long double want = falling * std::pow(static_cast<long double>(t), 6 - m);
      ExpectClose(t6.derivative(m), want, kStructuralTol, 0.0,
                  "d^" + std::to_string(m) + " t^6 at " + Num(t), "derivative(m): t^6");
      falling *= 6 - m;
    }
  }
}

// TimePower(t, n) is the series of (t + e)^n: C(n, m) t^(n-m). Checked against the oracle and
// against pow(Variable(t), n). Coefficients that are zero mathematically (m > n, or t = 0 and
// m != n) must be exactly zero: both constructions only multiply and add exact zeros there. The
// oracle is only required to be near zero there (its rounding, ~1e-19 (|t|+r)^n / r^m).
TYPED_TEST(TaylorDegree, TimePowerMatchesPowOfVariableAndOracle) {
  constexpr int K = TypeParam::value;
  for (const double t : {-1.3, 0.0, 0.7, 2.5}) {
    for (int n = 0; n <= 6; ++n) {
      const auto time_power = hion::TimePower<double, K>(t, n);
      const auto power = pow(Taylor<double, K>::Variable(t), n);
      const Coeffs want = CauchyCoefficients([n](const Complex& z) { return IntPow(z, n); }, t, 1.0L);
      const std::string name = "(t+e)^" + std::to_string(n) + " at t=" + Num(t);
      for (int m = 0; m <= K; ++m) {
        const bool zero = m > n || (t == 0 && m != n);
        if (zero) {
          EXPECT_EQ(time_power[m], 0.0) << Where("TimePower", name, K, m);
          EXPECT_EQ(power[m], 0.0) << Where("pow(Variable)", name, K, m);
          EXPECT_LE(std::fabs(want[m]), 1e-15L) << Where("oracle", name, K, m);
          continue;
        }
        ExpectClose(time_power[m], want[m], kOracleTol, 0.0, Where("TimePower", name, K, m),
                    "oracle: TimePower");
        ExpectClose(power[m], want[m], kOracleTol, 0.0, Where("pow(Variable)", name, K, m),
                    "oracle: pow(Variable)");
        ExpectClose(time_power[m], power[m], kStructuralTol, 0.0,
                    Where("TimePower vs pow", name, K, m), "TimePower vs pow(Variable)");
      }
    }
  }
}

TYPED_TEST(TaylorDegree, PowZeroIsOneAndPowOneIsIdentity) {
  ForEachCase(GeneralCases(), [](const auto& c) {
    constexpr int K = TypeParam::value;
    const Taylor<double, K> s = SeriesOf<double, K>(c);
    const Taylor<double, K> zero = pow(s, 0);
    const Taylor<double, K> one = pow(s, 1);
    for (int m = 0; m <= K; ++m) {
      EXPECT_EQ(zero[m], m == 0 ? 1.0 : 0.0) << Where("pow(s, 0)", c.name, K, m);
      EXPECT_EQ(one[m], s[m]) << Where("pow(s, 1)", c.name, K, m);
    }
  });
}

// s / s is the constant 1. Its higher coefficients are zero mathematically, so they are compared
// absolutely, against the rounding of the quotient recurrence: eps times the size of s relative to
// its value.
TYPED_TEST(TaylorDegree, SeriesDividedByItselfIsOne) {
  ForEachCase(AllTaylorCases(), [](const auto& c) {
    constexpr int K = TypeParam::value;
    const Taylor<double, K> s = SeriesOf<double, K>(c);
    const Taylor<double, K> q = s / s;
    double size = 0;
    for (int m = 0; m <= K; ++m) size += std::fabs(s[m] / s[0]);
    for (int m = 0; m <= K; ++m) {
      EXPECT_NEAR(q[m], m == 0 ? 1.0 : 0.0, 16 * DBL_EPSILON * size) << Where("s/s", c.name, K, m);
    }
  });
}

// exp(log(x)) = x for x > 0 and log(exp(s)) = s, coefficient by coefficient. The intermediate
// series can be much larger than the result (exp of pow(., 7), whose coefficients reach 20), and
// their rounding carries over, hence 1e-13 rather than a few ulps.
TYPED_TEST(TaylorDegree, ExpAndLogRoundTrip) {
  ForEachCase(std::tuple_cat(GeneralCases(), TimePowerCases()), [](const auto& c) {
    constexpr int K = TypeParam::value;
    const Taylor<double, K> s = SeriesOf<double, K>(c);
    const Taylor<double, K> positive = s * s + 0.5;
    const Taylor<double, K> round_trip = exp(log(positive));
    const Taylor<double, K> inverse_trip = log(exp(s));
    for (int m = 0; m <= K; ++m) {
      ExpectClose(round_trip[m], positive[m], kRoundTripTol, 0.0,
                  Where("exp(log(s^2 + 0.5))", c.name, K, m), "exp(log(x))");
      ExpectClose(inverse_trip[m], s[m], kRoundTripTol, 0.0, Where("log(exp(s))", c.name, K, m),
                  "log(exp(x))");
    }
  });
}

// ---- Derivative(): the series of f' must equal the oracle of the analytic derivative ---------

template <class Series, class DerivativeFunction>
struct DerivativeCase {
  std::string name;
  double t0;
  double p;
  long double radius;
  Series series;                   // f, generic
  DerivativeFunction derivative;   // f' written analytically on std::complex<long double>
};

template <class Series, class DerivativeFunction>
DerivativeCase<Series, DerivativeFunction> MakeDerivativeCase(std::string name, double t0,
                                                              double p, long double radius,
                                                              Series series,
                                                              DerivativeFunction derivative) {
  return {std::move(name), t0, p, radius, series, derivative};
}

// Same functions and radii as in GeneralCases(); the derivatives are written out by hand.
auto DerivativeCases() {
  return std::make_tuple(
      MakeDerivativeCase(
          "exp(0.3 - p t + 0.5t^2)", 0.8, 1.1, 0.5L,
          [](auto x, auto p) {
            const auto c = ConstantsLike(p);
            return exp(c(0.3) - p * x + c(0.5) * x * x);
          },
          [](Complex t, long double p) { return std::exp(0.3L - p * t + 0.5L * t * t) * (t - p); }),
      MakeDerivativeCase(
          "log(1.5 + 0.4t + p t^2)", 0.7, 0.3, 0.5L,
          [](auto x, auto p) {
            const auto c = ConstantsLike(p);
            return log(c(1.5) + c(0.4) * x + p * x * x);
          },
          [](Complex t, long double p) { return (0.4L + 2.0L * p * t) / (1.5L + 0.4L * t + p * t * t); }),
      MakeDerivativeCase(
          "sigmoid(p t - 0.8t^2 + 0.3)", 0.9, 1.7, 0.5L,
          [](auto x, auto p) {
            const auto c = ConstantsLike(p);
            return sigmoid(p * x - c(0.8) * x * x + c(0.3));
          },
          [](Complex t, long double p) {
            const Complex s = Logistic(p * t - 0.8L * t * t + 0.3L);
            return s * (1.0L - s) * (p - 1.6L * t);
          }),
      MakeDerivativeCase(
          "silu(1.2 - p t + 0.4t^3)", -0.3, 0.9, 0.5L,
          [](auto x, auto p) {
            const auto c = ConstantsLike(p);
            return silu(c(1.2) - p * x + c(0.4) * x * x * x);
          },
          [](Complex t, long double p) {
            const Complex a = 1.2L - p * t + 0.4L * t * t * t;
            const Complex s = Logistic(a);
            return (s + a * s * (1.0L - s)) * (1.2L * t * t - p);
          }),
      MakeDerivativeCase(
          "tanh(0.2 + p t - 0.5t^2)", 0.4, 1.3, 0.4L,
          [](auto x, auto p) {
            const auto c = ConstantsLike(p);
            return tanh(c(0.2) + p * x - c(0.5) * x * x);
          },
          [](Complex t, long double p) {
            const Complex y = std::tanh(0.2L + p * t - 0.5L * t * t);
            return (1.0L - y * y) * (p - t);
          }),
      MakeDerivativeCase(
          "sin(p t^2 - 0.7t) cos(t)", 1.1, 0.8, 0.5L,
          [](auto x, auto p) {
            const auto c = ConstantsLike(p);
            return sin(p * x * x - c(0.7) * x) * cos(x);
          },
          [](Complex t, long double p) {
            const Complex a = p * t * t - 0.7L * t;
            return std::cos(a) * (2.0L * p * t - 0.7L) * std::cos(t) - std::sin(a) * std::sin(t);
          }),
      MakeDerivativeCase(
          "(1.5 - t + p t^2) / (2 + t + 0.3t^3)", 0.4, 0.8, 0.5L,
          [](auto x, auto p) {
            const auto c = ConstantsLike(p);
            return (c(1.5) - x + p * x * x) / (c(2.0) + x + c(0.3) * x * x * x);
          },
          [](Complex t, long double p) {
            const Complex num = 1.5L - t + p * t * t;
            const Complex den = 2.0L + t + 0.3L * t * t * t;
            return ((2.0L * p * t - 1.0L) * den - num * (1.0L + 0.9L * t * t)) / (den * den);
          }),
      MakeDerivativeCase(
          "pow(0.9 + p t - 0.2t^2, 3)", 0.5, 0.7, 0.5L,
          [](auto x, auto p) {
            const auto c = ConstantsLike(p);
            return pow(c(0.9) + p * x - c(0.2) * x * x, 3);
          },
          [](Complex t, long double p) {
            const Complex a = 0.9L + p * t - 0.2L * t * t;
            return 3.0L * a * a * (p - 0.4L * t);
          }));
}

TYPED_TEST(TaylorPositiveDegree, DerivativeMatchesOracleOfAnalyticDerivative) {
  ForEachCase(DerivativeCases(), [](const auto& c) {
    constexpr int K = TypeParam::value;
    const Taylor<double, K> s = c.series(Taylor<double, K>::Variable(c.t0), c.p);
    const Taylor<double, K - 1> ds = hion::Derivative(s);
    const Coeffs want = CauchyCoefficients([&](const Complex& t) { return c.derivative(t, c.p); },
                                           c.t0, c.radius);
    for (int m = 0; m < K; ++m) {
      ExpectClose(ds[m], want[m], kOracleTol, 0.0, Where("Derivative()", c.name, K, m),
                  "Derivative()");
    }
  });
}

// ---- the second oracle: nested ceres::Jet ---------------------------------------------------

// x = t0 + d1 + d2 (outer and inner infinitesimals) gives f(x) = f + f' (d1 + d2) + f'' d1 d2, so
// f = .a.a, f' = .a.v[0], f'' = .v[0].v[0]. The Jet code path (ceres rules and hion's scalar
// sigmoid) shares nothing with the Taylor recurrences. Includes the |a| = 50 cases; there the Jet
// oracle is accurate because every Jet rule used propagates derivatives multiplicatively (see the
// tanh overload above).
TEST(TaylorSecondOrder, MatchesNestedJetValueAndDerivatives) {
  ForEachCase(std::tuple_cat(GeneralCases(), LargeArgumentCases()), [](const auto& c) {
    const Jet2 t(Jet1(c.t0, 0), 0);
    const Jet2 f = c.series(t, Jet2(Jet1(c.p)));
    const Taylor<double, 2> s = SeriesOf<double, 2>(c);
    const std::string key = "nested jet: " + c.rule;
    ExpectClose(s.value(), f.a.a, kNestedJetTol, 0.0, Where("nested jet", c.name, 2, 0), key);
    ExpectClose(s.derivative(1), f.a.v[0], kNestedJetTol, 0.0, Where("nested jet", c.name, 2, 1),
                key);
    ExpectClose(s.derivative(2), f.v[0].v[0], kNestedJetTol, 0.0,
                Where("nested jet", c.name, 2, 2), key);
  });
}

// ---- checks of the oracle itself -------------------------------------------------------------

// exp about t0 has the closed-form coefficients e^t0 / m!. The rounding bound is
// ~1e-19 e^r m! / r^m, i.e. < 1e-16 for m <= 4.
TEST(CauchyOracle, ReproducesTheExponentialSeries) {
  const long double t0 = 0.4L;
  const Coeffs a = CauchyCoefficients([](const Complex& z) { return std::exp(z); }, t0, 0.5L);
  long double factorial = 1;
  for (int m = 0; m <= kMaxDegree; ++m) {
    if (m > 0) factorial *= m;
    EXPECT_NEAR(static_cast<double>(a[m] * factorial / std::exp(t0)), 1.0, 1e-15) << "m=" << m;
  }
}

// If a circle reached a singularity, the aliased terms (r/R)^N would make the result depend on
// r. Shrinking every case's circle by 0.6 must leave the coefficients that the tests compare
// unchanged to rounding (1e-13: still 10x below the tolerance the tests ask of taylor.h).
TEST(CauchyOracle, CoefficientsDoNotDependOnTheRadius) {
  ForEachCase(AllTaylorCases(), [](const auto& c) {
    const Coeffs a = OracleCoefficients(c, c.radius);
    const Coeffs b = OracleCoefficients(c, 0.6L * c.radius);
    for (int m = 0; m <= kMaxDegree; ++m) {
      EXPECT_NEAR(static_cast<double>(b[m] / a[m]), 1.0, 1e-13)
          << Where("oracle radius", c.name, kMaxDegree, m);
    }
  });
}

}  // namespace
