// Fuzz target: hion::RecedingController (runtime/include/hion/receding_controller.h) under any
// sequence of calls. The bytes choose the scalar (float or double), whether the controller has a
// plant model (VanDerPol, for re-plans after clamped commands), the planner's training box and
// horizon, the options (hold, beyond-horizon policy, re-basing, limits, box, fallback: NaN, ±∞,
// the largest and smallest numbers, -0, ordinary values), then a sequence of Observe,
// SetReference, Command and Predict calls with states, references and times (ticks forward, jumps
// of many horizons, steps backwards, absolute NaN, ±∞, huge, tiny, negative) and new options
// part way (the options are fixed at construction, so "changing" them is a new controller). The
// planner is the template T-mano model (TManoPlanner) of weights/vdp-compare.json, as a host
// runs it, behind a wrapper that counts its Plan evaluations.
//
// Invariants, the promise of receding_controller.h (as
// tests/runtime/controller_adversarial_test.cpp asserts it on hand-made and seeded sequences),
// checked after every call:
//   - bounded work: no call makes more than kMaxPlanEvaluationsPerCall Plan evaluations; the
//     constructor and every call with invalid options make none;
//   - valid() is what ControllerOptions' documented rules say of the options with the planner's
//     box merged in (bounds left infinite taken from it) and the horizon (finite, > 0, >= hold);
//     the options in use are those, with the fallback made finite and clamped to the limits that
//     are numbers;
//   - with invalid options every call returns exactly kStatusInvalidOptions and its rejection or
//     kStatusNoPlan, and Command gives the fallback;
//   - commands (and Predict's control) are finite; with valid options every command is within
//     [u_min, u_max], kStatusSaturated means it sits on a limit, and without a plan (no accepted
//     observation or reference, or a non-finite time) it is the fallback with kStatusNoPlan;
//   - Observe rejects non-finite states and times, and observations older than the last accepted
//     one by at most kStaleHorizons horizons (kStatusTimeReversed); older by more restarts the
//     clock (accepted, kStatusTimeReversed); an accepted one becomes the plan's origin and is
//     flagged kStatusOutOfDistribution exactly when outside the box in use;
//   - SetReference rejects non-finite references and times and leaves the reference as it was;
//     an accepted one is the reference, flagged kStatusReferenceOutOfRange exactly when outside
//     the range in use; a stale or time-reversed change does not move the plan's origin;
//   - a plan from an observation outside the box says kStatusOutOfDistribution, and one toward a
//     reference outside the range kStatusReferenceOutOfRange, on every Command and Predict that
//     plays it; Predict changes neither the plan's origin nor its time;
//   - kStatusCoarseClock on a call with a finite time exactly when the spacing of times there
//     (the next float after |t|) exceeds a sixteenth of the hold (of t_f / 1024 with none);
//   - every status has only the bits its call can give, and kStatusStale implies
//     kStatusBeyondHorizon.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "counting_planner.h"  // tests/support
#include "shipped_vdp.h"       // tests/support
#include "fuzz_common.h"
#include "hion/model/setup.h"
#include "hion/model/training_box.h"
#include "hion/receding_controller.h"
#include "hion/systems/van_der_pol.h"
#include "hion/tmano_planner.h"

#ifndef HION_FUZZ_WEIGHTS_FILE
#error "HION_FUZZ_WEIGHTS_FILE: the weights file the planner runs (fuzz/CMakeLists.txt)"
#endif

namespace {

using namespace hion;

/// weights/vdp-compare.json as the host loads it, once per process.
struct Shipped : testing::ShippedVdp {
  static const Shipped& Get() {
    static const Shipped shipped;
    return shipped;
  }

 private:
  Shipped() {
    std::string error;
    HION_FUZZ_CHECK(Load(HION_FUZZ_WEIGHTS_FILE, &error), error);
  }
};

using ShippedModel = Shipped::Setup::Model;

using testing::CountingPlanner;  // counts Plan evaluations (tests/support/counting_planner.h)

/// The input, consumed from the front; zeros once it is used up.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return size_ == 0; }
  std::uint8_t Byte() {
    if (size_ == 0) return 0;
    --size_;
    return *data_++;
  }
  bool Bit() { return (Byte() & 1) != 0; }
  template <class T>
  T Raw() {
    unsigned char b[sizeof(T)];
    for (auto& c : b) c = Byte();
    T v;
    std::memcpy(&v, b, sizeof v);
    return v;
  }

