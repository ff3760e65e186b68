// The firmware loop (examples/firmware/control_loop.h) with the generated float controller of
// vdp-compare, started after 1, 30 and 365 days of uptime: on the tick clock it must do exactly
// what it does at boot (the plant's own integration, its cost and every command, bit for bit);
// on float seconds since boot, the way firmware used to keep time, it degrades and the
// controller says so (kStatusCoarseClock).
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

#include "control_loop.h"
#include "hion/clock.h"
#include "hion/receding_controller.h"
#include "simulated_board.h"
#include "uptime_vdp_compare.hpp"  // generated from weights/vdp-compare.json, float

namespace {

struct NoWait {
  void Wait() {}
};

/// The simulated board of the firmware example, recording instead of printing.
class RecordingBoard : public firmware::SimulatedBoard<NoWait> {
 public:
  using SimulatedBoard::SimulatedBoard;
  void Trace(float, const float x_h[2], const float u[1], float) {
    commands.push_back(u[0]);
    predictions.push_back(x_h[0]);
    plant.push_back(state()[0]);
  }
  std::vector<float> commands, predictions;
  std::vector<double> plant;
};

constexpr firmware::ReferenceStep kSchedule[] = {{0, 0.0f}, {5000, -0.5f}, {10000, 0.75f},
                                                 {15000, 1.0f}};
constexpr std::uint64_t kTicksPerDay = 86400ull * 1000ull;

struct LoopRun {
  std::vector<float> commands, predictions;
  std::vector<double> plant;
  double cost = 0, worst_step_error = 0;
  std::uint32_t status_union = 0;
};

/// The example's loop (20 s, a sample every 0.5 s, a trace line every 50 ticks) after `uptime`
/// ticks, with the controller's time on `Clock`.
template <class Clock>
LoopRun RunLoopAfter(std::uint64_t uptime) {
  const double x0[2] = {1.0, 0.0};
  RecordingBoard board(x0, kSchedule, 4);
  using Controller = hion::RecedingController<uptime_vdp_compare::Model, hion::NoPlantModel, Clock>;
  Controller controller(uptime_vdp_compare::Model{}, typename Controller::Options(1e-3f));
  firmware::LoopConfig config;
  config.sample_ticks = 500;
  config.uptime_ticks = uptime;
  const firmware::LoopReport report = firmware::RunControlLoop(board, controller, config);
  EXPECT_FALSE(report.faulted);
  return {board.commands, board.predictions, board.plant, board.cost(), board.worst_step_error(),
          report.status_union};
}

TEST(FirmwareUptimeTest, TheTickClockLoopIsTheSameAfterAYear) {
  const LoopRun at_boot = RunLoopAfter<hion::TickClock<1000>>(0);
  // The loop at boot does its job: every step reached (the example's own bar is 0.02).
  EXPECT_LT(at_boot.worst_step_error, 2e-3);
  EXPECT_EQ(at_boot.status_union & hion::kStatusCoarseClock, 0u);
  for (std::uint64_t days : {1, 30, 365}) {
    const LoopRun later = RunLoopAfter<hion::TickClock<1000>>(days * kTicksPerDay);
    EXPECT_EQ(later.commands, at_boot.commands) << days << " days";
    EXPECT_EQ(later.predictions, at_boot.predictions) << days << " days";
    EXPECT_EQ(later.plant, at_boot.plant) << days << " days";
    EXPECT_EQ(later.cost, at_boot.cost) << days << " days";
    EXPECT_EQ(later.status_union, at_boot.status_union) << days << " days";
  }
}

TEST(FirmwareUptimeTest, FloatSecondsSinceBootDegradeAndAreFlagged) {
  using FloatSeconds = hion::SecondsClock<float>;
  const LoopRun at_boot = RunLoopAfter<FloatSeconds>(0);
  EXPECT_LT(at_boot.worst_step_error, 2e-3);
  EXPECT_EQ(at_boot.status_union & hion::kStatusCoarseClock, 0u);
  // After a day float seconds are 7.8 ms apart: the loop plays its plans in 8-tick steps.
  const LoopRun day = RunLoopAfter<FloatSeconds>(kTicksPerDay);
  EXPECT_NE(day.status_union & hion::kStatusCoarseClock, 0u);
  EXPECT_GT(day.worst_step_error, 3 * at_boot.worst_step_error);
}

}  // namespace
