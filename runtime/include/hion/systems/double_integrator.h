// Hion — the double integrator q'' = u (paper §4.1, "second-order linear system").
#ifndef HION_SYSTEMS_DOUBLE_INTEGRATOR_H_
#define HION_SYSTEMS_DOUBLE_INTEGRATOR_H_

#include "hion/system.h"

namespace hion {

/// A free mass under a force: x = (position, velocity), f = (x_1, u), F_u = q''.
/// The dynamics do not depend on the position, so T-mano's invariant mask applies to it.
struct DoubleIntegrator {
  static constexpr const char* kName = "double_integrator";
  static constexpr int kPrimitives = 1;
  static constexpr int kOrder = 2;
  static constexpr int kStates = 2;
  static constexpr int kControls = 1;
  static constexpr std::array<bool, kPrimitives> kInvariant{{true}};
  // The paper's variables, dimensionless.
  static constexpr std::array<const char*, kStates> kStateNames{{"q", "q'"}};
  static constexpr std::array<const char*, kControls> kControlNames{{"u"}};

  template <class T>
  StateVector<T, kStates> Dynamics(const T& /*t*/, const StateVector<T, kStates>& x,
                                   const ControlVector<T, kControls>& u) const {
    return {x[1], u[0]};
  }

  template <class T>
  ControlVector<T, kControls> Control(const T& /*t*/,
                                      const DerivativeVector<T, kPrimitives, kOrder>& xbar) const {
    return {xbar[2]};
  }

  template <class Visitor>
  void VisitConstants(Visitor&& /*visit*/) {}
};

}  // namespace hion

#endif  // HION_SYSTEMS_DOUBLE_INTEGRATOR_H_