  /// A number: ordinary (about `scale`) for most selectors, else an edge of the scalar's range.
  template <class S>
  S Value(double scale) {
    using L = std::numeric_limits<S>;
    const std::uint8_t selector = Byte();
    const S sign = (selector & 1) ? S(-1) : S(1);
    switch (selector >> 1) {
      case 0: return L::quiet_NaN();
      case 1: return sign * L::infinity();
      case 2: return sign * L::max();
      case 3: return sign * L::denorm_min();
      case 4: return sign * L::min();
      case 5: return sign * S(0);  // -0 too
      case 6: return Raw<S>();     // any bits: signalling NaNs, payloads, subnormals
      case 7: return sign * L::epsilon();
      case 8:
      case 9: {  // 10^-40 .. 10^40 (beyond float's range: ±∞ or 0 there, by the scalar's rules)
        const int exponent = static_cast<int>(Byte() % 81) - 40;
        return sign *
               static_cast<S>(std::pow(10.0, exponent > 38 && sizeof(S) == 4 ? 38 : exponent));
      }
      default:  // -8 .. 8 in steps of 1/16, times the scale
        return static_cast<S>(scale * static_cast<double>(static_cast<std::int8_t>(Byte())) / 16.0);
    }
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
};

template <class S>
bool Identical(S a, S b) {
  return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b));
}

template <class S, bool kWithPlant>
class Run {
 public:
  using Planner = CountingPlanner<TManoPlanner<ShippedModel, S>>;
  using Controller = std::conditional_t<kWithPlant, RecedingController<Planner, VanDerPol>,
                                        RecedingController<Planner>>;
  using Options = typename Controller::Options;
  using State = typename Controller::State;
  using Control = typename Controller::Control;
  using Reference = typename Controller::Reference;
  static constexpr int N = Controller::kStates, M = Controller::kControls,
                       R = Controller::kReferenced;
  static constexpr S kInf = std::numeric_limits<S>::infinity();

  explicit Run(Bytes* in) : in_(*in) {}

  void Go() {
    const Shipped& shipped = Shipped::Get();
    const std::uint8_t setup = in_.Byte();
    const S* params = nullptr;
    if constexpr (std::is_same_v<S, float>)
      params = shipped.params_float.data();
    else
      params = shipped.params.data();
    const auto box = (setup & 1) ? model::TrainingBoxOf<S, N, R>(shipped.weights.problem)
                                 : TrainingBox<S, N, R>::Unbounded();
    // Mostly the weights' horizon; sometimes one from the bytes (0, negative, NaN, huge, tiny).
    const S horizon =
        (setup & 2) ? in_.Value<S>(1.0) : static_cast<S>(shipped.weights.problem.horizon);
    planner_ = Planner{TManoPlanner<ShippedModel, S>(&*shipped.setup.model, params, horizon, box),
                       &plans_};
    Configure();
    for (int call = 0; call < 512 && !in_.empty(); ++call) {
      switch (in_.Byte() % 8) {
        case 0:
        case 1: Observe(); break;
        case 2: SetReference(); break;
        case 3:
        case 4:
        case 5: Command(); break;
        case 6: Predict(); break;
        default: Configure(); break;  // new options: a new controller
      }
    }
  }

 private:
  // ---- decoding -----------------------------------------------------------------------------

