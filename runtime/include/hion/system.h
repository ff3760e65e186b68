// Hion — what a dynamical system provides.
//
// A system is one header with one struct (see systems/ for the three shipped ones). Nothing else
// in Hion changes when a system is added. The struct provides:
//
//   static constexpr const char* kName;          identifier used in weights files
//   static constexpr int kPrimitives;            p: primitive (order-0) states q_0..q_{p-1}
//   static constexpr int kOrder;                 k: order of the ODE in each primitive state
//   static constexpr int kStates;                n = p * k first-order states
//   static constexpr int kControls;              m: controls, one per ODE
//   static constexpr std::array<bool, p> kInvariant;   primitives the dynamics do not depend on
//                                                      (paper, Definition 1 / Theorem 2)
//
//   template <class T> StateVector<T, n> Dynamics(const T& t, const StateVector<T, n>& x,
//                                                 const ControlVector<T, m>& u) const;   // f
//   template <class T> ControlVector<T, m> Control(const T& t,
//                                                  const DerivativeVector<T, p, k>& xbar) const;
//                                                  // F_u: the ODE solved for u
//   template <class Visitor> void VisitConstants(Visitor&& v);   // v(name, double&) per constant
//
// and optionally, for plots and reports (each may be left out; the tools then say "x_i", "u_j"
// and give no unit):
//
//   static constexpr std::array<const char*, n> kStateNames, kStateUnits;    // "θ", "rad"
//   static constexpr std::array<const char*, m> kControlNames, kControlUnits;  // "u", "N m"
//
// State layout is derivative-major: x[d * p + i] is the d-th time derivative of primitive q_i,
// d < k. DerivativeVector extends it with the k-th derivatives (d <= k), the paper's x̄.
//
// All functions are templated on the scalar so one definition serves float and double on the
// target, ceres::Jet in the trainer, and hion::Taylor in the T-mano forward pass. Write
// constants as Constant<T>(c) and call math functions unqualified (`using std::sin;`).
#ifndef HION_SYSTEM_H_
#define HION_SYSTEM_H_

#include <array>
#include <type_traits>

#include "hion/scalar.h"

namespace hion {

/// First-order state x (n entries, derivative-major).
template <class T, int N>
using StateVector = std::array<T, N>;

/// Control u (m entries).
template <class T, int M>
using ControlVector = std::array<T, M>;

/// The primitive states and their derivatives up to order k: x̄ = [q, q', ..., q^(k)].
template <class T, int P, int K>
using DerivativeVector = std::array<T, P * (K + 1)>;

/// Reference values x_r, one per referenced state.
template <class T, int R>
using ReferenceVector = std::array<T, R>;

/// Which first-order states the reference x_r refers to: x_r[j] is the target of x[indices[j]].
template <int R>
using ReferencedStates = std::array<int, R>;

namespace internal {
template <class S, class = void> struct HasStateNames : std::false_type {};
template <class S> struct HasStateNames<S, std::void_t<decltype(S::kStateNames)>> : std::true_type {};
template <class S, class = void> struct HasStateUnits : std::false_type {};
template <class S> struct HasStateUnits<S, std::void_t<decltype(S::kStateUnits)>> : std::true_type {};
template <class S, class = void> struct HasControlNames : std::false_type {};
template <class S> struct HasControlNames<S, std::void_t<decltype(S::kControlNames)>> : std::true_type {};
template <class S, class = void> struct HasControlUnits : std::false_type {};
template <class S> struct HasControlUnits<S, std::void_t<decltype(S::kControlUnits)>> : std::true_type {};
}  // namespace internal

/// The name a system gives its state x[i] (kStateNames), or nullptr where it gives none.
template <class System>
constexpr const char* StateName(int i) {
  if constexpr (internal::HasStateNames<System>::value) return System::kStateNames[i];
  else return nullptr;
}
/// The unit of x[i] (kStateUnits), or nullptr.
template <class System>
constexpr const char* StateUnit(int i) {
  if constexpr (internal::HasStateUnits<System>::value) return System::kStateUnits[i];
  else return nullptr;
}
/// The name of the control u[j] (kControlNames), or nullptr.
template <class System>
constexpr const char* ControlName(int j) {
  if constexpr (internal::HasControlNames<System>::value) return System::kControlNames[j];
  else return nullptr;
}
/// The unit of u[j] (kControlUnits), or nullptr.
template <class System>
constexpr const char* ControlUnit(int j) {
  if constexpr (internal::HasControlUnits<System>::value) return System::kControlUnits[j];
  else return nullptr;
}

}  // namespace hion

#endif  // HION_SYSTEM_H_
