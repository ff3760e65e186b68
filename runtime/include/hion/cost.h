// Hion — the transient cost (Lagrangian) L(t, x, x_r, u).
#ifndef HION_COST_H_
#define HION_COST_H_

#include <array>
#include <type_traits>
#include <utility>

#include "hion/scalar.h"
#include "hion/system.h"

namespace hion {

/// The input that holds a system at rest on a reference: u_eq(x_r) = F_u(x̄), the system's
/// control definition (hion/system.h) at x̄ = 0 but for x̄[referenced[j]] = x_r[j]. On Van der
/// Pol u_eq = x_r, on the double integrator 0, on the damped pendulum m g l sin(x_r).
///
/// Kept system-independent, so that QuadraticCost stays one type for every system: it holds a
/// copy of the system's constants (VisitConstants) and a function that rebuilds the system from
/// them. Empty (the default): u_eq = 0. Heap-free and copyable.
template <int M, int R>
class EquilibriumInput {
 public:
  /// The most constants a system may have for its equilibrium input to be kept here.
  static constexpr int kMaxConstants = 32;

  /// Makes this u_eq of `system` at rest on the states `referenced`. False, and nothing
  /// changed, if the system has more than kMaxConstants constants.
  template <class System>
  bool Set(System system, const ReferencedStates<R>& referenced) {
    static_assert(System::kControls == M, "the system's controls are not the cost's");
    std::array<double, kMaxConstants> constants{};
    int count = 0;
    system.VisitConstants([&](const auto& /*name*/, double& value) {
      if (count < kMaxConstants) constants[count] = value;
      ++count;
    });
    if (count > kMaxConstants) return false;
    constants_ = constants;
    referenced_ = referenced;
    function_ = [](const std::array<double, kMaxConstants>& saved,
                   const ReferencedStates<R>& states,
                   const ReferenceVector<double, R>& x_r) -> ControlVector<double, M> {
      System rebuilt{};
      int i = 0;
      rebuilt.VisitConstants([&](const auto& /*name*/, double& value) { value = saved[i++]; });
      DerivativeVector<double, System::kPrimitives, System::kOrder> at_rest{};
      for (int j = 0; j < R; ++j) at_rest[states[j]] = x_r[j];
      return rebuilt.Control(0.0, at_rest);
    };
    return true;
  }

  /// True when u_eq = 0 (nothing was Set).
  bool empty() const { return function_ == nullptr; }

  /// u_eq(x_r).
  ControlVector<double, M> operator()(const ReferenceVector<double, R>& x_r) const {
    if (function_ == nullptr) return {};
    return function_(constants_, referenced_, x_r);
  }

 private:
  using Function = ControlVector<double, M> (*)(const std::array<double, kMaxConstants>&,
                                                const ReferencedStates<R>&,
                                                const ReferenceVector<double, R>&);
  Function function_ = nullptr;
  std::array<double, kMaxConstants> constants_{};
  ReferencedStates<R> referenced_{};
};

/// The quadratic Lagrangian that covers all of the paper's costs:
///
///   L = sum_i state_weight[i] x_i^2
///     + sum_j error_weight[j] (x_{referenced[j]} - x_r[j])^2
///     + sum_c control_weight[c] (u_c - u_origin,c(x_r))^2,
///
/// u_origin = 0 (the paper's costs) or, with control_origin set, the input that holds the system
/// at rest on the reference. N states, M controls, R referenced states (the size of x_r). See the factory functions below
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
  /// Where the control terms are measured from. Empty (the default): from 0. Set: from the
  /// input that holds the system at rest on the reference, so that L vanishes there and a
  /// receding loop can settle on it; with a term on u itself a loop settles where that term
  /// balances the error term (Van der Pol with error weight 1: at x_r / (1 + w), not x_r).
  /// x_r enters u_origin as data: L's derivative in x_r through u_origin is not carried.
  EquilibriumInput<M, R> control_origin;

  /// u_origin(x_r), the point each control term is measured from.
  template <class T>
  ControlVector<double, M> ControlOrigin(const ReferenceVector<T, R>& x_r) const {
    if (control_origin.empty()) return {};
    ReferenceVector<double, R> values{};
    for (int j = 0; j < R; ++j) values[j] = ValueOf(x_r[j]);
    return control_origin(values);
  }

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
    if (control_origin.empty()) {  // the paper's costs, evaluated as they always were
      for (int c = 0; c < M; ++c) {
        if (control_weight[c] != 0.0) sum += Constant<T>(control_weight[c]) * u[c] * u[c];
      }
    } else {
      const ControlVector<double, M> origin = ControlOrigin(x_r);
      for (int c = 0; c < M; ++c) {
        if (control_weight[c] != 0.0) {
          const T d = u[c] - Constant<T>(origin[c]);
          sum += Constant<T>(control_weight[c]) * d * d;
        }
      }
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
/// Whether a cost measures its control terms from an origin (QuadraticCost::ControlOrigin).
template <class Cost, class = void>
struct HasControlOrigin : std::false_type {};
template <class Cost>
struct HasControlOrigin<Cost, std::void_t<decltype(std::declval<const Cost&>().ControlOrigin(
                                  ReferenceVector<double, Cost::kReferenced>{}))>>
    : std::true_type {};
}  // namespace internal

/// The point `cost` measures its control terms from at x_r (QuadraticCost::ControlOrigin), else 0.
template <class Cost, class T>
ControlVector<double, Cost::kControls> ControlOriginOf(
    const Cost& cost, const ReferenceVector<T, Cost::kReferenced>& x_r) {
  if constexpr (internal::HasControlOrigin<Cost>::value) {
    return cost.ControlOrigin(x_r);
  } else {
    (void)cost;
    (void)x_r;
    return {};
  }
}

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
