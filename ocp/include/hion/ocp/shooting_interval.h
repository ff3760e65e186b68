// Hion OCP — one shooting interval of the direct transcription (direct_transcription.h): its RK4
// integration with the running cost's stage weights, and the linear interpolation of node values
// on the grid. The receding-horizon baselines and hion-sim use them on their own.
#ifndef HION_OCP_SHOOTING_INTERVAL_H_
#define HION_OCP_SHOOTING_INTERVAL_H_

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

#include "hion/rk4.h"
#include "hion/scalar.h"
#include "hion/system.h"

namespace hion::ocp {

/// Integrates x' = f(t, x, u) over [t0, t0 + h] with `substeps` RK4 steps, u constant, and calls
/// stage(weight, t, y) at each RK4 stage with the weight that stage's running cost carries in
/// the RK4 step of the augmented state (dt/6, dt/3, dt/3, dt/6). Returns x(t0 + h).
template <class System, class T, class Stage>
StateVector<T, System::kStates> IntegrateInterval(
    const System& system, double t0, double h, int substeps, StateVector<T, System::kStates> x,
    const ControlVector<T, System::kControls>& u, Stage&& stage) {
  using Vec = StateVector<T, System::kStates>;
  const double dt = h / substeps;
  for (int s = 0; s < substeps; ++s) {
    int stage_index = 0;  // Rk4Step evaluates the stages in order; their weights in the step
    const auto f = [&](double t, const Vec& y) {
      const Vec k = system.Dynamics(Constant<T>(t), y, u);
      stage(stage_index == 0 || stage_index == 3 ? dt / 6.0 : dt / 3.0, t, y);
      ++stage_index;
      return k;
    };
    x = Rk4Step(f, t0 + h * s / substeps, dt, x);
  }
  return x;
}

/// Linear interpolation of node values (a TranscriptionResult's states or co-states) at time t,
/// clamped to the grid.
template <std::size_t N>
std::array<double, N> InterpolateNodes(const std::vector<double>& times,
                                       const std::vector<std::array<double, N>>& values, double t) {
  if (t <= times.front()) return values.front();
  if (t >= times.back()) return values.back();
  const auto upper = std::upper_bound(times.begin(), times.end(), t);
  const std::size_t k = static_cast<std::size_t>(upper - times.begin()) - 1;
  const double s = (t - times[k]) / (times[k + 1] - times[k]);
  std::array<double, N> out;
  for (std::size_t i = 0; i < N; ++i) out[i] = (1.0 - s) * values[k][i] + s * values[k + 1][i];
  return out;
}

}  // namespace hion::ocp

#endif  // HION_OCP_SHOOTING_INTERVAL_H_
