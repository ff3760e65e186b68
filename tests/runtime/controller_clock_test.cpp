// The controller's clocks (hion/clock.h): a tick counter that stays exact at any uptime and
// across its wrap, float seconds flagged once too coarse for the hold. The oracle is a planner
// whose command is the t̂ it is asked at, so every time the controller computes is visible.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "hion/clock.h"
#include "hion/receding_controller.h"

namespace hion {
namespace {

/// A planner whose command is t̂ itself and whose state is (x_o + t̂, r): the controller's time
/// arithmetic shows in every output.
template <class S>
struct TimePlanner {
  using Scalar = S;
  static constexpr int kStates = 2, kControls = 1, kReferenced = 1;
  S Horizon() const { return S(2.5); }
  void Plan(S t_hat, const std::array<S, 2>& x_o, const std::array<S, 1>& x_r,
            std::array<S, 2>* x, std::array<S, 1>* u) const {
    *x = {x_o[0] + t_hat, x_r[0]};
    *u = {t_hat};
  }
};

constexpr std::uint64_t kTicksPerDay = 86400ull * 1000ull;

TEST(TickClockTest, DifferencesAreSignedAndTakenModulo2To32) {
  using Clock = TickClock<1000>;
  EXPECT_EQ(Clock::Seconds<double>(5u, 0xFFFFFFFEu), 7e-3);  // across the wrap
  EXPECT_EQ(Clock::Seconds<double>(0u, 10u), -10e-3);
  EXPECT_EQ(Clock::Seconds<double>(0x7FFFFFFFu, 0u), 2147483.647);
  EXPECT_EQ(Clock::Seconds<double>(0x80000000u, 0u), -2147483.648);
  EXPECT_EQ(Clock::Seconds<float>(1u, 0u), 1.0f / 1000.0f);
  EXPECT_EQ(Clock::Resolution<double>(123u), 1e-3);
}

TEST(SecondsClockTest, ResolutionIsTheSpacingOfTheTimes) {
  EXPECT_EQ(SecondsClock<float>::Resolution<double>(1.0f), std::ldexp(1.0, -23));
  EXPECT_EQ(SecondsClock<float>::Resolution<double>(-1024.0f), std::ldexp(1.0, -13));
  EXPECT_EQ(SecondsClock<double>::Resolution<double>(1.0), std::ldexp(1.0, -52));
}

/// The commands of a fixed firmware-like sequence on a tick clock starting at `uptime` ticks:
/// a reference, observations every 500 ticks, a reference change between them, 3000 ticks.
std::vector<float> TickLoopCommands(std::uint64_t uptime, std::uint32_t* status_union) {
  using Controller = RecedingController<TimePlanner<float>, NoPlantModel, TickClock<1000>>;
  Controller c(TimePlanner<float>{}, Controller::Options(1e-3f));
  std::vector<float> commands;
  for (std::uint32_t k = 0; k < 3000; ++k) {
    const auto now = static_cast<std::uint32_t>(uptime + k);  // the counter wraps
    if (k == 0) *status_union |= c.SetReference({0.5f}, now);
    if (k == 1200) *status_union |= c.SetReference({-0.5f}, now);
    if (k % 500 == 0) *status_union |= c.Observe({0.001f * static_cast<float>(k), 0.0f}, now);
    std::array<float, 1> u;
    *status_union |= c.Command(now, &u);
    commands.push_back(u[0]);
  }
  return commands;
}

TEST(ControllerClockTest, ATickClockPlaysTheSameAtAnyUptime) {
  std::uint32_t status = 0;
  const std::vector<float> at_boot = TickLoopCommands(0, &status);
  EXPECT_EQ(status & ~kStatusReplanned, kStatusOk);
  // The oracle: t̂ since the last observation plus half the hold, from tick differences (exact
  // in float); from the re-plan at tick 1200 on, t̂ since it (to float rounding: the controller
  // measures both from the observation at 1000).
  for (std::uint32_t k : {0u, 1u, 499u, 500u, 1199u, 1500u, 2999u}) {
    const float expected = static_cast<float>(k % 500) / 1000.0f + 1e-3f / 2.0f;
    EXPECT_EQ(at_boot[k], expected) << "tick " << k;
  }
  for (std::uint32_t k : {1200u, 1201u, 1499u})
    EXPECT_NEAR(at_boot[k], static_cast<float>(k - 1200) / 1000.0f + 0.5e-3f, 1e-7f) << "tick " << k;
  for (std::uint64_t uptime : {kTicksPerDay, 30 * kTicksPerDay, 365 * kTicksPerDay,
                               (std::uint64_t{1} << 32) - 700}) {  // the last wraps mid-run
    std::uint32_t later_status = 0;
    EXPECT_EQ(TickLoopCommands(uptime, &later_status), at_boot) << "uptime " << uptime << " ticks";
    EXPECT_EQ(later_status, status);
  }
}

TEST(ControllerClockTest, FloatSecondsAreFlaggedWhenTooCoarseForTheHold) {
  using Controller = RecedingController<TimePlanner<float>>;  // SecondsClock<float>
  const auto run = [](float t_observed, std::uint32_t* observed, std::uint32_t* commanded) {
    Controller c(TimePlanner<float>{}, Controller::Options(1e-3f));
    c.SetReference({0.0f}, t_observed);
    *observed = c.Observe({0.0f, 0.0f}, t_observed);
    std::array<float, 1> u;
    *commanded = c.Command(t_observed + 1e-3f, &u);  // one tick later, as float seconds say
    return u[0];
  };
  std::uint32_t observed = 0, commanded = 0;
  // Up to 2^10 s a float resolves a sixteenth of the 1 ms hold: 1 ms later is 1 ms later.
  EXPECT_NEAR(run(512.0f, &observed, &commanded), 1.5e-3f, 1e-4f);
  EXPECT_EQ(observed, kStatusOk);
  EXPECT_EQ(commanded, kStatusOk);
  // One day of float seconds: floats are 7.8 ms apart, "1 ms later" is the same time.
  EXPECT_EQ(run(86400.0f, &observed, &commanded), 0.0f);  // t̂ + hold/2 rounds to 0 too
  EXPECT_EQ(observed, kStatusCoarseClock);
  EXPECT_EQ(commanded, kStatusCoarseClock);
  run(1024.0f, &observed, &commanded);  // the first power of two past the limit
  EXPECT_EQ(observed, kStatusCoarseClock);
}

TEST(ControllerClockTest, ATickLongerThanTheHoldIsFlagged) {
  using Coarse = RecedingController<TimePlanner<float>, NoPlantModel, TickClock<100>>;
  Coarse c(TimePlanner<float>{}, Coarse::Options(1e-3f));  // a 10 ms clock, 1 ms hold
  EXPECT_EQ(c.SetReference({0.0f}, 5u), kStatusCoarseClock);
  EXPECT_EQ(c.Observe({0.0f, 0.0f}, 5u), kStatusCoarseClock);
  std::array<float, 1> u;
  EXPECT_EQ(c.Command(6u, &u), kStatusCoarseClock);
  Coarse matched(TimePlanner<float>{}, Coarse::Options(1e-2f));  // its hold is its tick
  EXPECT_EQ(matched.Observe({0.0f, 0.0f}, 5u), kStatusOk);
}

// No observation for months, a command every 1000 s: the plan is stale throughout (never "time
// reversed" when the counter's difference passes 2^31 or it wraps), and the next observation
// starts a plan as at boot.
TEST(ControllerClockTest, ATickClockSurvivesMonthsWithoutAnObservation) {
  using Controller = RecedingController<TimePlanner<double>, NoPlantModel, TickClock<1000>>;
  Controller c(TimePlanner<double>{}, Controller::Options(0.0));
  c.SetReference({0.0}, 0u);
  c.Observe({0.0, 0.0}, 0u);
  std::array<double, 1> u;
  std::uint64_t k = 0;
  for (int call = 1; call <= 6000; ++call) {  // 6000 x 10^6 ticks: 69 days, past the wrap
    k = std::uint64_t(call) * 1000000u;
    const std::uint32_t status = c.Command(static_cast<std::uint32_t>(k), &u);
    ASSERT_EQ(status, kStatusBeyondHorizon | kStatusStale) << "call " << call;
    ASSERT_EQ(u[0], 2.5);  // the plan's end
  }
  const auto now = static_cast<std::uint32_t>(k + 1);
  EXPECT_EQ(c.Observe({1.0, 0.0}, now), kStatusOk);
  EXPECT_EQ(c.Command(now + 7u, &u), kStatusOk);
  EXPECT_EQ(u[0], 7e-3);
}

}  // namespace
}  // namespace hion
