// Two systems that exist only for the code generator's tests. Between them they use every
// series rule the generator can emit for F_u (exp, log, sigmoid, silu, tanh, sin, cos, sin and
// cos of one argument, integer powers, quotients of and by constants, time dependence), an
// ODE of order 3 (the Taylor operator's 1/n! matters for n >= 2), two primitives with one of
// them invariant, two controls and two references. The oracle is the runtime's TMano on these
// same headers: a system stays one header for the generator too.
#ifndef HION_TESTS_CODEGEN_EXOTIC_SYSTEMS_H_
#define HION_TESTS_CODEGEN_EXOTIC_SYSTEMS_H_

#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "hion/initialization.h"
#include "hion/system.h"
#include "hion/tmano.h"
#include "hion/model/spec.h"

namespace hion::codegen_test {

/// Third order, time-varying: F_u(t, q, q', q'', q''') below, an arbitrary but smooth mix.
struct JerkTestSystem {
  static constexpr const char* kName = "jerk_test";
  static constexpr int kPrimitives = 1;
  static constexpr int kOrder = 3;
  static constexpr int kStates = 3;
  static constexpr int kControls = 1;
  static constexpr std::array<bool, kPrimitives> kInvariant{{false}};

  double gain = 0.7;
  double scale = 1.9;

  template <class T>
  StateVector<T, kStates> Dynamics(const T& t, const StateVector<T, kStates>& x,
                                   const ControlVector<T, kControls>& u) const {
    // Not used by T-mano; q''' = u - (F_u with q''' = 0) / gain.
    DerivativeVector<T, 1, 3> xbar{x[0], x[1], x[2], Constant<T>(0)};
    return {x[1], x[2], (u[0] - Control(t, xbar)[0]) / Constant<T>(gain)};
  }

  template <class T>
  ControlVector<T, kControls> Control(const T& t, const DerivativeVector<T, 1, 3>& x) const {
    using std::cos;
    using std::exp;
    using std::log;
    using std::pow;
    using std::sin;
    using std::tanh;
    const T one = Constant<T>(1);
    const T& q = x[0];
    const T& v = x[1];
    const T& a = x[2];
    const T& jerk = x[3];
    T u = Constant<T>(gain) * jerk + tanh(a) - sigmoid(v) * cos(t);
    u += log(one + q * q) + exp(-v / Constant<T>(scale));
    u += pow(q, 3) / (Constant<T>(2) + sin(q) * sin(q));
    u += Constant<T>(3) / (Constant<T>(2) + v * v) - (one - q) * cos(v) * sin(v);
    u -= silu(a) * Constant<T>(0.25);
    return {u};
  }

  template <class Visitor>
  void VisitConstants(Visitor&& visit) {
    visit("gain", gain);
    visit("scale", scale);
  }
};

/// Two coupled second-order primitives with two controls; the dynamics do not depend on q_1
/// itself, so it is invariant.
struct PlanarTestSystem {
  static constexpr const char* kName = "planar_test";
  static constexpr int kPrimitives = 2;
  static constexpr int kOrder = 2;
  static constexpr int kStates = 4;
  static constexpr int kControls = 2;
  static constexpr std::array<bool, kPrimitives> kInvariant{{false, true}};

  double stiffness = 2.5;

  template <class T>
  StateVector<T, kStates> Dynamics(const T& /*t*/, const StateVector<T, kStates>& x,
                                   const ControlVector<T, kControls>& u) const {
    using std::cos;
    using std::sin;
    return {x[2], x[3], u[0] - Constant<T>(stiffness) * sin(x[0]) - x[2] * x[3],
            u[1] - x[0] * x[3] + cos(x[0])};
  }

  template <class T>
  ControlVector<T, kControls> Control(const T& /*t*/, const DerivativeVector<T, 2, 2>& x) const {
    using std::cos;
    using std::sin;
    // x = (q0, q1, q0', q1', q0'', q1'')
    return {x[4] + Constant<T>(stiffness) * sin(x[0]) + x[2] * x[3],
            x[5] + x[0] * x[3] - cos(x[0])};
  }

  template <class Visitor>
  void VisitConstants(Visitor&& visit) {
    visit("stiffness", stiffness);
  }
};

/// The in-memory weights file of a test system (random weights, fixed seed).
template <class System, int R>
model::WeightsFile ExoticWeights(const std::array<int, R>& referenced) {
  constexpr int N = System::kStates, M = System::kControls, P = System::kPrimitives;
  model::WeightsFile w;
  w.problem.system = System::kName;
  System system;
  system.VisitConstants([&](const char* name, double& value) { w.problem.constants[name] = value; });
  for (int j = 0; j < R; ++j) w.problem.cost.referenced.push_back(referenced[j]);
  w.problem.cost.state_weight.assign(N, 0.0);
  w.problem.cost.error_weight.assign(R, 1.0);
  w.problem.cost.control_weight.assign(M, 0.1);
  w.problem.horizon = 1.5;
  for (int i = 0; i < P; ++i) w.problem.invariant.push_back(System::kInvariant[i]);
  for (int i = 0; i < N; ++i) {
    model::Distribution d;
    if (i < P) {
      d.kind = model::Distribution::Kind::kUniform;
      d.a = -5;
      d.b = 5;
    } else {
      d.kind = model::Distribution::Kind::kNormal;
      d.a = 0;
      d.b = 1;
    }
    w.problem.sampling.observed.push_back(d);
  }
  w.problem.sampling.reference_noise.assign(R, model::Distribution{model::Distribution::Kind::kNormal, 0, 1});
  w.state_network = {9, 2, 1};
  w.costate_network = {6, 1, 2};
  using Model = TMano<System, R, Eigen::Dynamic>;
  const typename Model::StateGenerator state(w.state_network.width, w.state_network.depth,
                                             w.state_network.blocks);
  const typename Model::CostateGenerator costate(w.costate_network.width, w.costate_network.depth,
                                                 w.costate_network.blocks);
  w.state_params.resize(static_cast<std::size_t>(state.num_params()));
  w.costate_params.resize(static_cast<std::size_t>(costate.num_params()));
  InitializeUniform(state, 7001, w.state_params.data());
  InitializeUniform(costate, 7002, w.costate_params.data());
  w.provenance.config.problem = w.problem;
  w.provenance.config.state_network = w.state_network;
  w.provenance.config.costate_network = w.costate_network;
  return w;
}

inline model::WeightsFile JerkWeights() { return ExoticWeights<JerkTestSystem, 1>({0}); }
/// References: q_1 (invariant, so the reference is shifted too) and q_0'.
inline model::WeightsFile PlanarWeights() { return ExoticWeights<PlanarTestSystem, 2>({1, 2}); }

}  // namespace hion::codegen_test

#endif  // HION_TESTS_CODEGEN_EXOTIC_SYSTEMS_H_
