// RecedingController under adversarial input (issue #14, classes 1 and 3): absurd times (gaps of
// 1e30 s, clocks going backwards, t near the largest float), absurd holds, states and references
// (1e38, 1e30), NaN and disordered limits, a fallback outside the limits, and seeded random
// sequences of all of these. For float and double, the template model (TManoPlanner) and
// generated headers, all from weights/vdp-compare.json.
//
// Every call goes through a planner that counts its Plan evaluations. Asserted: no call makes
// more than kMaxPlanEvaluationsPerCall (8) of them; every command is finite and within the
// limits; the status says what happened. A SIGALRM watchdog ends a test that hangs (as the old
// roll-forward loop did: in float and double, t̂ - t_f == t̂ once t̂ is about 1e30).
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "adversarial_vdp_double.hpp"  // generated, double
#include "adversarial_vdp_float.hpp"   // generated, float
#include "hion/model/formats.h"
#include "hion/model/setup.h"
#include "hion/model/training_box.h"
#include "hion/random.h"
#include "hion/receding_controller.h"
#include "hion/systems/van_der_pol.h"
#include "hion/tmano_planner.h"
#include "counting_planner.h"
#include "shipped_vdp.h"

namespace hion {
namespace {

// ---- planners -----------------------------------------------------------------------------

using testing::CountingPlanner;  // counts Plan evaluations (counting_planner.h)

/// weights/vdp-compare.json as the host loads it, once per process.
struct Shipped : testing::ShippedVdp {
  static const Shipped& Get() {
    static const Shipped shipped;
    return shipped;
  }

 private:
  Shipped() {
    std::string error;
    EXPECT_TRUE(Load(std::string(HION_WEIGHTS_DIR) + "/vdp-compare.json", &error)) << error;
  }
};

using ShippedModel = Shipped::Setup::Model;

/// The template model with the weights' training box (model::TrainingBoxOf): what a host does.
template <class S>
struct TemplateKind {
  using Planner = TManoPlanner<ShippedModel, S>;
  static Planner Make() {
    const Shipped& s = Shipped::Get();
    const S* params = nullptr;
    if constexpr (std::is_same_v<S, float>) params = s.params_float.data();
    else params = s.params.data();
    return Planner(&*s.setup.model, params, static_cast<S>(s.weights.problem.horizon),
                   model::TrainingBoxOf<S, 2, 1>(s.weights.problem));
  }
};

/// A generated header's Model: it carries its box as constexpr.
template <class M>
struct GeneratedKind {
  using Planner = M;
  static Planner Make() { return Planner{}; }
};

using Kinds = ::testing::Types<TemplateKind<double>, TemplateKind<float>,
                               GeneratedKind<adversarial_vdp_float::Model>,
                               GeneratedKind<adversarial_vdp_double::Model>>;

// ---- the checked controller ------------------------------------------------------------------

template <class Kind>
class ControllerAdversarialTest : public ::testing::Test {
 protected:
  using Planner = CountingPlanner<typename Kind::Planner>;
  using Controller = RecedingController<Planner, VanDerPol>;
  using S = typename Planner::Scalar;
  using Options = typename Controller::Options;
  using State = typename Controller::State;
  using Control = typename Controller::Control;
  using Reference = typename Controller::Reference;

  static constexpr S kMax = std::numeric_limits<S>::max();
  static constexpr S kInf = std::numeric_limits<S>::infinity();
  static S NaN() { return std::numeric_limits<S>::quiet_NaN(); }
  /// A status without kStatusCoarseClock: absurd times are also too coarse for any hold, which
  /// CoarseClockFlagFollowsTheSpacingOfTimes checks on its own.
  static std::uint32_t NotClock(std::uint32_t status) { return status & ~std::uint32_t{kStatusCoarseClock}; }

  void SetUp() override { alarm(30); }  // a hang fails in 30 s, not at ctest's timeout
  void TearDown() override { alarm(0); }

  Controller Make(const Options& options) {
    return Controller(Planner{Kind::Make(), &plans_}, VanDerPol{}, options);
  }
  /// The uncounted planner, as an oracle.
  typename Kind::Planner Oracle() const { return Kind::Make(); }

