// Hion — the transient cost (Lagrangian) L(t, x, x_r, u).
#ifndef HION_COST_H_
#define HION_COST_H_

#include <array>
#include <type_traits>
#include <utility>

#include "hion/scalar.h"
#include "hion/system.h"

namespace hion {

/// The quadratic Lagrangian that covers all of the paper's costs:
///
///   L = sum_i state_weight[i] x_i^2
///     + sum_j error_weight[j] (x_{referenced[j]} - x_r[j])^2
///     + sum_c control_weight[c] u_c^2.
///
/// N states, M controls, R referenced states (the size of x_r). See the factory functions below
/// for the paper's four costs.
template <int N, int M, int R>
struct QuadraticCost {
  static constexpr int kStates = N;
  static constexpr int kControls = M;
  static constexpr int kReferenced = R;

  ReferencedStates<R> referenced{};
  std::array<double, N> state_weight{};
  std::array<double, R> error_weight{};
  std::array<double, M> control_weight{};

  template <class T>
  T operator()(const T& /*t*/, const StateVector<T, N>& x, const ReferenceVector<T, R>& x_r,
               const ControlVector<T, M>& u) const {
    T sum = Constant<T>(0);
    for (int i = 0; i < N; ++i) {
      if (state_weight[i] != 0.0) sum += Constant<T>(state_weight[i]) * x[i] * x[i];
    }
    for (int j = 0; j < R; ++j) {
      if (error_weight[j] != 0.0) {
        const T e = x[referenced[j]] - x_r[j];
        sum += Constant<T>(error_weight[j]) * e * e;
      }
    }
    for (int c = 0; c < M; ++c) {
      if (control_weight[c] != 0.0) sum += Constant<T>(control_weight[c]) * u[c] * u[c];
    }
    return sum;
  }

  /// True when L does not change if the referenced primitive `state` and its reference are shifted
  /// together: the condition under which T-mano's invariant mask keeps the solution optimal (the
  /// dynamics' invariance alone, Theorem 2, is not enough when L penalises that state itself).
  bool IsShiftInvariant(int state) const { return state_weight[state] == 0.0; }
};

/// The paper's costs for second-order systems with x = (q, q') and x_r the target of q.
using SecondOrderCost = QuadraticCost<2, 1, 1>;

/// L = u^2 / 2 + q'^2: minimal control and speed (double integrator, paper Eq. 13).
inline SecondOrderCost ControlAndSpeedCost() {
  SecondOrderCost c;
  c.referenced = {0};
  c.state_weight = {0.0, 1.0};
  c.control_weight = {0.5};
  return c;
}

/// L = kappa q'^2: minimal speed (Van der Pol, paper Eq. 16).
inline SecondOrderCost SpeedCost(double kappa) {
  SecondOrderCost c;
  c.referenced = {0};
  c.state_weight = {0.0, kappa};
  return c;
}

/// L = kappa (q - x_r)^2: tracking (Van der Pol, paper Eq. 17).
inline SecondOrderCost TrackingCost(double kappa) {
  SecondOrderCost c;
  c.referenced = {0};
  c.error_weight = {kappa};
  return c;
}

/// L = (q - x_r)^2 + q'^2 / 10: tracking with little speed (the comparison, paper Eq. 18).
inline SecondOrderCost TrackingAndSpeedCost() {
  SecondOrderCost c;
  c.referenced = {0};
  c.state_weight = {0.0, 0.1};
  c.error_weight = {1.0};
  return c;
}

namespace internal {
/// Whether a cost has per-control weights (QuadraticCost::control_weight).
template <class Cost, class = void>
struct HasControlWeight : std::false_type {};
template <class Cost>
struct HasControlWeight<Cost, std::void_t<decltype(std::declval<Cost&>().control_weight[0])>>
    : std::true_type {};
}  // namespace internal

/// The weight of u_c² in `cost` where it has per-control weights (QuadraticCost), else 0.
template <class Cost>
double ControlWeightOf(const Cost& cost, int c) {
  if constexpr (internal::HasControlWeight<Cost>::value) {
    return cost.control_weight[c];
  } else {
    (void)cost;
    (void)c;
    return 0.0;
  }
}

}  // namespace hion

#endif  // HION_COST_H_
