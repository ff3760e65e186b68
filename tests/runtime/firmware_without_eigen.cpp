// Firmware as it is compiled: a generated controller header and hion/receding_controller.h, with
// only runtime/include and the generated header's folder on the include path (no Eigen), under
// -fno-exceptions -fno-rtti -Werror, for the host compiler and arm-none-eabi (CMakeLists.txt).
// A runtime header that pulls in Eigen then fails to compile ("Eigen/Core: No such file"); the
// #error below catches an Eigen that the compiler finds on its default path.
// HION_CANARY_INCLUDE_TMANO includes the Eigen-based template model instead, which the canary
// test expects to fail that way, so that this check is known to bite.
#include <array>
#include <cstdint>

#include "fw_vdp_compare.hpp"  // generated from weights/vdp-compare.json, default flags
#include "hion/receding_controller.h"
#include "hion/systems/van_der_pol.h"
#ifdef HION_CANARY_INCLUDE_TMANO
#include "hion/tmano.h"
#endif

#if defined(EIGEN_WORLD_VERSION) || defined(EIGEN_CORE_H)
#error "Eigen was included: firmware with a generated header must not need it"
#endif

// On the 1 kHz tick counter, as firmware keeps time (hion/clock.h).
using Controller =
    hion::RecedingController<fw_vdp_compare::Model, hion::VanDerPol, hion::TickClock<1000>>;

/// A 1 kHz loop over a crude Euler plant: every call path of the controller (observations,
/// reference changes, saturation re-plans through Rk4Step) is instantiated.
float RunFirmwareLoop(std::uint32_t* status_union) {
  hion::ControllerOptions<float, 2, 1> options(1e-3f);
  options.u_min = {-4.0f};
  options.u_max = {4.0f};
  Controller controller(fw_vdp_compare::Model{}, hion::VanDerPol{}, options);
  std::array<float, 2> x{1.0f, 0.0f};
  std::array<float, 2> x_h;
  std::array<float, 1> u{0.0f};
  float sum = 0.0f;
  for (std::uint32_t tick = 0; tick < 2000; ++tick) {
    const float t = 1e-3f * static_cast<float>(tick);
    if (tick % 1000 == 0) *status_union |= controller.SetReference({tick == 0 ? -0.5f : 0.5f}, tick);
    if (tick % 500 == 0) *status_union |= controller.Observe(x, tick);
    *status_union |= controller.Command(tick, &u);
    *status_union |= controller.Predict(tick, &x_h, &u);
    const auto dx = hion::VanDerPol{}.Dynamics(t, x, u);
    x = {x[0] + 1e-3f * dx[0], x[1] + 1e-3f * dx[1]};
    sum += u[0] + x_h[0];
  }
  return sum;
}
