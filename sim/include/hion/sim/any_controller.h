// Hion — one run-time interface for every closed-loop controller the simulator can run.
//
// SimulateLoop is a template and runs any controller type directly; hion-sim chooses the
// controller from a scenario file at run time, so it needs one type for all of them. That type is
// AnyController<N, M, R>: double in, double out, virtual calls (a few ns against the µs–ms a
// controller call costs). ControllerAdapter<C> wraps any controller (hion/controller.h, and
// optionally PredictCostate) into it, converting between double and C::Scalar.
//
// Host only (virtual functions, heap at construction).
#ifndef HION_SIM_ANY_CONTROLLER_H_
#define HION_SIM_ANY_CONTROLLER_H_

#include <array>
#include <cstdint>
#include <limits>
#include <utility>

#include "hion/controller.h"
#include "hion/sim/closed_loop.h"

namespace hion::sim {

/// A controller behind a virtual interface, in double. See the file comment.
template <int N, int M, int R>
class AnyController : public ControllerTypes<double, N, M, R> {
  using Types = ControllerTypes<double, N, M, R>;

 public:
  using typename Types::Control;
  using typename Types::Reference;
  using typename Types::State;

  virtual ~AnyController() {
    static_assert(IsController<AnyController>::value,
                  "not a controller of hion/controller.h (its aliases; Observe, "
                  "SetReference, Command, Predict)");
  }

  /// A measured state at time t (RecedingController::Observe).
  virtual std::uint32_t Observe(const State& x, double t) = 0;
  /// A new reference at time t (RecedingController::SetReference).
  virtual std::uint32_t SetReference(const Reference& x_r, double t) = 0;
  /// The command to apply from time t (RecedingController::Command).
  virtual std::uint32_t Command(double t, Control* u) = 0;
  /// The controller's predicted state and control at t, for the record.
  virtual std::uint32_t Predict(double t, State* x, Control* u) = 0;
  /// The co-state estimate λ(t); all NaN for controllers that have none.
  virtual void PredictCostate(double /*t*/, State* costate) {
    costate->fill(std::numeric_limits<double>::quiet_NaN());
  }
};

/// Wraps a controller `C` (owned) as an AnyController. See the file comment.
template <class C>
class ControllerAdapter final
    : public AnyController<C::kStates, C::kControls, C::kReferenced> {
  using Base = AnyController<C::kStates, C::kControls, C::kReferenced>;
  using S = typename C::Scalar;

 public:
  using typename Base::Control;
  using typename Base::Reference;
  using typename Base::State;

  template <class... Args>
  explicit ControllerAdapter(Args&&... args) : controller_(std::forward<Args>(args)...) {
    static_assert(IsController<C>::value,
                  "not a controller of hion/controller.h (its aliases; Observe, "
                  "SetReference, Command, Predict)");
  }

  C& controller() { return controller_; }

  std::uint32_t Observe(const State& x, double t) override {
    return controller_.Observe(Cast<S>(x), static_cast<S>(t));
  }
  std::uint32_t SetReference(const Reference& x_r, double t) override {
    return controller_.SetReference(Cast<S>(x_r), static_cast<S>(t));
  }
  std::uint32_t Command(double t, Control* u) override {
    std::array<S, C::kControls> u_s;
    const std::uint32_t status = controller_.Command(static_cast<S>(t), &u_s);
    *u = Cast<double>(u_s);
    return status;
  }
  std::uint32_t Predict(double t, State* x, Control* u) override {
    std::array<S, C::kStates> x_s;
    std::array<S, C::kControls> u_s;
    const std::uint32_t status = controller_.Predict(static_cast<S>(t), &x_s, &u_s);
    *x = Cast<double>(x_s);
    *u = Cast<double>(u_s);
    return status;
  }
  void PredictCostate(double t, State* costate) override {
    if constexpr (HasPredictCostate<C>::value) {
      std::array<S, C::kStates> l_s;
      controller_.PredictCostate(static_cast<S>(t), &l_s);
      *costate = Cast<double>(l_s);
    } else {
      Base::PredictCostate(t, costate);
    }
  }

 private:
  template <class To, class From, std::size_t K>
  static std::array<To, K> Cast(const std::array<From, K>& a) {
    std::array<To, K> out;
    for (std::size_t i = 0; i < K; ++i) out[i] = static_cast<To>(a[i]);
    return out;
  }

  C controller_;
};

}  // namespace hion::sim

#endif  // HION_SIM_ANY_CONTROLLER_H_
