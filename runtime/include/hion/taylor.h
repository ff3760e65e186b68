// Hion — Taylor-mode arithmetic.
//
// Taylor<T, K> is a truncated univariate Taylor series in normalised form,
//
//   a(t + e) = sum_{m=0..K} c[m] e^m,      c[m] = a^(m)(t) / m!,
//
// so the m-th time derivative of the represented quantity is m! * c[m]. Every operation below
// propagates all K+1 coefficients exactly (up to rounding), which is how T-mano obtains the
// derivatives of its predicted state and control with respect to the elapsed time t̂ in one
// forward pass.
//
// The scalar T may be float, double, or ceres::Jet (the trainer differentiates through the
// series with respect to the network weights). All functions are found by argument-dependent
// lookup, so generic code writes `exp(x)`, `sigmoid(x)` with `using std::exp;` in scope.
//
// Header-only, no heap, no exceptions, no RTTI.
#ifndef HION_TAYLOR_H_
#define HION_TAYLOR_H_

#include <array>
#include <cmath>

#include "hion/scalar.h"

namespace hion {

/// Truncated Taylor series of degree K with normalised coefficients (see file comment).
template <class T, int K>
struct Taylor {
  static_assert(K >= 0, "Taylor degree must be non-negative");
  static constexpr int kDegree = K;
  using Scalar = T;

  /// c[m] = a^(m)(t) / m!.
  std::array<T, K + 1> c;

  /// The zero series.
  Taylor() { c.fill(Constant<T>(0)); }
  /// A constant: value in c[0], all derivatives zero.
  Taylor(const T& value) {  // NOLINT(google-explicit-constructor): constants mix freely.
    c.fill(Constant<T>(0));
    c[0] = value;
  }

  /// The independent variable t itself: the series (t, 1, 0, ..., 0).
  static Taylor Variable(const T& t) {
    Taylor s(t);
    if constexpr (K >= 1) s.c[1] = Constant<T>(1);
    return s;
  }

  T& operator[](int m) { return c[m]; }
  const T& operator[](int m) const { return c[m]; }

  /// The value a(t).
  const T& value() const { return c[0]; }
  /// The m-th time derivative a^(m)(t) = m! c[m]; zero for m > K, as for the truncated
  /// polynomial (and for m < 0).
  T derivative(int m) const {
    if (m < 0 || m > K) return Constant<T>(0);
    double factorial = 1.0;
    for (int j = 2; j <= m; ++j) factorial *= j;
    return Constant<T>(factorial) * c[m];
  }

