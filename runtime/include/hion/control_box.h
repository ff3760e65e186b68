// Hion — bounds on the controls of a problem: u_min <= u <= u_max, per control.
//
// A problem with bounds is solved by Pontryagin's principle with u minimising the Hamiltonian
// over the box (docs/method.md §3): the trainer's stationarity residual is then the natural
// residual u − Π(u − ∂H/∂u) (pmp_residuals.h), which is ∂H/∂u itself where u is unbounded.
#ifndef HION_CONTROL_BOX_H_
#define HION_CONTROL_BOX_H_

#include <array>
#include <limits>

#include "hion/scalar.h"

namespace hion {

/// Per-control bounds; ±infinity where a control is unbounded on that side (the default).
template <int M>
struct ControlBox {
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();
  std::array<double, M> min = Filled(-kInfinity);
  std::array<double, M> max = Filled(kInfinity);

  /// Whether control c has a bound on either side.
  bool Bounded(int c) const { return min[c] != -kInfinity || max[c] != kInfinity; }
  /// Whether any control has a bound.
  bool AnyBounded() const {
    for (int c = 0; c < M; ++c)
      if (Bounded(c)) return true;
    return false;
  }
  /// Π(v): v clamped to [min[c], max[c]]. On a ceres::Jet the comparison is of the value, so a
  /// clamped result is the constant bound (derivative 0) and an inside one v itself.
  template <class T>
  T Project(int c, const T& v) const {
    const T lo = Constant<T>(min[c]), hi = Constant<T>(max[c]);
    if (v < lo) return lo;
    if (v > hi) return hi;
    return v;
  }

 private:
  static constexpr std::array<double, M> Filled(double value) {
    std::array<double, M> a{};
    for (double& x : a) x = value;
    return a;
  }
};

}  // namespace hion

#endif  // HION_CONTROL_BOX_H_
