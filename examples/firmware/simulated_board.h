// Hion — a board whose plant is simulated in the same loop (host, and QEMU where there is no
// real plant): Van der Pol integrated with RK4 in double, 10 steps per 1 ms tick, the actuator
// command held over the tick; references arrive on a schedule. The cost J = ∫ L dt of the
// comparison scenario is integrated on the plant's trajectory. `Tick` is the hardware timer:
// on the host a no-op, on the target a SysTick interrupt with WFI.
#ifndef HION_EXAMPLES_FIRMWARE_SIMULATED_BOARD_H_
#define HION_EXAMPLES_FIRMWARE_SIMULATED_BOARD_H_

#include <array>
#include <cmath>
#include <cstdio>

#include "hion/rk4.h"
#include "hion/systems/van_der_pol.h"

namespace firmware {

/// A reference that arrives at a tick.
struct ReferenceStep {
  long tick;
  float value;
};

template <class Tick>
class SimulatedBoard {
 public:
  SimulatedBoard(const double x0[2], const ReferenceStep* schedule, int steps,
                 double divergence_bound = 50.0)
      : x_{x0[0], x0[1]}, schedule_(schedule), steps_(steps), bound_(divergence_bound) {}

  void WaitForTick() {
    tick_.Wait();
    if (have_command_) Step();
  }
  bool ReadSensor(float x[2]) {
    x[0] = static_cast<float>(x_[0]);
    x[1] = static_cast<float>(x_[1]);
    return true;
  }
  void WriteActuator(const float u[1]) {
    u_ = static_cast<double>(u[0]);
    have_command_ = true;
  }
  bool ReadReference(long tick, float* r) {
    if (next_ >= steps_ || schedule_[next_].tick > tick) return false;
    // The plant just before a reference step: how well the previous one was reached.
    if (next_ > 0) worst_step_error_ = std::fmax(worst_step_error_, std::fabs(x_[0] - reference_));
    *r = schedule_[next_++].value;
    reference_ = static_cast<double>(*r);
    return true;
  }
  /// t, plant state, predicted state, command, reference.
  void Trace(float t, const float x_h[2], const float u[1], float r) {
    std::printf("%.3f %.6f %.6f %.6f %.6f %.6f %.3f\n", static_cast<double>(t), x_[0], x_[1],
                static_cast<double>(x_h[0]), static_cast<double>(x_h[1]),
                static_cast<double>(u[0]), static_cast<double>(r));
  }
  bool Faulted() const {
    return !(std::fabs(x_[0]) <= bound_ && std::fabs(x_[1]) <= bound_);  // NaN faults too
  }
  const double* state() const { return x_; }
  /// max |x_0 - x_r| just before each reference step and now (the end of the run).
  double worst_step_error() const {
    return std::fmax(worst_step_error_, std::fabs(x_[0] - reference_));
  }
  double cost() const { return cost_; }
  double tracking() const { return tracking_; }

 private:
  // One tick of the plant: x' = f(x, u), J' = (x0 - r)^2 + x1^2 / 10 and the tracking
  // integrand (x0 - r)^2, RK4 (hion/rk4.h) on (x0, x1, J, tracking).
  void Step() {
    const int substeps = 10;
    const double h = 1e-3 / substeps;
    const auto f = [&](double t, const std::array<double, 4>& y) {
      const auto dx = plant_.Dynamics(t, hion::StateVector<double, 2>{y[0], y[1]},
                                      hion::ControlVector<double, 1>{u_});
      const double e = y[0] - reference_;
      return std::array<double, 4>{dx[0], dx[1], e * e + 0.1 * y[1] * y[1], e * e};
    };
    std::array<double, 4> y{x_[0], x_[1], cost_, tracking_};
    for (int s = 0; s < substeps; ++s) y = hion::Rk4Step(f, 0.0, h, y);  // time-invariant
    x_[0] = y[0];
    x_[1] = y[1];
    cost_ = y[2];
    tracking_ = y[3];
  }

  hion::VanDerPol plant_{};
  Tick tick_{};
  double x_[2];
  const ReferenceStep* schedule_;
  int steps_;
  int next_ = 0;
  double bound_;
  double u_ = 0.0;
  double reference_ = 0.0;
  double cost_ = 0.0, tracking_ = 0.0, worst_step_error_ = 0.0;
  bool have_command_ = false;
};

}  // namespace firmware

#endif  // HION_EXAMPLES_FIRMWARE_SIMULATED_BOARD_H_
