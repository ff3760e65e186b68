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


#include "taylor_cases.h"
#include "taylor_oracle.h"

namespace {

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
