// The functions taylor_test.cpp checks every Taylor rule on, each written twice: generic code on
// hion::Taylor and nested Jets, and the same formula on std::complex<long double> for the oracle.
#ifndef HION_TESTS_TAYLOR_CASES_H_
#define HION_TESTS_TAYLOR_CASES_H_

#include "taylor_oracle.h"

namespace {

/// Functions that also run on nested Jets.
auto ArithmeticCases() {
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
          }));
}

/// Transcendental rules and compositions of them.
auto TranscendentalCases() {
  return std::make_tuple(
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

auto GeneralCases() { return std::tuple_cat(ArithmeticCases(), TranscendentalCases()); }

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

}  // namespace

#endif  // HION_TESTS_TAYLOR_CASES_H_
