// Hion — one classic Runge–Kutta step, the integrator of every model and plant in Hion: the
// controller's prediction under a clamped command, the simulated plants, the direct
// transcription and the baselines.
//
// One operation order for all of them, so that a plant, a transcription and a controller that
// integrate the same ODE with the same step agree bit for bit:
//
//   k1 = f(t, x)                  k2 = f(t + h/2, x + (h/2) k1)
//   k3 = f(t + h/2, x + (h/2) k2)  k4 = f(t + h, x + h k3)
//   x(t + h) = x + (h/6) (k1 + 2 (k2 + k3) + k4)
//
// Header-only, no heap, no exceptions, no RTTI.
#ifndef HION_RK4_H_
#define HION_RK4_H_

#include <array>
#include <cstddef>
#include <type_traits>

#include "hion/scalar.h"
#include "hion/system.h"

namespace hion {

namespace internal {
/// A time or step coefficient as a T: itself when Time is T, else Constant<T>.
template <class T, class Time>
T Rk4AsScalar(Time c) {
  if constexpr (std::is_same_v<T, Time>) {
    return c;
  } else {
    return Constant<T>(static_cast<double>(c));
  }
}
}  // namespace internal

/// One RK4 step of x' = f(t, x) over [t, t + h]: x(t + h). f(time, y) returns the derivative as
/// a std::array<T, N> and is called four times, at the stages in the order above (so that a
/// caller can weight each stage's running cost by h/6, h/3, h/3, h/6). T is the state's scalar
/// (float, double, ceres::Jet); Time that of t and h (T itself, or double for a Jet state); the
/// coefficients are h / 2, h and h / 6 computed in Time, then made T.
template <class T, std::size_t N, class Time, class Derivative>
std::array<T, N> Rk4Step(Derivative&& f, Time t, Time h, const std::array<T, N>& x) {
  const T half = internal::Rk4AsScalar<T>(h / Time(2));
  const T full = internal::Rk4AsScalar<T>(h);
  const T sixth = internal::Rk4AsScalar<T>(h / Time(6));
  std::array<T, N> y;
  const std::array<T, N> k1 = f(t, x);
  for (std::size_t i = 0; i < N; ++i) y[i] = x[i] + half * k1[i];
  const std::array<T, N> k2 = f(t + h / Time(2), y);
  for (std::size_t i = 0; i < N; ++i) y[i] = x[i] + half * k2[i];
  const std::array<T, N> k3 = f(t + h / Time(2), y);
  for (std::size_t i = 0; i < N; ++i) y[i] = x[i] + full * k3[i];
  const std::array<T, N> k4 = f(t + h, y);
  const T two = Constant<T>(2);
  for (std::size_t i = 0; i < N; ++i) y[i] = x[i] + sixth * (k1[i] + two * (k2[i] + k3[i]) + k4[i]);
  return y;
}

/// One RK4 step of a system (hion/system.h) with the control u held over [t, t + h].
template <class System, class T, class Time>
StateVector<T, System::kStates> Rk4Step(const System& system,
                                        const ControlVector<T, System::kControls>& u, Time t,
                                        Time h, const StateVector<T, System::kStates>& x) {
  return Rk4Step(
      [&](Time time, const StateVector<T, System::kStates>& y) {
        return system.Dynamics(internal::Rk4AsScalar<T>(time), y, u);
      },
      t, h, x);
}

}  // namespace hion

#endif  // HION_RK4_H_