  Options DecodeOptions() {
    const std::uint8_t how = in_.Byte();
    S hold = S(1e-3);
    switch (how & 3) {
      case 0: break;
      case 1: hold = S(0); break;
      default: hold = in_.Value<S>(1e-2); break;
    }
    Options o(hold);
    o.beyond_horizon = static_cast<BeyondHorizon>((how >> 2) % 3);
    o.rebase_late_observations = (how >> 4) & 1;
    o.replan_when_saturated = (how >> 5) & 1;
    o.training_box_from_planner = (how >> 6) & 1;
    const std::uint8_t which = in_.Byte();
    if (which & 1) o.fallback[0] = in_.Value<S>(100.0);
    if (which & 2) {  // limits: mostly ±40, or anything
      const S limit = (which & 4) ? std::abs(in_.Value<S>(10.0)) : S(40);
      o.u_min[0] = (which & 8) ? in_.Value<S>(10.0) : -limit;
      o.u_max[0] = (which & 16) ? in_.Value<S>(10.0) : limit;
    }
    if (which & 32) o.x_min[in_.Byte() % N] = in_.Value<S>(5.0);
    if (which & 64) o.x_max[in_.Byte() % N] = in_.Value<S>(5.0);
    if (which & 128) (in_.Bit() ? o.r_min[0] : o.r_max[0]) = in_.Value<S>(5.0);
    return o;
  }

  /// The next time: mostly a tick or a few forward; jumps of up to 16 horizons either way;
  /// small steps back; or any number at all. Non-finite times do not become the clock.
  S NextTime() {
    const std::uint8_t kind = in_.Byte();
    const S t_f = planner_.Horizon();
    S t;
    if (kind < 150) {
      t = now_ + S(1e-3) * S(1 + in_.Byte());
    } else if (kind < 190) {
      t = now_ + t_f * S(in_.Byte()) / S(16);
    } else if (kind < 210) {
      t = now_ - S(1e-3) * S(in_.Byte());
    } else if (kind < 225) {
      t = now_ - t_f * S(in_.Byte()) / S(16);
    } else {
      t = in_.Value<S>(100.0);
    }
    if (std::isfinite(t)) now_ = t;
    return t;
  }

  // ---- the model of what the controller must do -----------------------------------------------

  /// ControllerOptions' rules (receding_controller.h): the planner's box fills the bounds left
  /// infinite, then no NaN, a finite hold in [0, t_f] with a finite positive t_f, a finite
  /// fallback, u_min <= u_max with u_min < +∞ and u_max > -∞, x_min <= x_max, r_min <= r_max.
  Options Merged(const Options& given) const {
    Options o = given;
    if (o.training_box_from_planner) {
      for (int i = 0; i < N; ++i) {
        if (o.x_min[i] == -kInf) o.x_min[i] = planner_.TrainingMin()[i];
        if (o.x_max[i] == kInf) o.x_max[i] = planner_.TrainingMax()[i];
      }
      for (int j = 0; j < R; ++j) {
        if (o.r_min[j] == -kInf) o.r_min[j] = planner_.ReferenceMin()[j];
        if (o.r_max[j] == kInf) o.r_max[j] = planner_.ReferenceMax()[j];
      }
    }
    return o;
  }

  bool ExpectValid(const Options& o) const {
    const S t_f = planner_.Horizon();
    if (!std::isfinite(t_f) || !(t_f > S(0))) return false;
    if (!std::isfinite(o.hold) || o.hold < S(0) || o.hold > t_f) return false;
    for (int c = 0; c < M; ++c) {
      if (!std::isfinite(o.fallback[c])) return false;
      if (std::isnan(o.u_min[c]) || std::isnan(o.u_max[c]) || o.u_min[c] > o.u_max[c]) return false;
      if (o.u_min[c] == kInf || o.u_max[c] == -kInf) return false;
    }
    for (int i = 0; i < N; ++i)
      if (std::isnan(o.x_min[i]) || std::isnan(o.x_max[i]) || o.x_min[i] > o.x_max[i]) return false;
    for (int j = 0; j < R; ++j)
      if (std::isnan(o.r_min[j]) || std::isnan(o.r_max[j]) || o.r_min[j] > o.r_max[j]) return false;
    return true;
  }

