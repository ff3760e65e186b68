// Hion firmware example: the paper's comparison scenario (Table 1) as a firmware loop.
//
// Van der Pol from x = (1, 0), 20 s at a 1 kHz tick, a sensor sample every Δ (HION_SAMPLE_TICKS,
// default 500 = 0.5 s), references 0 -> -0.5 (5 s) -> 0.75 (10 s) -> 1.0 (15 s), with the
// generated float controller for vdp-compare (or the weights HION_FIRMWARE_WEIGHTS names).
// The same source builds for the host and for Cortex-M4F/M7 (under QEMU the plant is simulated
// on the target in the same loop). It prints the trajectory and exits 0 when every step was
// tracked to 0.02, 3 when the plant diverged, 4 when a step was not reached. The host program
// also answers --help and --version (2 on any other argument); the firmware image takes none.
#include <cmath>
#include <cstdio>

#include "control_loop.h"
#include "hion/receding_controller.h"
#include "hion_target.h"
#include "simulated_board.h"
#include "vdp_compare_controller.hpp"

#if !HION_ON_TARGET
#include <cstdlib>
#include <string>

#include "hion/cli/cli.h"
#endif

#ifndef HION_SAMPLE_TICKS
#define HION_SAMPLE_TICKS 500
#endif
#ifndef HION_PROGRAM_NAME  // the host program's name in --help and --version
#define HION_PROGRAM_NAME "hion-firmware-host"
#endif

namespace {

#if HION_ON_TARGET
volatile unsigned g_ticks = 0;
extern "C" void SysTick_Handler(void) { g_ticks = g_ticks + 1; }

/// The 1 kHz hardware tick: SysTick interrupt, WFI until it fires.
struct HardwareTick {
  unsigned seen = 0;
  HardwareTick() {
    HION_SYST_CSR = 0;
    HION_SYST_RVR = HION_CPU_HZ / 1000u - 1u;
    HION_SYST_CVR = 0;
    HION_SYST_CSR = (1u << 2) | (1u << 1) | 1u;  // processor clock, interrupt, enable
  }
  void Wait() {
    while (g_ticks == seen) __asm__ volatile("wfi");
    seen = g_ticks;
  }
};
#else
struct HardwareTick {  // the host simulates time: no waiting
  void Wait() {}
};
#endif

constexpr firmware::ReferenceStep kSchedule[] = {{0, 0.0f}, {5000, -0.5f}, {10000, 0.75f},
                                                 {15000, 1.0f}};

constexpr int kDiverged = 3, kStepMissed = 4;  // exit statuses; 2 is a usage error on the host

#if !HION_ON_TARGET
/// The host program's command line: --help, --version, nothing else. Returns -1 to run the
/// loop, else the exit status.
int HostCommandLine(int argc, char** argv) {
  const std::string period = std::to_string(HION_SAMPLE_TICKS);
  hion::cli::ToolInfo info(HION_PROGRAM_NAME,
      "Runs the firmware loop of the comparison scenario on the host, sampling every " + period +
          " ms.", R"(
Van der Pol from x = (1, 0), 20 s at a 1 kHz tick, references 0 -> -0.5 (5 s) -> 0.75 (10 s)
-> 1.0 (15 s), the generated float controller of the weights named below (built in: configure
with -DHION_FIRMWARE_WEIGHTS=FILE and rebuild to change them; default weights/vdp-compare.json).
The same source is the Cortex-M firmware (examples/firmware/). Prints the trajectory
(t, x, the plan's x_h, u, x_r per tick), then J, the tracking integral and the worst error at
the end of each step.)");
  info.synopsis = {"[--help | --version]"};
  info.examples = {std::string(HION_PROGRAM_NAME) + " > trajectory.txt"};
  info.success = "every reference step was tracked to 0.02";
  info.failure = "not used (a failed run is 3 or 4)";
  // What it reads is compiled in: the generated header of the weights.
  info.reads = {{"hion-generated-header", std::atoi(vdp_compare::kGeneratorVersion),
                 std::string("built in, from ") + vdp_compare::kSourceName}};
  info.other_statuses = {{kDiverged, "the plant diverged (|q| or |q'| above 50, or not finite)"},
                         {kStepMissed, "a reference step was not reached to 0.02"}};
  const hion::cli::Tool tool(info);
  int status = 0;
  return tool.ParseOrExit(argc, argv, &status) ? -1 : status;
}
#endif

}  // namespace

#if HION_ON_TARGET
int main() {
#else
int main(int argc, char** argv) {
  if (const int status = HostCommandLine(argc, argv); status >= 0) return status;
#endif
  const double x0[2] = {1.0, 0.0};
  firmware::SimulatedBoard<HardwareTick> board(x0, kSchedule, 4);
  // Time is the 1 kHz tick counter (hion::TickClock): exact at any uptime, wraps with the counter.
  using Controller =
      hion::RecedingController<vdp_compare::Model, hion::NoPlantModel, hion::TickClock<1000>>;
  const Controller::Options options(1e-3f);  // the actuator holds each command for one tick (1 ms)
  Controller controller(vdp_compare::Model{}, options);
  firmware::LoopConfig config;
  config.sample_ticks = HION_SAMPLE_TICKS;
  std::printf("# t x0 x1 xh0 xh1 u x_r   (a sample every %d ticks of 1 ms)\n", HION_SAMPLE_TICKS);
  const firmware::LoopReport report = firmware::RunControlLoop(board, controller, config);
  std::printf("J %.6f tracking %.6f worst_step_error %.6f\n", board.cost(), board.tracking(),
              board.worst_step_error());
  std::printf("observations %ld replans %ld fallbacks %ld\n", report.observations,
              report.replans, report.fallbacks);
  if (report.faulted) {
    std::printf("# DIVERGED\n");
    return kDiverged;
  }
  return board.worst_step_error() <= 0.02 ? 0 : kStepMissed;
}
