// Compiled with -fno-exceptions -fno-rtti -Wall -Wextra -Wpedantic -Werror (see CMakeLists.txt):
// every runtime header, with its templates instantiated for float and double, as firmware would.
#include "hion/cost.h"
#include "hion/initialization.h"
#include "hion/mlp.h"
#include "hion/clock.h"
#include "hion/controller.h"
#include "hion/finite.h"
#include "hion/random.h"
#include "hion/receding_controller.h"
#include "hion/rk4.h"
#include "hion/scalar.h"
#include "hion/system.h"
#include "hion/systems/damped_pendulum.h"
#include "hion/systems/double_integrator.h"
#include "hion/systems/rate_limited.h"
#include "hion/systems/van_der_pol.h"
#include "hion/taylor.h"
#include "hion/tmano.h"
#include "hion/tmano_planner.h"

namespace {

template <class System, class T>
T Exercise(const T* params) {
  using Model = hion::TMano<System>;
  const Model model(System{}, {0}, typename Model::StateGenerator(),
                    typename Model::CostateGenerator());
  const auto p = model.template Evaluate<3>(params, T(1), {T(1), T(0)}, {T(0)});
  T sum = p.Control()[0] + p.Costate()[0] + p.State()[1];
  const hion::Taylor<T, 4> t = hion::Taylor<T, 4>::Variable(T(0.5));
  sum += (tanh(t) + exp(t) / (t + T(2)) + log(t) + sin(t) * cos(t) + pow(t, 3))[4];
  const hion::TManoPlanner<Model, T> planner(&model, params, T(2.5));
  hion::ControllerOptions<T, System::kStates, System::kControls> options(T(1e-3));
  options.u_max.fill(T(0.1));
  hion::RecedingController<hion::TManoPlanner<Model, T>, System> controller(planner, System{},
                                                                           options);
  controller.SetReference({T(0)}, T(0));
  controller.Observe({T(1), T(0)}, T(0));
  std::array<T, 1> u;
  if (controller.Command(T(3), &u) & hion::kStatusBeyondHorizon) sum += u[0];
  // The tick clock of firmware, and double seconds for a float planner (a moving epoch).
  hion::RecedingController<hion::TManoPlanner<Model, T>, System, hion::TickClock<1000>> ticked(
      planner, System{}, options);
  ticked.SetReference({T(0)}, 4294967290u);
  ticked.Observe({T(1), T(0)}, 4294967290u);
  if (ticked.Command(7u, &u) == hion::kStatusOk) sum += u[0];  // across the counter's wrap
  hion::RecedingController<hion::TManoPlanner<Model, T>, System, hion::SecondsClock<double>> timed(
      planner, System{}, options);
  timed.SetReference({T(0)}, 1e6);
  timed.Observe({T(1), T(0)}, 1e6);
  if (timed.Command(1e6 + 0.25, &u) == hion::kStatusOk) sum += u[0];
  return sum;
}

// The rate-limited wrapper's functions (its Taylor-of-degree-1 derivatives) on T.
template <class T>
T ExerciseRateLimited() {
  const hion::RateLimited<hion::VanDerPol> s;
  const auto x = s.ObservedState(T(0), hion::StateVector<T, 2>{T(1), T(0)}, hion::ControlVector<T, 1>{T(0.5)});
  const auto f = s.Dynamics(T(0), x, hion::ControlVector<T, 1>{T(1)});
  const hion::DerivativeVector<T, 1, 3> xbar{x[0], x[1], x[2], f[2]};
  return f[2] + s.Control(T(0), xbar)[0] + s.Command(T(0), x)[0];
}

}  // namespace

float ExerciseFloat(const float* params) {
  return Exercise<hion::VanDerPol>(params) + Exercise<hion::DoubleIntegrator>(params) +
         Exercise<hion::DampedPendulum>(params) + ExerciseRateLimited<float>();
}
double ExerciseDouble(const double* params) {
  return Exercise<hion::VanDerPol>(params) + Exercise<hion::DoubleIntegrator>(params) +
         Exercise<hion::DampedPendulum>(params) + ExerciseRateLimited<double>();
}