  void Configure() {
    const Options given = DecodeOptions();
    const long before = plans_;
    controller_.emplace(MakeController(given));
    HION_FUZZ_CHECK(plans_ == before, "the constructor planned");
    const Options expected = Merged(given);
    valid_ = ExpectValid(expected);
    HION_FUZZ_CHECK(
        controller_->valid() == valid_,
        std::string("valid() is ") + (valid_ ? "false" : "true") + " for these options");
    const Options& used = controller_->options();
    for (int i = 0; i < N; ++i)
      HION_FUZZ_CHECK(Identical(used.x_min[i], expected.x_min[i]) &&
                          Identical(used.x_max[i], expected.x_max[i]),
                      "the training box in use is not the merged one");
    for (int j = 0; j < R; ++j)
      HION_FUZZ_CHECK(Identical(used.r_min[j], expected.r_min[j]) &&
                          Identical(used.r_max[j], expected.r_max[j]),
                      "the reference range in use is not the merged one");
    for (int c = 0; c < M; ++c) {
      HION_FUZZ_CHECK(
          Identical(used.u_min[c], given.u_min[c]) && Identical(used.u_max[c], given.u_max[c]),
          "the limits changed");
      // "The fallback made finite (0 for a non-finite component) and clamped to the limits that
      // are numbers" (u_min first: with disordered limits, u_max wins).
      S fallback = std::isfinite(given.fallback[c]) ? given.fallback[c] : S(0);
      if (std::isfinite(given.u_min[c]) && fallback < given.u_min[c]) fallback = given.u_min[c];
      if (std::isfinite(given.u_max[c]) && fallback > given.u_max[c]) fallback = given.u_max[c];
      HION_FUZZ_CHECK(Identical(used.fallback[c], fallback),
                      "the fallback in use is " + std::to_string(used.fallback[c]) + ", expected " +
                          std::to_string(fallback));
    }
    has_observation_ = has_reference_ = false;
    origin_out_ = reference_out_ = false;
  }

  Controller MakeController(const Options& o) {
    if constexpr (kWithPlant)
      return Controller(planner_, VanDerPol{}, o);
    else
      return Controller(planner_, o);
  }

  template <class F>
  std::uint32_t Bounded(F&& call, const char* what) {
    const long before = plans_;
    const std::uint32_t status = call();
    const long made = plans_ - before;
    HION_FUZZ_CHECK(made <= Controller::kMaxPlanEvaluationsPerCall,
                    std::string(what) + " made " + std::to_string(made) + " plan evaluations");
    if (!valid_) HION_FUZZ_CHECK(made == 0, std::string(what) + " planned with invalid options");
    HION_FUZZ_CHECK(((status & kStatusInvalidOptions) != 0) == !valid_,
                    std::string(what) + ": kStatusInvalidOptions is " +
                        ((status & kStatusInvalidOptions) ? "set" : "clear") + " with " +
                        (valid_ ? "valid" : "invalid") + " options");
    HION_FUZZ_CHECK(!(status & kStatusStale) || (status & kStatusBeyondHorizon),
                    std::string(what) + ": stale but not beyond the horizon");
    return status;
  }

  S StaleGap() const { return S(kStaleHorizons) * planner_.Horizon(); }

  void Observe() {
    State x;
    for (auto& v : x) v = in_.Value<S>(2.0);
    const S t = NextTime();
    const std::uint32_t s = Bounded([&] { return controller_->Observe(x, t); }, "Observe");
    if (!valid_) {
      HION_FUZZ_CHECK(s == (kStatusInvalidOptions | kStatusRejectedObservation),
                      "Observe, invalid options");
      return;
    }
    if (!AllFinite(x) || !std::isfinite(t)) {
      HION_FUZZ_CHECK(s == kStatusRejectedObservation,
                      "a non-finite observation: " + std::to_string(s));
      return;
    }
    std::uint32_t expected = CoarseAt(t);
    if (has_observation_ && t < last_observation_) {
      if (last_observation_ - t <= StaleGap()) {
        HION_FUZZ_CHECK(s == (kStatusRejectedObservation | kStatusTimeReversed | CoarseAt(t)),
                        "an older observation was not rejected: " + std::to_string(s));
        return;
      }
      expected |= kStatusTimeReversed;  // a restart of the clock
    }
    const Options& o = controller_->options();
    for (int i = 0; i < N; ++i)
      if (x[i] < o.x_min[i] || x[i] > o.x_max[i]) expected |= kStatusOutOfDistribution;
    HION_FUZZ_CHECK(s == expected, "Observe: status " + std::to_string(s) + ", expected " +
                                       std::to_string(expected));
    HION_FUZZ_CHECK(controller_->plan_origin() == x && Identical(controller_->plan_time(), t),
                    "an accepted observation is not the plan's origin");
    has_observation_ = true;
    last_observation_ = t;
    origin_out_ = (expected & kStatusOutOfDistribution) != 0;
  }

