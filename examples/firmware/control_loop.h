// Hion — a firmware-style control loop around a generated controller.
//
// One call of RunControlLoop() is what a microcontroller's main loop does: every tick (1 kHz)
// it takes a new reference when one has arrived, takes a sensor sample when one is due (every
// `sample_ticks` ticks), asks the RecedingController for the command and writes the actuator.
// The controller reads the tick counter itself (a TickClock: the 32-bit count since boot, which
// wraps), so the loop behaves the same after a year of uptime as after boot; a controller on
// float seconds (SecondsClock<float>, the old way) is given float(count) * tick, which runs out
// of resolution within the hour (tests/runtime/firmware_uptime_test.cpp shows both).
// Everything that touches hardware goes through the Board (the hardware-abstraction seam):
//
//   void WaitForTick();                          blocks until the next tick
//   bool ReadReference(long tick, float* r);     true when a new reference arrived
//   bool ReadSensor(float x[kStates]);           false: no sample this time
//   void WriteActuator(const float u[kControls]);
//   void Trace(float t, const float x_h[kStates], const float u[kControls], float r);
//   bool Faulted();                              the plant left its safe envelope: stop
//
// Header-only, no heap, no exceptions: it builds for the host and for Cortex-M alike.
#ifndef HION_EXAMPLES_FIRMWARE_CONTROL_LOOP_H_
#define HION_EXAMPLES_FIRMWARE_CONTROL_LOOP_H_

#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "hion/receding_controller.h"

namespace firmware {

struct LoopConfig {
  long ticks = 20000;             ///< run length (20 s at 1 kHz)
  float tick_seconds = 1e-3f;     ///< the tick (a TickClock controller's rate must match it)
  /// The tick counter's count since boot when the loop starts: the uptime (a 32-bit counter
  /// has wrapped every 2^32 ticks, 49.7 days at 1 kHz).
  std::uint64_t uptime_ticks = 0;
  long sample_ticks = 500;        ///< sensor period Δ in ticks
  long trace_every = 50;          ///< a trajectory line every this many ticks (and at samples)
};

struct LoopReport {
  bool faulted = false;           ///< the loop stopped because the board reported a fault
  long observations = 0, replans = 0, fallbacks = 0, saturations = 0;
  std::uint32_t status_union = 0;
};

/// The controller's time at tick `count` since boot: the 32-bit tick counter for a tick clock
/// (modulo 2^32, as the hardware's), else the count times the tick in the clock's type.
template <class Time>
Time ClockTime(std::uint64_t count, float tick_seconds) {
  if constexpr (std::is_integral<Time>::value) {
    return static_cast<Time>(count);  // the counter's low bits: it wraps
  } else {
    return static_cast<Time>(count) * static_cast<Time>(tick_seconds);
  }
}

template <class Board, class Planner, class PlantModel, class Clock>
LoopReport RunControlLoop(Board& board,
                          hion::RecedingController<Planner, PlantModel, Clock>& controller,
                          const LoopConfig& config) {
  constexpr int N = Planner::kStates, M = Planner::kControls;
  using Time = typename Clock::Time;
  LoopReport report;
  float reference = 0.0f;
  for (long k = 0; k <= config.ticks; ++k) {
    board.WaitForTick();
    const Time now = ClockTime<Time>(config.uptime_ticks + static_cast<std::uint64_t>(k),
                                     config.tick_seconds);
    const float t = static_cast<float>(k) * config.tick_seconds;  // since the loop's start, for the trace
    std::uint32_t status = 0;
    if (board.ReadReference(k, &reference)) status |= controller.SetReference({reference}, now);
    std::array<float, N> x;
    const bool observed = k % config.sample_ticks == 0 && board.ReadSensor(x.data());
    if (observed) {
      status |= controller.Observe(x, now);
      ++report.observations;
    }
    std::array<float, M> u;
    status |= controller.Command(now, &u);
    board.WriteActuator(u.data());
    report.status_union |= status;
    if (status & hion::kStatusReplanned) ++report.replans;
    if (status & (hion::kStatusFallback | hion::kStatusNoPlan)) ++report.fallbacks;
    if (status & hion::kStatusSaturated) ++report.saturations;
    if (k % config.trace_every == 0 || observed) {
      std::array<float, N> x_h;
      std::array<float, M> unused;
      controller.Predict(now, &x_h, &unused);
      board.Trace(t, x_h.data(), u.data(), reference);
    }
    if (board.Faulted()) {
      report.faulted = true;
      return report;
    }
  }
  return report;
}

}  // namespace firmware

#endif  // HION_EXAMPLES_FIRMWARE_CONTROL_LOOP_H_