  // Each call through these: at most kMaxPlanEvaluationsPerCall plans, and commands checked.
  template <class F>
  std::uint32_t Bounded(F&& call, const char* what) {
    const long before = plans_;
    const std::uint32_t status = call();
    EXPECT_LE(plans_ - before, Controller::kMaxPlanEvaluationsPerCall) << what;
    return status;
  }
  std::uint32_t Observe(Controller& c, const State& x, S t) {
    return Bounded([&] { return c.Observe(x, t); }, "Observe");
  }
  std::uint32_t SetReference(Controller& c, const Reference& r, S t) {
    return Bounded([&] { return c.SetReference(r, t); }, "SetReference");
  }
  std::uint32_t Predict(Controller& c, S t) {
    State x;
    Control u;
    return Bounded([&] { return c.Predict(t, &x, &u); }, "Predict");
  }
  /// Command, with the command checked: finite, and within the limits in use when the options
  /// are valid (within those that are ordered numbers when not).
  std::uint32_t Command(Controller& c, S t, Control* u) {
    const std::uint32_t status = Bounded([&] { return c.Command(t, u); }, "Command");
    const Options& o = c.options();
    for (int k = 0; k < Controller::kControls; ++k) {
      EXPECT_TRUE(std::isfinite((*u)[k])) << "t " << t << " status " << status;
      if (!c.valid() && !(o.u_min[k] <= o.u_max[k])) continue;  // no limits to be within
      if (std::isfinite(o.u_min[k])) {
        EXPECT_GE((*u)[k], o.u_min[k]) << t;
      }
      if (std::isfinite(o.u_max[k])) {
        EXPECT_LE((*u)[k], o.u_max[k]) << t;
      }
    }
    EXPECT_EQ(c.valid(), (status & kStatusInvalidOptions) == 0) << status;
    return status;
  }
  Control Plan(S t_hat, const State& x_o, const Reference& x_r) const {
    State x;
    Control u;
    Oracle().Plan(t_hat, x_o, x_r, &x, &u);
    return u;
  }

