// Hion — a damped pendulum driven by a torque: m l^2 q'' + b q' + m g l sin(q) = u.
//
// Not in the paper; it is here to show that a new system is one header and nothing else.
#ifndef HION_SYSTEMS_DAMPED_PENDULUM_H_
#define HION_SYSTEMS_DAMPED_PENDULUM_H_

#include <cmath>

#include "hion/system.h"

namespace hion {

/// x = (angle, angular rate); the torque u is the control.
struct DampedPendulum {
  static constexpr const char* kName = "damped_pendulum";
  static constexpr int kPrimitives = 1;
  static constexpr int kOrder = 2;
  static constexpr int kStates = 2;
  static constexpr int kControls = 1;
  static constexpr std::array<bool, kPrimitives> kInvariant{{false}};
  static constexpr std::array<const char*, kStates> kStateNames{{"θ", "θ'"}};
  static constexpr std::array<const char*, kStates> kStateUnits{{"rad", "rad/s"}};
  static constexpr std::array<const char*, kControls> kControlNames{{"torque"}};
  static constexpr std::array<const char*, kControls> kControlUnits{{"N m"}};

  double mass = 1.0;     ///< m, kg
  double length = 1.0;   ///< l, m
  double damping = 0.1;  ///< b, N m s
  double gravity = 9.81; ///< g, m/s^2

  template <class T>
  StateVector<T, kStates> Dynamics(const T& /*t*/, const StateVector<T, kStates>& x,
                                   const ControlVector<T, kControls>& u) const {
    using std::sin;
    const T inertia = Constant<T>(mass * length * length);
    return {x[1], (u[0] - Constant<T>(damping) * x[1] -
                   Constant<T>(mass * gravity * length) * sin(x[0])) / inertia};
  }

  template <class T>
  ControlVector<T, kControls> Control(const T& /*t*/,
                                      const DerivativeVector<T, kPrimitives, kOrder>& xbar) const {
    using std::sin;
    return {Constant<T>(mass * length * length) * xbar[2] + Constant<T>(damping) * xbar[1] +
            Constant<T>(mass * gravity * length) * sin(xbar[0])};
  }

  template <class Visitor>
  void VisitConstants(Visitor&& visit) {
    visit("mass", mass);
    visit("length", length);
    visit("damping", damping);
    visit("gravity", gravity);
  }
};

}  // namespace hion

#endif  // HION_SYSTEMS_DAMPED_PENDULUM_H_