  Taylor& operator+=(const Taylor& b) {
    for (int m = 0; m <= K; ++m) c[m] += b.c[m];
    return *this;
  }
  Taylor& operator-=(const Taylor& b) {
    for (int m = 0; m <= K; ++m) c[m] -= b.c[m];
    return *this;
  }
  Taylor& operator+=(const T& s) {
    c[0] += s;
    return *this;
  }
  Taylor& operator-=(const T& s) {
    c[0] -= s;
    return *this;
  }
  Taylor& operator*=(const T& s) {
    for (int m = 0; m <= K; ++m) c[m] *= s;
    return *this;
  }
  Taylor& operator/=(const T& s) {
    for (int m = 0; m <= K; ++m) c[m] /= s;
    return *this;
  }
  Taylor& operator*=(const Taylor& b);
  Taylor& operator/=(const Taylor& b);
};

// ---- sums and scalar operations: elementwise -------------------------------------------------

template <class T, int K>
Taylor<T, K> operator-(const Taylor<T, K>& a) {
  Taylor<T, K> r;
  for (int m = 0; m <= K; ++m) r.c[m] = -a.c[m];
  return r;
}
template <class T, int K>
Taylor<T, K> operator+(Taylor<T, K> a, const Taylor<T, K>& b) { return a += b; }
template <class T, int K>
Taylor<T, K> operator-(Taylor<T, K> a, const Taylor<T, K>& b) { return a -= b; }
template <class T, int K>
Taylor<T, K> operator+(Taylor<T, K> a, const T& s) { return a += s; }
template <class T, int K>
Taylor<T, K> operator+(const T& s, Taylor<T, K> a) { return a += s; }
template <class T, int K>
Taylor<T, K> operator-(Taylor<T, K> a, const T& s) { return a -= s; }
template <class T, int K>
Taylor<T, K> operator-(const T& s, const Taylor<T, K>& a) { return -a + s; }
template <class T, int K>
Taylor<T, K> operator*(Taylor<T, K> a, const T& s) { return a *= s; }
template <class T, int K>
Taylor<T, K> operator*(const T& s, Taylor<T, K> a) { return a *= s; }
template <class T, int K>
Taylor<T, K> operator/(Taylor<T, K> a, const T& s) { return a /= s; }

// ---- product and quotient --------------------------------------------------------------------

/// Cauchy product: c_m = sum_{j=0..m} a_j b_{m-j}.
template <class T, int K>
Taylor<T, K> operator*(const Taylor<T, K>& a, const Taylor<T, K>& b) {
  Taylor<T, K> r;
  for (int m = 0; m <= K; ++m) {
    T sum = a.c[0] * b.c[m];
    for (int j = 1; j <= m; ++j) sum += a.c[j] * b.c[m - j];
    r.c[m] = sum;
  }
  return r;
}

/// Quotient: c_m = (a_m - sum_{j=0..m-1} c_j b_{m-j}) / b_0.
template <class T, int K>
Taylor<T, K> operator/(const Taylor<T, K>& a, const Taylor<T, K>& b) {
  Taylor<T, K> r;
  for (int m = 0; m <= K; ++m) {
    T sum = a.c[m];
    for (int j = 0; j < m; ++j) sum -= r.c[j] * b.c[m - j];
    r.c[m] = sum / b.c[0];
  }
  return r;
}

/// Scalar divided by a series.
template <class T, int K>
Taylor<T, K> operator/(const T& s, const Taylor<T, K>& b) { return Taylor<T, K>(s) / b; }

template <class T, int K>
Taylor<T, K>& Taylor<T, K>::operator*=(const Taylor& b) { return *this = *this * b; }
template <class T, int K>
Taylor<T, K>& Taylor<T, K>::operator/=(const Taylor& b) { return *this = *this / b; }

// ---- elementary functions --------------------------------------------------------------------
//
// Each uses an ODE the function satisfies, y' = g(y) a', which gives the ascending recurrence
//   m y_m = sum_{j=1..m} j a_j g_{m-j},
// where g_{m-1} depends only on y_0..y_{m-1}.

namespace internal {
/// Computes y from y' = w a' given y_0 and a rule that updates w_{m} once y_0..y_m are known.
template <class T, int K, class UpdateW>
void SolveLinearOde(const Taylor<T, K>& a, Taylor<T, K>* y, Taylor<T, K>* w, UpdateW update_w) {
  update_w(0);
  for (int m = 1; m <= K; ++m) {
    T sum = a.c[1] * w->c[m - 1];
    for (int j = 2; j <= m; ++j) sum += Constant<T>(j) * a.c[j] * w->c[m - j];
    y->c[m] = sum / Constant<T>(m);
    update_w(m);
  }
}
}  // namespace internal

/// exp: y' = y a'.
template <class T, int K>
Taylor<T, K> exp(const Taylor<T, K>& a) {
  using std::exp;
  Taylor<T, K> y;
  y.c[0] = exp(a.c[0]);
  internal::SolveLinearOde(a, &y, &y, [](int) {});
  return y;
}

/// log: y' = a' / a, computed as the quotient recurrence of a y' = a'.
template <class T, int K>
Taylor<T, K> log(const Taylor<T, K>& a) {
  using std::log;
  Taylor<T, K> y;
  y.c[0] = log(a.c[0]);
  // m a_0 y_m = m a_m - sum_{j=1..m-1} j y_j a_{m-j}.
  for (int m = 1; m <= K; ++m) {
    T sum = Constant<T>(m) * a.c[m];
    for (int j = 1; j < m; ++j) sum -= Constant<T>(j) * y.c[j] * a.c[m - j];
    y.c[m] = sum / (Constant<T>(m) * a.c[0]);
  }
  return y;
}

/// Logistic sigmoid s = 1/(1+e^-a): s' = w a' with w = s(1-s).
///
/// w_0 = s(a_0) s(-a_0) is formed from the two tails separately, so the derivatives stay
/// accurate to full relative precision at |a_0| >> 1, where s_0 - s_0^2 cancels to zero.
template <class T, int K>
Taylor<T, K> sigmoid(const Taylor<T, K>& a) {
  Taylor<T, K> s, w;
  T s0, q0;  // q0 = 1 - s0 without cancellation
  SigmoidPair(a.c[0], &s0, &q0);
  const T one_minus_2s0 = q0 - s0;  // as accurate as 1 - 2 s0; reuses q0
  s.c[0] = s0;
  internal::SolveLinearOde(a, &s, &w, [&](int m) {
    if (m == 0) {
      w.c[0] = s0 * q0;
      return;
    }
    if (m == K) return;  // w_K is not needed: s_m uses w up to w_{m-1}
    // (s - s^2)_m = (1 - 2 s_0) s_m - sum_{j=1..m-1} s_j s_{m-j}
    T sum = one_minus_2s0 * s.c[m];
    for (int j = 1; j < m; ++j) sum -= s.c[j] * s.c[m - j];
    w.c[m] = sum;
  });
  return s;
}

/// SiLU(a) = a * sigmoid(a).
template <class T, int K>
Taylor<T, K> silu(const Taylor<T, K>& a) { return a * sigmoid(a); }

/// tanh: y' = w a' with w = 1 - y^2, w_0 = 4 s(2a_0) s(-2a_0) (no cancellation at |a_0| >> 1).
template <class T, int K>
Taylor<T, K> tanh(const Taylor<T, K>& a) {
  using std::tanh;
  Taylor<T, K> y, w;
  y.c[0] = tanh(a.c[0]);
  const T two_a0 = Constant<T>(2) * a.c[0];
  internal::SolveLinearOde(a, &y, &w, [&](int m) {
    if (m == 0) {
      w.c[0] = Constant<T>(4) * sigmoid(two_a0) * sigmoid(-two_a0);
      return;
    }
    T sum = Constant<T>(-2) * y.c[0] * y.c[m];
    for (int j = 1; j < m; ++j) sum -= y.c[j] * y.c[m - j];
    w.c[m] = sum;
  });
  return y;
}

namespace internal {
/// sin and cos together: s' = c a', c' = -s a'.
template <class T, int K>
void SinCos(const Taylor<T, K>& a, Taylor<T, K>* s, Taylor<T, K>* c) {
  using std::cos;
  using std::sin;
  s->c[0] = sin(a.c[0]);
  c->c[0] = cos(a.c[0]);
  for (int m = 1; m <= K; ++m) {
    T ss = a.c[1] * c->c[m - 1];
    T cc = a.c[1] * s->c[m - 1];
    for (int j = 2; j <= m; ++j) {
      ss += Constant<T>(j) * a.c[j] * c->c[m - j];
      cc += Constant<T>(j) * a.c[j] * s->c[m - j];
    }
    s->c[m] = ss / Constant<T>(m);
    c->c[m] = -cc / Constant<T>(m);
  }
}
}  // namespace internal

template <class T, int K>
Taylor<T, K> sin(const Taylor<T, K>& a) {
  Taylor<T, K> s, c;
  internal::SinCos(a, &s, &c);
  return s;
}
template <class T, int K>
Taylor<T, K> cos(const Taylor<T, K>& a) {
  Taylor<T, K> s, c;
  internal::SinCos(a, &s, &c);
  return c;
}

/// Integer power a^n (n >= 0; n < 0 gives the constant 1) by repeated squaring.
template <class T, int K>
Taylor<T, K> pow(Taylor<T, K> a, int n) {
  Taylor<T, K> r(Constant<T>(1));
  while (n > 0) {
    if (n & 1) r *= a;
    n >>= 1;
    if (n > 0) a *= a;
  }
  return r;
}

/// The series of (t + e)^n about t (n >= 0): c_m = C(n, m) t^(n-m) for m <= n, zero above.
/// Cheaper and exact in structure compared with pow(Taylor::Variable(t), n).
template <class T, int K>
Taylor<T, K> TimePower(const T& t, int n) {
  Taylor<T, K> r;
  T binomial = Constant<T>(1);  // C(n, m)
  for (int m = 0; m <= K && m <= n; ++m) {
    T p = Constant<T>(1);
    for (int j = 0; j < n - m; ++j) p *= t;
    r.c[m] = binomial * p;
    binomial = binomial * Constant<T>(n - m) / Constant<T>(m + 1);
  }
  return r;
}

/// The series of the time derivative: (a')_m = (m+1) a_{m+1}; one degree lower.
template <class T, int K>
Taylor<T, K - 1> Derivative(const Taylor<T, K>& a) {
  static_assert(K >= 1, "the derivative of a degree-0 series is unknown");
  Taylor<T, K - 1> r;
  for (int m = 0; m < K; ++m) r.c[m] = Constant<T>(m + 1) * a.c[m + 1];
  return r;
}

/// The first D+1 coefficients of a (D <= K).
template <int D, class T, int K>
Taylor<T, D> Truncate(const Taylor<T, K>& a) {
  static_assert(D <= K, "cannot extend a series by truncation");
  Taylor<T, D> r;
  for (int m = 0; m <= D; ++m) r.c[m] = a.c[m];
  return r;
}

/// Value of the truncated series at offset e: sum c_m e^m (Horner).
template <class T, int K>
T Evaluate(const Taylor<T, K>& a, const T& e) {
  T r = a.c[K];
  for (int m = K - 1; m >= 0; --m) r = r * e + a.c[m];
  return r;
}

}  // namespace hion

#endif  // HION_TAYLOR_H_
