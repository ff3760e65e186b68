// Hion — scalar activation functions shared by every scalar type (float, double, ceres::Jet).
//
// Header-only, no heap, no exceptions, no RTTI.
#ifndef HION_SCALAR_H_
#define HION_SCALAR_H_

#include <cmath>
#include <type_traits>
#include <utility>

namespace hion {

/// The constant x as a T. Works for arithmetic types and, recursively, for any scalar type that
/// names its underlying scalar as T::Scalar and is explicitly constructible from it (ceres::Jet,
/// hion::Taylor) — including nested Jets, where T(x) from a double does not compile.
template <class T>
T Constant(double x) {
  if constexpr (std::is_arithmetic_v<T>) {
    return static_cast<T>(x);
  } else {
    return T(Constant<typename T::Scalar>(x));
  }
}

namespace internal {
template <class T, class = void> struct HasJetValue : std::false_type {};
template <class T> struct HasJetValue<T, std::void_t<decltype(std::declval<const T&>().a)>>
    : std::true_type {};
}  // namespace internal

/// The value of x as a double: x itself, or recursively the value part of a ceres::Jet (x.a) or
/// of a hion::Taylor series (x.c[0]); what a function of data that is not differentiated sees.
template <class T>
double ValueOf(const T& x) {
  if constexpr (std::is_arithmetic_v<T>) {
    return static_cast<double>(x);
  } else if constexpr (internal::HasJetValue<T>::value) {
    return ValueOf(x.a);
  } else {
    return ValueOf(x.c[0]);
  }
}

/// Logistic sigmoid 1/(1+e^-x), evaluated on the side where the exponential cannot overflow,
/// so that both tails keep full relative precision (sigmoid(-50) ~ 2e-22, not 0).
template <class T>
T sigmoid(const T& x) {
  using std::exp;
  const T one = Constant<T>(1);
  if (x >= Constant<T>(0)) return one / (one + exp(-x));
  const T e = exp(x);
  return e / (one + e);
}

/// sigmoid(x) and sigmoid(-x) = 1 - sigmoid(x) together, from one exponential: e = exp(-|x|)
/// lies in (0, 1] (no overflow), sigmoid(|x|) = 1/(1+e) and sigmoid(-|x|) = e/(1+e), so both
/// keep full relative precision in either tail. The results are bit-identical to sigmoid(x) and
/// sigmoid(-x) (low is e/(1+e), not e * high), so the trainer, which uses this through
/// sigmoid(Taylor), reproduces the shipped weights.
template <class T>
void SigmoidPair(const T& x, T* s, T* r) {
  using std::exp;
  const T one = Constant<T>(1);
  const bool positive = x >= Constant<T>(0);
  const T e = positive ? T(exp(-x)) : T(exp(x));
  const T high = one / (one + e);
  const T low = e / (one + e);
  *s = positive ? high : low;
  *r = positive ? low : high;
}

/// SiLU (swish) x * sigmoid(x), the activation of the paper's networks.
template <class T>
T silu(const T& x) { return x * sigmoid(x); }

}  // namespace hion

#endif  // HION_SCALAR_H_