  long plans_ = 0;
};

TYPED_TEST_SUITE(ControllerAdversarialTest, Kinds);

// The bound the promise states (receding_controller.h): re-base 2, roll 4, plan 1, clamp 1.
static_assert(RecedingController<TManoPlanner<ShippedModel, double>>::kMaxPlanEvaluationsPerCall == 8);

// ---- the training box, by default ------------------------------------------------------------

TYPED_TEST(ControllerAdversarialTest, DefaultOptionsFlagOutsideTheTrainingBox) {
  using S = typename TestFixture::S;
  auto c = this->Make(typename TestFixture::Options(S(1e-3)));
  ASSERT_TRUE(c.valid());
  // vdp-compare: x_0 ~ U[-5, 5], x_1 ~ N(0, 1) → ±4; x_r = x_0 + N(0, 1) → [-9, 9].
  EXPECT_EQ(c.options().x_min, (typename TestFixture::State{S(-5), S(-4)}));
  EXPECT_EQ(c.options().x_max, (typename TestFixture::State{S(5), S(4)}));
  EXPECT_EQ(c.options().r_min[0], S(-9));
  EXPECT_EQ(c.options().r_max[0], S(9));
  EXPECT_EQ(this->SetReference(c, {S(8.5)}, S(0)), kStatusOk);
  EXPECT_EQ(this->SetReference(c, {S(9.5)}, S(0)), kStatusReferenceOutOfRange);
  EXPECT_EQ(this->SetReference(c, {S(-1e30)}, S(0)), kStatusReferenceOutOfRange);
  EXPECT_EQ(this->Observe(c, {S(4.9), S(-3.9)}, S(0)), kStatusOk);
  EXPECT_EQ(this->Observe(c, {S(5.5), S(0)}, S(0.1)), kStatusOutOfDistribution);
  EXPECT_EQ(this->Observe(c, {S(0), S(-4.5)}, S(0.2)), kStatusOutOfDistribution);
  // Explicit bounds win; training_box_from_planner = false leaves the others unbounded.
  typename TestFixture::Options options(S(1e-3));
  options.x_max[0] = S(10);
  options.training_box_from_planner = false;
  auto own = this->Make(options);
  EXPECT_EQ(own.options().x_max[0], S(10));
  EXPECT_EQ(own.options().x_min[0], -TestFixture::kInf);
  EXPECT_EQ(this->Observe(own, {S(7), S(100)}, S(0)), kStatusOk);
}

TYPED_TEST(ControllerAdversarialTest, HugeObservationsAreFlaggedAndCommandsStayInLimits) {
  using S = typename TestFixture::S;
  typename TestFixture::Options options(S(1e-3));
  options.u_min = {S(-40)};
  options.u_max = {S(40)};
  auto c = this->Make(options);
  this->SetReference(c, {S(0)}, S(0));
  for (const S big : {S(1e38), S(-1e38), S(1e30), TestFixture::kMax}) {
    EXPECT_EQ(this->Observe(c, {big, -big}, S(1)), kStatusOutOfDistribution) << big;
    typename TestFixture::Control u;
    const std::uint32_t status = this->Command(c, S(1.001), &u);
    EXPECT_TRUE(status & (kStatusSaturated | kStatusFallback)) << big << " " << status;
  }
}

// ---- time ------------------------------------------------------------------------------------

TYPED_TEST(ControllerAdversarialTest, GapsBeyondTheStaleLimitHoldThePlansEnd) {
  using S = typename TestFixture::S;
  using C = typename TestFixture::Controller;
  for (const BeyondHorizon policy : {BeyondHorizon::kReplanFromPrediction, BeyondHorizon::kHoldEnd,
                                     BeyondHorizon::kExtrapolate}) {
    typename TestFixture::Options options(S(0));
    options.beyond_horizon = policy;
    auto c = this->Make(options);
    const S t_f = this->Oracle().Horizon();
    this->SetReference(c, {S(0.5)}, S(0));
    this->Observe(c, {S(1), S(-0.2)}, S(0));
    const auto u_end = this->Plan(t_f, {S(1), S(-0.2)}, {S(0.5)});
    for (const S t : {S(C::kStaleHorizons) * t_f * S(1.01), S(1e6), S(1e30), TestFixture::kMax}) {
      typename TestFixture::Control u;
      EXPECT_EQ(TestFixture::NotClock(this->Command(c, t, &u)), kStatusBeyondHorizon | kStatusStale) << t;
      EXPECT_EQ(u, u_end) << t;
      EXPECT_EQ(c.plan_time(), S(0)) << "a stale plan is not rolled forward";
    }
  }
}

TYPED_TEST(ControllerAdversarialTest, GapsWithinTheStaleLimitStillRecede) {
  using S = typename TestFixture::S;
  auto c = this->Make(typename TestFixture::Options(S(0)));
  const S t_f = this->Oracle().Horizon();
  this->SetReference(c, {S(0.5)}, S(0));
  this->Observe(c, {S(1), S(-0.2)}, S(0));
  typename TestFixture::Control u;
  const long before = this->plans_;
  EXPECT_EQ(this->Command(c, S(3.5) * t_f, &u), kStatusBeyondHorizon | kStatusReplanned);
  EXPECT_EQ(this->plans_ - before, 4);  // three horizons rolled, then the plan
  EXPECT_EQ(c.plan_time(), S(3) * t_f);
}

TYPED_TEST(ControllerAdversarialTest, TimeNearTheLargestScalar) {
  using S = typename TestFixture::S;
  const S max = TestFixture::kMax;
  auto c = this->Make(typename TestFixture::Options(S(1e-3)));
  typename TestFixture::Control u;
  this->SetReference(c, {S(0)}, max);
  EXPECT_EQ(TestFixture::NotClock(this->Observe(c, {S(1), S(0)}, max)), kStatusOk);
  EXPECT_EQ(TestFixture::NotClock(this->Command(c, max, &u)), kStatusOk);
  EXPECT_TRUE(this->Command(c, -max, &u) & kStatusTimeReversed);
  // -max after max: older by ∞, a restart of the clock.
  EXPECT_EQ(TestFixture::NotClock(this->Observe(c, {S(1), S(0)}, -max)), kStatusTimeReversed);
  EXPECT_EQ(TestFixture::NotClock(this->Command(c, max, &u)), kStatusBeyondHorizon | kStatusStale);  // t̂ = ∞
  EXPECT_EQ(this->Command(c, TestFixture::kInf, &u), kStatusNoPlan);
  EXPECT_EQ(this->Predict(c, TestFixture::NaN()), kStatusNoPlan);
}

// kStatusCoarseClock on exactly the times whose spacing (the next float after |t|, computed
// here) exceeds a sixteenth of the hold, or of t_f / 1024 without one.
TYPED_TEST(ControllerAdversarialTest, CoarseClockFlagFollowsTheSpacingOfTimes) {
  using S = typename TestFixture::S;
  const S t_f = this->Oracle().Horizon();
  for (const S hold : {S(0), S(1e-3)}) {
    const S needed = (hold > S(0) ? hold : t_f / S(1024)) / S(16);
    for (const S t : {S(0), S(1), S(500), S(1024), S(1e6), S(1e30), -S(1e30), TestFixture::kMax,
                      -TestFixture::kMax}) {
      auto c = this->Make(typename TestFixture::Options(hold));
      const S a = std::fabs(t);
      const bool coarse = std::nextafter(a, TestFixture::kInf) - a > needed;
      const std::uint32_t expected = coarse ? kStatusCoarseClock : kStatusOk;
      EXPECT_EQ(this->SetReference(c, {S(0)}, t) & kStatusCoarseClock, expected) << t << " " << hold;
      EXPECT_EQ(this->Observe(c, {S(1), S(0)}, t) & kStatusCoarseClock, expected) << t << " " << hold;
      typename TestFixture::Control u;
      EXPECT_EQ(this->Command(c, t, &u) & kStatusCoarseClock, expected) << t << " " << hold;
    }
  }
}

TYPED_TEST(ControllerAdversarialTest, ObservationsThatGoBackwards) {
  using S = typename TestFixture::S;
  auto c = this->Make(typename TestFixture::Options(S(0)));
  const S t_f = this->Oracle().Horizon();
  this->SetReference(c, {S(0.5)}, S(0));
  EXPECT_EQ(this->Observe(c, {S(1), S(-0.2)}, S(10)), kStatusOk);
  EXPECT_EQ(this->Observe(c, {S(0.5), S(0)}, S(9.9)), kStatusRejectedObservation | kStatusTimeReversed);
  EXPECT_EQ(c.plan_origin(), (typename TestFixture::State{S(1), S(-0.2)}));
  EXPECT_EQ(this->Observe(c, {S(0.5), S(0)}, S(10)), kStatusOk);  // the same stamp again
  // Older by more than the stale limit: the clock restarted.
  const S restart = S(10) - S(TestFixture::Controller::kStaleHorizons + 1) * t_f;
  EXPECT_EQ(this->Observe(c, {S(0.3), S(0)}, restart), kStatusTimeReversed);
  EXPECT_EQ(c.plan_time(), restart);
  EXPECT_EQ(TestFixture::NotClock(this->Observe(c, {S(0.3), S(0)}, S(-1e30))), kStatusTimeReversed);
  EXPECT_EQ(TestFixture::NotClock(this->Observe(c, {S(0.3), S(0)}, S(-1e30) + S(1e24))), kStatusOk);
}

TYPED_TEST(ControllerAdversarialTest, CommandsBeforeThePlanPlayItsStart) {
  using S = typename TestFixture::S;
  auto c = this->Make(typename TestFixture::Options(S(0)));
  this->SetReference(c, {S(0.5)}, S(0));
  this->Observe(c, {S(1), S(-0.2)}, S(10));
  typename TestFixture::Control u;
  for (const S t : {S(9), S(-1e30), -TestFixture::kMax}) {
    EXPECT_EQ(TestFixture::NotClock(this->Command(c, t, &u)), kStatusTimeReversed) << t;
    EXPECT_EQ(u, this->Plan(S(0), {S(1), S(-0.2)}, {S(0.5)})) << t;
  }
}

TYPED_TEST(ControllerAdversarialTest, ReferencesFarInTheFutureOrPastDoNotReplan) {
  using S = typename TestFixture::S;
  auto c = this->Make(typename TestFixture::Options(S(0)));
  this->SetReference(c, {S(0.5)}, S(0));
  this->Observe(c, {S(1), S(-0.2)}, S(10));
  EXPECT_EQ(TestFixture::NotClock(this->SetReference(c, {S(0)}, S(1e30))), kStatusBeyondHorizon | kStatusStale);
  EXPECT_EQ(c.plan_time(), S(10));
  EXPECT_EQ(c.reference()[0], S(0));
  EXPECT_EQ(TestFixture::NotClock(this->SetReference(c, {S(0.25)}, S(-1e30))), kStatusTimeReversed);
  EXPECT_EQ(c.plan_time(), S(10));
  EXPECT_EQ(c.reference()[0], S(0.25));
  EXPECT_EQ(this->SetReference(c, {S(0.3)}, S(11)), kStatusReplanned);  // on the plan: as before
  EXPECT_EQ(c.plan_time(), S(11));
}

// ---- options ---------------------------------------------------------------------------------

TYPED_TEST(ControllerAdversarialTest, AbsurdHoldsAndNaNLimitsMakeTheOptionsInvalid) {
  using S = typename TestFixture::S;
  using Options = typename TestFixture::Options;
  const S nan = TestFixture::NaN(), inf = TestFixture::kInf;
  std::vector<Options> invalid;
  for (const S hold : {nan, S(-1e-3), inf, S(10), TestFixture::kMax}) invalid.push_back(Options(hold));
  const auto with = [&](auto edit) {
    Options o(S(1e-3));
    edit(o);
    invalid.push_back(o);
  };
  with([&](Options& o) { o.u_min[0] = nan; });
  with([&](Options& o) { o.u_max[0] = nan; });
  with([&](Options& o) { o.x_min[1] = nan; });
  with([&](Options& o) { o.x_max[0] = nan; });
  with([&](Options& o) { o.r_min[0] = nan; });
  with([&](Options& o) { o.r_max[0] = nan; });
  with([&](Options& o) { o.u_min[0] = S(1), o.u_max[0] = S(-1); });
  with([&](Options& o) { o.u_min[0] = inf; });
  with([&](Options& o) { o.u_max[0] = -inf; });
  with([&](Options& o) { o.x_min[0] = S(1), o.x_max[0] = S(0); });
  with([&](Options& o) { o.fallback[0] = nan; });
  with([&](Options& o) { o.fallback[0] = inf, o.u_min[0] = nan; });
  for (std::size_t k = 0; k < invalid.size(); ++k) {
    auto c = this->Make(invalid[k]);
    EXPECT_FALSE(c.valid()) << k;
    const long before = this->plans_;
    EXPECT_EQ(this->SetReference(c, {S(0)}, S(0)), kStatusInvalidOptions | kStatusRejectedReference) << k;
    EXPECT_EQ(this->Observe(c, {S(1), S(0)}, S(0)), kStatusInvalidOptions | kStatusRejectedObservation) << k;
    typename TestFixture::Control u;
    EXPECT_EQ(this->Command(c, S(0.5), &u), kStatusInvalidOptions | kStatusNoPlan) << k;
    EXPECT_EQ(this->Predict(c, S(0.5)), kStatusInvalidOptions | kStatusNoPlan) << k;
    EXPECT_EQ(this->plans_, before) << k;
  }
  EXPECT_TRUE(Options(S(1e-3)).Valid());
  EXPECT_TRUE(Options(S(0)).Valid());
}

TYPED_TEST(ControllerAdversarialTest, TheFallbackIsClampedToTheLimits) {
  using S = typename TestFixture::S;
  typename TestFixture::Options options(S(1e-3));
  options.fallback = {S(100)};
  options.u_min = {S(-1)};
  options.u_max = {S(1)};
  auto c = this->Make(options);
  ASSERT_TRUE(c.valid());
  EXPECT_EQ(c.options().fallback[0], S(1));
  typename TestFixture::Control u;
  EXPECT_EQ(this->Command(c, S(0), &u), kStatusNoPlan);
  EXPECT_EQ(u[0], S(1));
}

// ---- seeded random sequences -----------------------------------------------------------------

TYPED_TEST(ControllerAdversarialTest, RandomSequencesStayBoundedFiniteAndInLimits) {
  using S = typename TestFixture::S;
  using Options = typename TestFixture::Options;
  const S nan = TestFixture::NaN(), inf = TestFixture::kInf;
  RandomStream random(14);
  const auto pick = [&](int n) { return static_cast<int>(random.Unit() * n); };
  // A time, state or reference value: ordinary most of the time, else something absurd.
  const auto absurd = [&]() -> S {
    switch (pick(8)) {
      case 0: return nan;
      case 1: return pick(2) ? inf : -inf;
      case 2: return pick(2) ? TestFixture::kMax : -TestFixture::kMax;
      default: {
        const double magnitude = std::pow(10.0, random.Uniform(-3.0, 38.0));
        return static_cast<S>(pick(2) ? magnitude : -magnitude);
      }
    }
  };
  const auto value = [&](double scale) { return pick(10) ? S(scale * random.Normal()) : absurd(); };
  int commands = 0, invalid = 0, stale = 0, reversed = 0;
  for (int sequence = 0; sequence < 40; ++sequence) {
    Options options(pick(6) ? S(1e-3) : value(1.0));
    options.beyond_horizon = static_cast<BeyondHorizon>(pick(3));
    options.rebase_late_observations = pick(2) != 0;
    if (pick(2)) {
      const S limit = pick(4) ? S(40) : std::abs(value(1e-2));
      options.u_min = {pick(8) ? -limit : value(1.0)};
      options.u_max = {pick(8) ? limit : value(1.0)};
    }
    options.fallback = {pick(4) ? S(0) : value(100.0)};
    if (!pick(8)) options.x_min[pick(2)] = value(5.0);
    auto c = this->Make(options);
    invalid += !c.valid();
    S t = S(random.Uniform(-100.0, 100.0));
    for (int call = 0; call < 200; ++call) {
      // Mostly a 1 ms tick; sometimes a jump anywhere, or a non-finite time.
      const S previous = t;
      t = pick(20) ? t + S(1e-3) * S(1 + pick(600)) : absurd();
      switch (pick(10)) {
        case 0:
        case 1:
        case 2: {
          const typename TestFixture::State x{value(3.0), value(1.0)};
          const std::uint32_t s = this->Observe(c, x, t);
          reversed += (s & kStatusTimeReversed) != 0;
          if (!c.valid() || !std::isfinite(t) || !AllFinite(x)) {
            EXPECT_TRUE(s & kStatusRejectedObservation) << s;
          } else if (!(s & kStatusRejectedObservation)) {
            bool outside = false;
            for (int i = 0; i < 2; ++i)
              outside = outside || x[i] < c.options().x_min[i] || x[i] > c.options().x_max[i];
            EXPECT_EQ(outside, (s & kStatusOutOfDistribution) != 0) << x[0] << " " << x[1];
          }
          break;
        }
        case 3: this->SetReference(c, {value(1.0)}, t); break;
        case 4: this->Predict(c, t); break;
        default: {
          typename TestFixture::Control u;
          const std::uint32_t s = this->Command(c, t, &u);
          stale += (s & kStatusStale) != 0;
          ++commands;
          if (!std::isfinite(t)) {
            EXPECT_TRUE(s & kStatusNoPlan) << s;
          }
        }
      }
      if (!std::isfinite(t)) t = previous;
    }
  }
  // The sequences reached what they are for.
  EXPECT_GT(commands, 2000);
  EXPECT_GT(invalid, 2);
  EXPECT_GT(stale, 10);
  EXPECT_GT(reversed, 10);
}

}  // namespace
}  // namespace hion