  void SetReference() {
    const Reference r{in_.Value<S>(2.0)};
    const S t = NextTime();
    const Reference before_reference = controller_->reference();
    const S before_origin = controller_->plan_time();
    const std::uint32_t s =
        Bounded([&] { return controller_->SetReference(r, t); }, "SetReference");
    if (!valid_) {
      HION_FUZZ_CHECK(s == (kStatusInvalidOptions | kStatusRejectedReference),
                      "SetReference, invalid options");
      return;
    }
    if (!AllFinite(r) || !std::isfinite(t)) {
      HION_FUZZ_CHECK(s == kStatusRejectedReference,
                      "a non-finite reference: " + std::to_string(s));
      HION_FUZZ_CHECK(controller_->reference() == before_reference,
                      "a rejected reference was kept");
      return;
    }
    const Options& o = controller_->options();
    const bool out = r[0] < o.r_min[0] || r[0] > o.r_max[0];
    HION_FUZZ_CHECK(((s & kStatusReferenceOutOfRange) != 0) == out, "kStatusReferenceOutOfRange");
    HION_FUZZ_CHECK(controller_->reference() == r, "an accepted reference is not in use");
    constexpr std::uint32_t kCanSay = kStatusReferenceOutOfRange | kStatusReplanned |
                                      kStatusBeyondHorizon | kStatusStale | kStatusTimeReversed |
                                      kStatusFallback | kStatusLateObservation |
                                      kStatusOutOfDistribution | kStatusCoarseClock;
    HION_FUZZ_CHECK((s & ~kCanSay) == 0, "SetReference: status " + std::to_string(s));
    HION_FUZZ_CHECK((s & kStatusCoarseClock) == CoarseAt(t), "SetReference: kStatusCoarseClock");
    if (!(has_observation_ && has_reference_) || r == before_reference)
      HION_FUZZ_CHECK((s & ~(kStatusReferenceOutOfRange | kStatusCoarseClock)) == 0,
                      "no re-plan to do, yet status " + std::to_string(s));
    if (s & (kStatusStale | kStatusTimeReversed))
      HION_FUZZ_CHECK(Identical(controller_->plan_time(), before_origin),
                      "a stale or time-reversed reference change moved the plan");
    has_reference_ = true;
    reference_out_ = out;
  }

  /// kStatusCoarseClock if a controller call at t must say it (the rule of
  /// kClockResolutionsPerHold, computed here from the spacing of floats), else kStatusOk.
  std::uint32_t CoarseAt(S t) const {
    if (!std::isfinite(t)) return kStatusOk;
    const S hold = controller_->options().hold;
    const S needed = (hold > S(0) ? hold : planner_.Horizon() / S(1024)) / S(16);
    const S a = std::fabs(t);
    return std::nextafter(a, std::numeric_limits<S>::infinity()) - a > needed ? kStatusCoarseClock
                                                                              : kStatusOk;
  }

