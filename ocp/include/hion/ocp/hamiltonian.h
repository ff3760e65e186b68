// Hion — the Hamiltonian of the optimal-control problem and its partial derivatives.
//
//   H(t, x, u, lambda) = L(t, x, x_r, u) + lambda^T f(t, x, u)
//
// dH/dx and dH/du come from one forward-mode pass with ceres::Jet over (x, u): nothing is
// differentiated by hand, so a new system or cost needs no derivative code. The scalar T may
// itself be a ceres::Jet (the trainer differentiates these gradients again with respect to the
// network weights); Jet-of-Jet is the nesting depth Ceres 2.1 supports.
//
// Host-side: needs Ceres' header-only <ceres/jet.h>. Firmware does not include this file.
// No heap, no exceptions, no RTTI.
#ifndef HION_OCP_HAMILTONIAN_H_
#define HION_OCP_HAMILTONIAN_H_

#include <array>

#include <ceres/jet.h>

#include "hion/system.h"

namespace hion::ocp {

/// H = L + lambda^T f at one point.
template <class System, class Cost, class T>
T Hamiltonian(const System& system, const Cost& cost, const T& t,
              const StateVector<T, System::kStates>& x,
              const ReferenceVector<T, Cost::kReferenced>& x_r,
              const ControlVector<T, System::kControls>& u,
              const StateVector<T, System::kStates>& lambda) {
  const StateVector<T, System::kStates> f = system.Dynamics(t, x, u);
  T h = cost(t, x, x_r, u);
  for (int i = 0; i < System::kStates; ++i) h += lambda[i] * f[i];
  return h;
}

/// Partial derivatives of H at one point.
template <class T, int N, int M>
struct HamiltonianGradient {
  StateVector<T, N> dx;    ///< dH/dx: the co-state equation is lambda' = -dH/dx
  ControlVector<T, M> du;  ///< dH/du: zero on an optimal (non-singular) arc
};

/// dH/dx and dH/du by forward-mode differentiation with ceres::Jet<T, n + m>.
template <class System, class Cost, class T>
HamiltonianGradient<T, System::kStates, System::kControls> HamiltonianGradients(
    const System& system, const Cost& cost, const T& t,
    const StateVector<T, System::kStates>& x,
    const ReferenceVector<T, Cost::kReferenced>& x_r,
    const ControlVector<T, System::kControls>& u,
    const StateVector<T, System::kStates>& lambda) {
  constexpr int N = System::kStates, M = System::kControls, R = Cost::kReferenced;
  using J = ceres::Jet<T, N + M>;
  StateVector<J, N> xj, lj;
  ControlVector<J, M> uj;
  ReferenceVector<J, R> rj;
  for (int i = 0; i < N; ++i) {
    xj[i] = J(x[i], i);
    lj[i] = J(lambda[i]);
  }
  for (int c = 0; c < M; ++c) uj[c] = J(u[c], N + c);
  for (int j = 0; j < R; ++j) rj[j] = J(x_r[j]);
  const J h = Hamiltonian(system, cost, J(t), xj, rj, uj, lj);
  HamiltonianGradient<T, N, M> g;
  for (int i = 0; i < N; ++i) g.dx[i] = h.v[i];
  for (int c = 0; c < M; ++c) g.du[c] = h.v[N + c];
  return g;
}

}  // namespace hion::ocp

#endif  // HION_OCP_HAMILTONIAN_H_
