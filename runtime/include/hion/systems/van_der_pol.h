// Hion — the forced Van der Pol oscillator q'' - mu (1 - q^2) q' + q = u (paper §4.1).
#ifndef HION_SYSTEMS_VAN_DER_POL_H_
#define HION_SYSTEMS_VAN_DER_POL_H_

#include "hion/system.h"

namespace hion {

/// x = (q, q'), f = (x_1, mu (1 - x_0^2) x_1 - x_0 + u). The paper uses mu = 1.
struct VanDerPol {
  static constexpr const char* kName = "van_der_pol";
  static constexpr int kPrimitives = 1;
  static constexpr int kOrder = 2;
  static constexpr int kStates = 2;
  static constexpr int kControls = 1;
  static constexpr std::array<bool, kPrimitives> kInvariant{{false}};
  // The paper's variables, dimensionless.
  static constexpr std::array<const char*, kStates> kStateNames{{"q", "q'"}};
  static constexpr std::array<const char*, kControls> kControlNames{{"u"}};

  /// Strength of the non-linear damping.
  double mu = 1.0;

  template <class T>
  StateVector<T, kStates> Dynamics(const T& /*t*/, const StateVector<T, kStates>& x,
                                   const ControlVector<T, kControls>& u) const {
    const T one = Constant<T>(1);
    return {x[1], Constant<T>(mu) * (one - x[0] * x[0]) * x[1] - x[0] + u[0]};
  }

  template <class T>
  ControlVector<T, kControls> Control(const T& /*t*/,
                                      const DerivativeVector<T, kPrimitives, kOrder>& xbar) const {
    const T one = Constant<T>(1);
    return {xbar[2] - Constant<T>(mu) * (one - xbar[0] * xbar[0]) * xbar[1] + xbar[0]};
  }

  template <class Visitor>
  void VisitConstants(Visitor&& visit) {
    visit("mu", mu);
  }
};

}  // namespace hion

#endif  // HION_SYSTEMS_VAN_DER_POL_H_
