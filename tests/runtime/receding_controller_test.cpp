// RecedingController: plan playback, re-planning on a reference change from the prediction,
// and every guard, against the planner itself as the oracle.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

#include "hion/receding_controller.h"
#include "hion/systems/van_der_pol.h"
#include "hion/tmano_planner.h"
#include "test_support.h"

namespace hion {
namespace {

using Model = TMano<VanDerPol>;

class RecedingControllerTest : public ::testing::Test {
 protected:
  RecedingControllerTest()
      : model_(VanDerPol{}, {0}, Model::StateGenerator(), Model::CostateGenerator()),
        params_(testing::RandomParams(model_, 17)),
        planner_(&model_, params_.data(), 2.5) {}
  /// Commands applied only at the instant asked for (the tests call Command at chosen times).
  static ControllerOptions<double, 2, 1> NoHold() { return ControllerOptions<double, 2, 1>(0.0); }
  Model model_;
  std::vector<double> params_;
  TManoPlanner<Model, double> planner_;
};

TEST_F(RecedingControllerTest, PlaysThePlanBetweenObservations) {
  RecedingController<TManoPlanner<Model, double>> c(planner_, NoHold());
  EXPECT_EQ(c.SetReference({0.5}, 0.0), kStatusOk);
  EXPECT_EQ(c.Observe({1.0, -0.2}, 10.0), kStatusOk);
  for (double t : {10.0, 10.3, 11.7, 12.5}) {
    std::array<double, 1> u;
    EXPECT_EQ(c.Command(t, &u), kStatusOk);
    std::array<double, 2> x_expected;
    std::array<double, 1> u_expected;
    planner_.Plan(t - 10.0, {1.0, -0.2}, {0.5}, &x_expected, &u_expected);
    EXPECT_EQ(u[0], u_expected[0]);
  }
}

TEST_F(RecedingControllerTest, ReferenceChangeReplansFromThePrediction) {
  RecedingController<TManoPlanner<Model, double>> c(planner_, NoHold());
  c.SetReference({0.5}, 0.0);
  c.Observe({1.0, -0.2}, 0.0);
  std::array<double, 2> predicted;
  std::array<double, 1> u_before;
  planner_.Plan(0.8, {1.0, -0.2}, {0.5}, &predicted, &u_before);
  EXPECT_EQ(c.SetReference({-1.0}, 0.8), kStatusReplanned);
  EXPECT_EQ(c.plan_origin(), predicted);
  EXPECT_EQ(c.plan_time(), 0.8);
  std::array<double, 1> u;
  c.Command(1.1, &u);
  std::array<double, 2> x_expected;
  std::array<double, 1> u_expected;
  planner_.Plan(1.1 - 0.8, predicted, {-1.0}, &x_expected, &u_expected);
  EXPECT_EQ(u[0], u_expected[0]);
  // The same reference again changes nothing.
  EXPECT_EQ(c.SetReference({-1.0}, 1.0), kStatusOk);
  EXPECT_EQ(c.plan_time(), 0.8);
}

TEST_F(RecedingControllerTest, RejectsNonFiniteInputsAndKeepsThePlan) {
  RecedingController<TManoPlanner<Model, double>> c(planner_, NoHold());
  std::array<double, 1> u;
  EXPECT_EQ(c.Command(0.0, &u), kStatusNoPlan);
  EXPECT_EQ(u[0], 0.0);  // the fallback
  c.SetReference({0.5}, 0.0);
  c.Observe({1.0, -0.2}, 0.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c.Observe({nan, 0.0}, 0.5), kStatusRejectedObservation);
  EXPECT_EQ(c.Observe({0.0, 0.0}, std::numeric_limits<double>::infinity()),
            kStatusRejectedObservation);
  EXPECT_EQ(c.SetReference({nan}, 0.5), kStatusRejectedReference);
  std::array<double, 2> x_expected;
  std::array<double, 1> u_expected;
  planner_.Plan(0.7, {1.0, -0.2}, {0.5}, &x_expected, &u_expected);
  EXPECT_EQ(c.Command(0.7, &u), kStatusOk);
  EXPECT_EQ(u[0], u_expected[0]);
}

TEST_F(RecedingControllerTest, LimitsTheCommandAndFlagsOutOfDistribution) {
  ControllerOptions<double, 2, 1> options(0.0);
  options.u_min = {-0.01};
  options.u_max = {0.01};
  options.x_min = {-5.0, -3.0};
  options.x_max = {5.0, 3.0};
  RecedingController<TManoPlanner<Model, double>> c(planner_, options);
  c.SetReference({0.0}, 0.0);
  EXPECT_EQ(c.Observe({7.0, 0.0}, 0.0), kStatusOutOfDistribution);
  std::array<double, 1> u;
  const auto status = c.Command(0.5, &u);
  EXPECT_TRUE(status & kStatusSaturated);
  EXPECT_LE(std::abs(u[0]), 0.01);
}

// Predict is a query: a look-ahead past the horizon must not roll the plan that later commands
// play. Oracle: a twin controller given the same calls but the Predict, and the planner itself.
TEST_F(RecedingControllerTest, PredictChangesNothing) {
  RecedingController<TManoPlanner<Model, double>> asked(planner_, NoHold()), twin(planner_, NoHold());
  for (auto* c : {&asked, &twin}) {
    c->SetReference({0.5}, 0.0);
    c->Observe({1.0, -0.2}, 0.0);
  }
  std::array<double, 2> x;
  std::array<double, 1> u, u_twin, u_expected;
  // 7.6 s: three horizons ahead, within the stale limit, so the plan would be rolled forward.
  EXPECT_EQ(asked.Predict(7.6, &x, &u), kStatusBeyondHorizon | kStatusReplanned);
  EXPECT_EQ(asked.plan_time(), 0.0);
  EXPECT_EQ(asked.plan_origin(), (std::array<double, 2>{1.0, -0.2}));
  for (double t : {0.1, 1.0, 2.4}) {
    EXPECT_EQ(asked.Command(t, &u), kStatusOk) << t;
    EXPECT_EQ(twin.Command(t, &u_twin), kStatusOk) << t;
    planner_.Plan(t, {1.0, -0.2}, {0.5}, &x, &u_expected);
    EXPECT_EQ(u[0], u_expected[0]) << t;
    EXPECT_EQ(u[0], u_twin[0]) << t;
  }
  // And Predict shows what a command at that time plays, before and after the command.
  std::array<double, 1> u_predicted;
  EXPECT_EQ(asked.Predict(3.1, &x, &u_predicted), kStatusBeyondHorizon | kStatusReplanned);
  EXPECT_EQ(asked.Command(3.1, &u), kStatusBeyondHorizon | kStatusReplanned);
  EXPECT_EQ(u[0], u_predicted[0]);
  EXPECT_EQ(asked.plan_time(), 2.5);  // the command, not the query, moved the plan on
}

// An observation outside the training box is flagged on every call that plays its plan, not
// only on Observe: a controller without limits may command anything from there.
TEST_F(RecedingControllerTest, FlagsOutsideTheBoxLastAsLongAsThePlan) {
  ControllerOptions<double, 2, 1> options(0.0);
  options.x_min = {-5.0, -3.0};
  options.x_max = {5.0, 3.0};
  options.r_min = {-2.0};
  options.r_max = {2.0};
  RecedingController<TManoPlanner<Model, double>> c(planner_, options);
  EXPECT_EQ(c.SetReference({0.0}, 0.0), kStatusOk);
  EXPECT_EQ(c.Observe({70.0, 0.0}, 0.0), kStatusOutOfDistribution);
  std::array<double, 2> x;
  std::array<double, 1> u;
  for (double t : {0.0, 0.3, 1.2, 2.4}) {
    EXPECT_EQ(c.Command(t, &u), kStatusOutOfDistribution) << t;
    EXPECT_EQ(c.Predict(t, &x, &u), kStatusOutOfDistribution) << t;
  }
  // A re-plan from the plan's own prediction still comes from that observation.
  EXPECT_TRUE(c.SetReference({1.0}, 1.5) & kStatusReplanned);
  EXPECT_EQ(c.Command(1.6, &u), kStatusOutOfDistribution);
  // An observation inside the box ends it.
  EXPECT_EQ(c.Observe({1.0, 0.0}, 2.0), kStatusOk);
  EXPECT_EQ(c.Command(2.1, &u), kStatusOk);
  // A reference outside the trained range: flagged while it is the reference.
  EXPECT_EQ(c.SetReference({3.0}, 2.2) & kStatusReferenceOutOfRange, kStatusReferenceOutOfRange);
  EXPECT_EQ(c.Command(2.3, &u), kStatusReferenceOutOfRange);
  EXPECT_EQ(c.Predict(2.4, &x, &u), kStatusReferenceOutOfRange);
  EXPECT_EQ(c.SetReference({1.0}, 2.5), kStatusReplanned);
  EXPECT_EQ(c.Command(2.6, &u), kStatusOk);
}

TEST_F(RecedingControllerTest, BeyondTheHorizonPolicies) {
  ControllerOptions<double, 2, 1> options(0.0);
  options.beyond_horizon = BeyondHorizon::kHoldEnd;
  RecedingController<TManoPlanner<Model, double>> hold(planner_, options);
  hold.SetReference({0.5}, 0.0);
  hold.Observe({1.0, -0.2}, 0.0);
  std::array<double, 1> u;
  std::array<double, 2> x_end;
  std::array<double, 1> u_end;
  planner_.Plan(2.5, {1.0, -0.2}, {0.5}, &x_end, &u_end);
  EXPECT_EQ(hold.Command(3.4, &u), kStatusBeyondHorizon);
  EXPECT_EQ(u[0], u_end[0]);

  RecedingController<TManoPlanner<Model, double>> recede(planner_, NoHold());
  recede.SetReference({0.5}, 0.0);
  recede.Observe({1.0, -0.2}, 0.0);
  EXPECT_EQ(recede.Command(3.4, &u), kStatusBeyondHorizon | kStatusReplanned);
  EXPECT_EQ(recede.plan_origin(), x_end);  // the new plan starts where the old one ended
  EXPECT_EQ(recede.plan_time(), 2.5);
  std::array<double, 2> x;
  std::array<double, 1> u_expected;
  planner_.Plan(3.4 - 2.5, x_end, {0.5}, &x, &u_expected);
  EXPECT_EQ(u[0], u_expected[0]);
}

TEST_F(RecedingControllerTest, HoldEvaluatesThePlanAtTheMiddleOfTheHold) {
  ControllerOptions<double, 2, 1> options(1e-3);
  RecedingController<TManoPlanner<Model, double>> c(planner_, options);
  c.SetReference({0.5}, 0.0);
  c.Observe({1.0, -0.2}, 0.0);
  std::array<double, 1> u;
  c.Command(0.1, &u);
  std::array<double, 2> x;
  std::array<double, 1> u_mid;
  planner_.Plan(0.1 + 0.5e-3, {1.0, -0.2}, {0.5}, &x, &u_mid);
  EXPECT_EQ(u[0], u_mid[0]);
}

// A planner whose plan is not finite: the actuator must get the fallback.
struct BrokenPlanner {
  using Scalar = float;
  static constexpr int kStates = 2, kControls = 1, kReferenced = 1;
  float Horizon() const { return 1.0f; }
  void Plan(float, const std::array<float, 2>&, const std::array<float, 1>&,
            std::array<float, 2>* x, std::array<float, 1>* u) const {
    *x = {0.0f, 0.0f};
    *u = {std::numeric_limits<float>::quiet_NaN()};
  }
};

// With rebase_late_observations, an observation stamped t_m that reaches its first command at
// t > t_m starts a plan at t from x_m + x_h'(t) − x_h'(t_m), x_h' the plan that was running.
// Oracle: the planner itself. With a plant that followed the old plan exactly (x_m = x_h'(t_m))
// the rebased origin is the old plan's own prediction at t.
TEST_F(RecedingControllerTest, RebasesALateObservationByThePreviousPlan) {
  ControllerOptions<double, 2, 1> options(0.0);
  options.rebase_late_observations = true;
  RecedingController<TManoPlanner<Model, double>> c(planner_, options);
  c.SetReference({0.5}, 0.0);
  c.Observe({1.0, -0.2}, 0.0);
  std::array<double, 1> u;
  EXPECT_EQ(c.Command(0.0, &u), kStatusOk);  // on time: nothing to rebase
  EXPECT_EQ(c.plan_time(), 0.0);

  std::array<double, 2> at_measurement, at_command, measured = {0.9, 0.1};
  std::array<double, 1> unused;
  planner_.Plan(0.50, {1.0, -0.2}, {0.5}, &at_measurement, &unused);
  planner_.Plan(0.52, {1.0, -0.2}, {0.5}, &at_command, &unused);
  EXPECT_EQ(c.Observe(measured, 0.50), kStatusOk);
  EXPECT_EQ(c.Command(0.52, &u), kStatusLateObservation);  // 20 ms late
  EXPECT_EQ(c.plan_time(), 0.52);
  for (int i = 0; i < 2; ++i)
    EXPECT_DOUBLE_EQ(c.plan_origin()[i], measured[i] + at_command[i] - at_measurement[i]) << i;
  std::array<double, 2> x_expected;
  std::array<double, 1> u_expected;
  planner_.Plan(0.0, c.plan_origin(), {0.5}, &x_expected, &u_expected);
  EXPECT_EQ(u[0], u_expected[0]);  // the new plan starts at t̂ = 0, opening move included
  EXPECT_EQ(c.Command(0.53, &u), kStatusOk);  // later commands play it on
  planner_.Plan(0.01, c.plan_origin(), {0.5}, &x_expected, &u_expected);
  EXPECT_DOUBLE_EQ(u[0], u_expected[0]);
}

TEST_F(RecedingControllerTest, LateFirstObservationStartsItsPlanAtTheCommand) {
  ControllerOptions<double, 2, 1> options(0.0);
  options.rebase_late_observations = true;
  RecedingController<TManoPlanner<Model, double>> c(planner_, options);
  c.SetReference({0.5}, 0.0);
  c.Observe({1.0, -0.2}, 3.0);
  std::array<double, 1> u;
  EXPECT_EQ(c.Command(3.05, &u), kStatusLateObservation);  // no previous plan: x_o as measured
  EXPECT_EQ(c.plan_origin(), (std::array<double, 2>{1.0, -0.2}));
  EXPECT_EQ(c.plan_time(), 3.05);
}

TEST_F(RecedingControllerTest, WithoutRebasingALateObservationIsPlayedFromItsStamp) {
  ControllerOptions<double, 2, 1> options(0.0);
  EXPECT_FALSE(options.rebase_late_observations);  // the default
  options.rebase_late_observations = false;
  RecedingController<TManoPlanner<Model, double>> c(planner_, options);
  c.SetReference({0.5}, 0.0);
  c.Observe({1.0, -0.2}, 0.0);
  std::array<double, 1> u;
  c.Command(0.0, &u);
  c.Observe({0.9, 0.1}, 0.50);
  EXPECT_EQ(c.Command(0.52, &u), kStatusOk);
  std::array<double, 2> x_expected;
  std::array<double, 1> u_expected;
  planner_.Plan(0.02, {0.9, 0.1}, {0.5}, &x_expected, &u_expected);
  EXPECT_EQ(u[0], u_expected[0]);
}

// The plant model's state after one hold of the clamped command, integrated independently
// (RK4 with 200 substeps) from the plan's state at t.
std::array<double, 2> PlantAfterHold(const std::array<double, 2>& x0, double u, double h) {
  std::array<double, 2> x = x0;
  const int n = 200;
  const double dt = h / n;
  const auto f = [u](const std::array<double, 2>& s) {
    return std::array<double, 2>{s[1], (1.0 - s[0] * s[0]) * s[1] - s[0] + u};
  };
  for (int i = 0; i < n; ++i) {
    const auto k1 = f(x);
    const auto k2 = f({x[0] + dt / 2 * k1[0], x[1] + dt / 2 * k1[1]});
    const auto k3 = f({x[0] + dt / 2 * k2[0], x[1] + dt / 2 * k2[1]});
    const auto k4 = f({x[0] + dt * k3[0], x[1] + dt * k3[1]});
    for (int j = 0; j < 2; ++j) x[j] += dt / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
  }
  return x;
}

TEST_F(RecedingControllerTest, ClampedCommandReplansFromThePlantModel) {
  ControllerOptions<double, 2, 1> options(1e-3);
  options.u_min = {-0.05};
  options.u_max = {0.05};
  EXPECT_TRUE(options.replan_when_saturated);  // the default
  RecedingController<TManoPlanner<Model, double>, VanDerPol> c(planner_, VanDerPol{}, options);
  c.SetReference({0.5}, 0.0);
  c.Observe({1.0, -0.2}, 0.0);
  int saturated = 0;
  for (int k = 0; k < 50; ++k) {
    const double t = k * 1e-3;
    std::array<double, 2> x_at_t;
    std::array<double, 1> unused;
    planner_.Plan(std::max(0.0, t - c.plan_time()), c.plan_origin(), {0.5}, &x_at_t, &unused);
    std::array<double, 1> u;
    const std::uint32_t status = c.Command(t, &u);
    EXPECT_EQ(status & kStatusTimeReversed, 0u) << t;  // a re-plan at t + h is not "time reversed"
    if (!(status & kStatusSaturated)) {
      EXPECT_EQ(status & kStatusReplanned, 0u) << t;
      continue;
    }
    ++saturated;
    ASSERT_TRUE(status & kStatusReplanned) << t;
    EXPECT_DOUBLE_EQ(c.plan_time(), t + 1e-3);
    const auto expected = PlantAfterHold(x_at_t, u[0], 1e-3);
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(c.plan_origin()[i], expected[i], 1e-12) << t;
  }
  EXPECT_GT(saturated, 10);  // the random model asks for more than the limits allow
  // An observation takes over from the model's prediction.
  c.Observe({0.3, 0.1}, 0.06);
  EXPECT_EQ(c.plan_origin(), (std::array<double, 2>{0.3, 0.1}));
  EXPECT_EQ(c.plan_time(), 0.06);
}

TEST_F(RecedingControllerTest, WithoutAPlantModelAClampedCommandIsOnlyClamped) {
  ControllerOptions<double, 2, 1> options(1e-3);
  options.u_min = {-0.05};
  options.u_max = {0.05};
  options.replan_when_saturated = true;  // no model: nothing to re-plan with
  RecedingController<TManoPlanner<Model, double>> c(planner_, options);
  c.SetReference({0.5}, 0.0);
  c.Observe({1.0, -0.2}, 0.0);
  std::array<double, 1> u;
  EXPECT_EQ(c.Command(0.0, &u), kStatusSaturated);
  EXPECT_EQ(c.plan_time(), 0.0);
  // With the model but the option off, likewise.
  options.replan_when_saturated = false;
  RecedingController<TManoPlanner<Model, double>, VanDerPol> off(planner_, VanDerPol{}, options);
  off.SetReference({0.5}, 0.0);
  off.Observe({1.0, -0.2}, 0.0);
  EXPECT_EQ(off.Command(0.0, &u), kStatusSaturated);
  EXPECT_EQ(off.plan_time(), 0.0);
}

TEST(RecedingControllerGuardTest, NonFinitePlanGivesTheFallback) {
  ControllerOptions<float, 2, 1> options(0.0f);
  options.fallback = {0.25f};
  RecedingController<BrokenPlanner> c(BrokenPlanner{}, options);
  c.SetReference({0.0f}, 0.0f);
  c.Observe({0.0f, 0.0f}, 0.0f);
  std::array<float, 1> u;
  EXPECT_EQ(c.Command(0.5f, &u), kStatusFallback);
  EXPECT_EQ(u[0], 0.25f);
  EXPECT_EQ(c.Command(-1.0f, &u), kStatusFallback | kStatusTimeReversed);
}

// The controller interface (hion/controller.h): the controller models it, and the trait rejects
// what does not.
struct MissingPredict : ControllerTypes<double, 2, 1, 1> {
  std::uint32_t Observe(const State&, double) { return 0; }
  std::uint32_t SetReference(const Reference&, double) { return 0; }
  std::uint32_t Command(double, Control*) { return 0; }
};
struct BoolObserve : MissingPredict {
  bool Observe(const State&, double) { return true; }
  std::uint32_t Predict(double, State*, Control*) { return 0; }
};
struct VectorState : MissingPredict {
  using State = std::vector<double>;
  std::uint32_t Predict(double, State*, Control*) { return 0; }
};
struct Complete : MissingPredict {
  std::uint32_t Predict(double, State*, Control*) { return 0; }
};
static_assert(IsController<RecedingController<TManoPlanner<Model, double>>>::value);
static_assert(IsController<RecedingController<BrokenPlanner, VanDerPol>>::value);
static_assert(IsController<Complete>::value);
static_assert(!IsController<MissingPredict>::value);
static_assert(!IsController<BoolObserve>::value);
static_assert(!IsController<VectorState>::value);
static_assert(!IsController<BrokenPlanner>::value);
static_assert(!HasPredictCostate<RecedingController<BrokenPlanner>>::value);
// The hold has no silent default (see ControllerOptions::hold).
static_assert(!std::is_default_constructible_v<ControllerOptions<float, 2, 1>>);
static_assert(!std::is_convertible_v<float, ControllerOptions<float, 2, 1>>);

TEST(ControllerOptionsTest, TheConstructorSetsTheHoldAndNoLimits) {
  const ControllerOptions<float, 2, 1> options(1e-3f);
  EXPECT_EQ(options.hold, 1e-3f);
  EXPECT_EQ(options.u_max[0], std::numeric_limits<float>::infinity());
  EXPECT_EQ(options.x_min[1], -std::numeric_limits<float>::infinity());
  EXPECT_TRUE(options.replan_when_saturated);
  EXPECT_FALSE(options.rebase_late_observations);
}

}  // namespace
}  // namespace hion
