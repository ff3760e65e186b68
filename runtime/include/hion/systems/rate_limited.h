// Hion — a rate-limited version of any system: the command u becomes part of the state and
// its rate v = u' the new control (issue #16, part 2).
//
// For a system of order k in its p primitives, ẋ = f(t, x, u) with u = F_u(t, x̄), the wrapped
// system is of order k + 1: its state is the inner state and the k-th derivatives,
//
//   x_w = (q, q', …, q^(k))        (derivative-major, as every system's state; n_w = p (k + 1)),
//
// and its control is v = u'. The last block of x_w is q^(k) = f_k(t, x, u), so x_w holds u
// implicitly: u = F_u(t, x_w) (the inner control definition at x̄ = x_w), and a firmware loop
// that knows its last command u_last observes x_w = (x, f_k(t, x, u_last)) (ObservedState).
// Then
//
//   d/dt q^(k) = d/dt f_k(t, x, u) = ∂f_k/∂t + ∂f_k/∂x ẋ + ∂f_k/∂u v,
//   v          = d/dt F_u(t, x̄)     = ∂F_u/∂t + ∂F_u/∂x̄ x̄',
//
// both computed by one forward-mode derivative (hion::Taylor of degree 1) through the inner
// system's own templates, so the wrapper is exact for any inner system and needs nothing from
// it beyond the system interface (hion/system.h).
//
// Why: a plan of the wrapped system moves u continuously, so the command never jumps — not at
// an observation, not at a reference change — and a cost ρ v² (QuadraticCost's control weight
// of the wrapped system) or a bound on v limits how fast it moves. The inner cost's control
// weight cannot be carried over (u is a non-linear function of x_w); weights on the new
// states q^(k) can be given instead.
#ifndef HION_SYSTEMS_RATE_LIMITED_H_
#define HION_SYSTEMS_RATE_LIMITED_H_

#include <array>
#include <cstddef>

#include "hion/system.h"
#include "hion/taylor.h"

namespace hion {
namespace internal {

constexpr std::size_t NameLength(const char* s) {
  std::size_t n = 0;
  while (s[n] != '\0') ++n;
  return n;
}

/// "rate_limited_" + Inner::kName, as a constant.
template <class Inner>
struct RateLimitedName {
  static constexpr char kPrefix[] = "rate_limited_";
  static constexpr std::size_t kSize = sizeof(kPrefix) - 1 + NameLength(Inner::kName) + 1;
  static constexpr std::array<char, kSize> Make() {
    std::array<char, kSize> out{};
    std::size_t n = 0;
    for (std::size_t i = 0; kPrefix[i] != '\0'; ++i) out[n++] = kPrefix[i];
    for (std::size_t i = 0; Inner::kName[i] != '\0'; ++i) out[n++] = Inner::kName[i];
    out[n] = '\0';
    return out;
  }
  static constexpr std::array<char, kSize> kValue = Make();
};

}  // namespace internal

/// `Inner` with its command made a state and the command's rate the control (file comment).
///
///   using SmoothVanDerPol = RateLimited<VanDerPol>;      // kName "rate_limited_van_der_pol"
///   SmoothVanDerPol s;  s.inner.mu = 1.0;
///   auto x_w = s.ObservedState(t, x, u_last);            // what the controller observes
template <class Inner>
struct RateLimited {
  static constexpr const char* kName = internal::RateLimitedName<Inner>::kValue.data();
  static constexpr int kPrimitives = Inner::kPrimitives;
  static constexpr int kOrder = Inner::kOrder + 1;
  static constexpr int kStates = kPrimitives * kOrder;
  static constexpr int kControls = Inner::kControls;
  static constexpr std::array<bool, kPrimitives> kInvariant = Inner::kInvariant;

  /// The wrapped system and its constants (VisitConstants gives the inner ones, same names).
  Inner inner;

  template <class T>
  StateVector<T, kStates> Dynamics(const T& t, const StateVector<T, kStates>& x,
                                   const ControlVector<T, kControls>& v) const {
    constexpr int p = kPrimitives, n = Inner::kStates;
    using D = Taylor<T, 1>;
    // The inner state and its rate (x_w's next derivatives), the command and its rate v.
    StateVector<D, n> xi;
    for (int j = 0; j < n; ++j) {
      xi[j].c[0] = x[j];
      xi[j].c[1] = x[j + p];
    }
    const ControlVector<T, kControls> u = Command(t, x);
    ControlVector<D, kControls> ui;
    for (int c = 0; c < kControls; ++c) {
      ui[c].c[0] = u[c];
      ui[c].c[1] = v[c];
    }
    const StateVector<D, n> f = inner.Dynamics(D::Variable(t), xi, ui);
    StateVector<T, kStates> out;
    for (int j = 0; j < n; ++j) out[j] = x[j + p];
    for (int i = 0; i < p; ++i) out[n + i] = f[n - p + i].c[1];
    return out;
  }

  template <class T>
  ControlVector<T, kControls> Control(const T& t,
                                      const DerivativeVector<T, kPrimitives, kOrder>& xbar) const {
    constexpr int p = kPrimitives, inner_size = p * (Inner::kOrder + 1);
    using D = Taylor<T, 1>;
    DerivativeVector<D, kPrimitives, Inner::kOrder> xi;
    for (int j = 0; j < inner_size; ++j) {
      xi[j].c[0] = xbar[j];
      xi[j].c[1] = xbar[j + p];
    }
    const ControlVector<D, kControls> u = inner.Control(D::Variable(t), xi);
    ControlVector<T, kControls> v;
    for (int c = 0; c < kControls; ++c) v[c] = u[c].c[1];
    return v;
  }

  /// The command the state x_w implies: u = F_u(t, x_w).
  template <class T>
  ControlVector<T, kControls> Command(const T& t, const StateVector<T, kStates>& x) const {
    return inner.Control(t, x);
  }

  /// x_w of the inner state x under the command u: (x, f_k(t, x, u)).
  template <class T>
  StateVector<T, kStates> ObservedState(const T& t, const StateVector<T, Inner::kStates>& x,
                                        const ControlVector<T, kControls>& u) const {
    constexpr int p = kPrimitives, n = Inner::kStates;
    const StateVector<T, n> f = inner.Dynamics(t, x, u);
    StateVector<T, kStates> out;
    for (int j = 0; j < n; ++j) out[j] = x[j];
    for (int i = 0; i < p; ++i) out[n + i] = f[n - p + i];
    return out;
  }

  template <class Visitor>
  void VisitConstants(Visitor&& visit) {
    inner.VisitConstants(visit);
  }
};

}  // namespace hion

#endif  // HION_SYSTEMS_RATE_LIMITED_H_