  /// What Command and Predict share: a finite control; the fallback without a plan.
  void CheckControl(std::uint32_t s, const Control& u, S t, const char* what) {
    const Options& o = controller_->options();
    for (int c = 0; c < M; ++c)
      HION_FUZZ_CHECK(std::isfinite(u[c]),
                      std::string(what) + ": a non-finite control, status " + std::to_string(s));
    if (!valid_) {
      HION_FUZZ_CHECK(s == (kStatusInvalidOptions | kStatusNoPlan),
                      std::string(what) + ", invalid options");
      HION_FUZZ_CHECK(u == o.fallback,
                      std::string(what) + ": not the fallback with invalid options");
      return;
    }
    if (!(has_observation_ && has_reference_) || !std::isfinite(t))
      HION_FUZZ_CHECK(s & kStatusNoPlan,
                      std::string(what) + " without a plan: " + std::to_string(s));
    if (s & kStatusNoPlan)
      HION_FUZZ_CHECK((s & ~(kStatusNoPlan | kStatusLateObservation | kStatusCoarseClock)) == 0,
                      std::string(what) + ": no plan, yet status " + std::to_string(s));
    if (s & (kStatusNoPlan | kStatusFallback))
      HION_FUZZ_CHECK(u == o.fallback, std::string(what) + ": no plan, but not the fallback");
    constexpr std::uint32_t kCanSay = kStatusNoPlan | kStatusBeyondHorizon | kStatusSaturated |
                                      kStatusFallback | kStatusTimeReversed | kStatusReplanned |
                                      kStatusLateObservation | kStatusStale |
                                      kStatusOutOfDistribution | kStatusReferenceOutOfRange |
                                      kStatusCoarseClock;
    HION_FUZZ_CHECK((s & ~kCanSay) == 0, std::string(what) + ": status " + std::to_string(s));
    HION_FUZZ_CHECK((s & kStatusCoarseClock) == CoarseAt(t),
                    std::string(what) + ": kStatusCoarseClock is not the clock's spacing");
    if (!(s & kStatusNoPlan)) {  // a plan is played: its lasting flags with it
      if (origin_out_)
        HION_FUZZ_CHECK(s & kStatusOutOfDistribution,
                        std::string(what) + ": a plan from outside the box, not flagged");
      HION_FUZZ_CHECK(((s & kStatusReferenceOutOfRange) != 0) == reference_out_,
                      std::string(what) + ": kStatusReferenceOutOfRange is not the reference's");
    }
  }

  void Command() {
    const S t = NextTime();
    Control u;
    u.fill(std::numeric_limits<S>::quiet_NaN());
    const std::uint32_t s = Bounded([&] { return controller_->Command(t, &u); }, "Command");
    CheckControl(s, u, t, "Command");
    if (!valid_) return;
    const Options& o = controller_->options();
    for (int c = 0; c < M; ++c) {
      HION_FUZZ_CHECK(u[c] >= o.u_min[c] && u[c] <= o.u_max[c],
                      "a command outside the limits, status " + std::to_string(s));
    }
    if (s & kStatusSaturated) {
      bool on_a_limit = false;
      for (int c = 0; c < M; ++c)
        on_a_limit = on_a_limit || u[c] == o.u_min[c] || u[c] == o.u_max[c];
      HION_FUZZ_CHECK(on_a_limit, "saturated, but not on a limit");
    }
  }

  void Predict() {
    const S t = NextTime();
    State x;
    Control u;
    u.fill(std::numeric_limits<S>::quiet_NaN());
    const State origin = controller_->plan_origin();
    const S origin_time = controller_->plan_time();
    const std::uint32_t s = Bounded([&] { return controller_->Predict(t, &x, &u); }, "Predict");
    CheckControl(s, u, t, "Predict");
    HION_FUZZ_CHECK(controller_->plan_origin() == origin &&
                        Identical(controller_->plan_time(), origin_time),
                    "Predict moved the plan");
    HION_FUZZ_CHECK(!(s & kStatusSaturated), "Predict does not limit, yet says saturated");
  }

  Bytes& in_;
  long plans_ = 0;
  Planner planner_{TManoPlanner<ShippedModel, S>(nullptr, nullptr, S(1)), &plans_};
  std::optional<Controller> controller_;
  bool valid_ = false;
  bool has_observation_ = false, has_reference_ = false;
  bool origin_out_ = false;     ///< the last accepted observation was outside the box
  bool reference_out_ = false;  ///< the reference in use is outside the range
  S last_observation_ = S(0);
  S now_ = S(0);
};

}  // namespace

extern "C" int HION_FUZZ_ENTRY(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  switch (in.Byte() & 3) {
    case 0: Run<double, true>(&in).Go(); break;
    case 1: Run<float, true>(&in).Go(); break;
    case 2: Run<double, false>(&in).Go(); break;
    default: Run<float, false>(&in).Go(); break;
  }
  return 0;
}
