// Hion checks — the checks every system gets, as a GoogleTest typed test suite.
//
// A system header (hion/system.h) is trusted by the trainer, the runtime and the generator
// alike; these tests hold it to what they assume, each against an independent oracle, on random
// points and random weights (no trained controller needed):
//
//   ControlDefinitionInvertsTheDynamics  F_u solves f for u: f(x, F_u(x̄)) gives back x̄'s top
//                                        derivatives, and f's lower rows are x's own derivatives.
//   DeclaredInvariancesHold              f does not change when an invariant primitive moves.
//   ConstantsAreNamedAndFinite           VisitConstants names each constant once, values finite.
//   ModelSatisfiesTheOdeWithItsControl   T-mano's predicted x_h, u_h satisfy the ODE, and x_h's
//                                        central difference in t̂ is f (the plant's own rate).
//   TimeDerivativesMatchFiniteDifferences  the Taylor series of x_h, u_h, λ_h (the system's
//                                        Dynamics/Control on Taylor scalars) against central
//                                        differences of the forward pass.
//   HamiltonianGradientsMatchFiniteDifferences  ∂H/∂x, ∂H/∂u (Jets) against differences of H.
//   FastJacobianMatchesJetOracle         the trainer's reverse-pass Jacobian of the PMP residuals
//                                        against Jets through the whole forward pass.
//
// Shipped systems run it from tests/checks/system_checks_test.cpp; a project's own system gets
// it as the `<name>-system-checks` target of hion_add_system() (docs/own-plant.md). To run it
// elsewhere:
//
//   #include "hion/checks/system_checks.h"
//   namespace hion::checks {  // GoogleTest names the suite unqualified
//   INSTANTIATE_TYPED_TEST_SUITE_P(Mine, SystemChecks, ::testing::Types<::Duffing>, SystemName);
//   }
//
// States are drawn from U(-2, 2), controls from U(-5, 5), with the system's default constants;
// specialise hion::checks::SystemCheckRanges<System> for a plant whose equations are only valid
// elsewhere (a pendulum's length must be positive, say).
#ifndef HION_CHECKS_SYSTEM_CHECKS_H_
#define HION_CHECKS_SYSTEM_CHECKS_H_

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "hion/cost.h"
#include "hion/initialization.h"
#include "hion/ocp/hamiltonian.h"
#include "hion/random.h"
#include "hion/system.h"
#include "hion/tmano.h"
#include "hion/train/collocation.h"
#include "hion/train/pmp_cost.h"

namespace hion::checks {

/// Where the checks draw their points: x_i ~ U(-state, state), u_j ~ U(-control, control).
template <class System>
struct SystemCheckRanges {
  static constexpr double kState = 2.0;
  static constexpr double kControl = 5.0;
  static constexpr double kHorizon = 2.0;
};

namespace internal {

inline double RelativeTo(double a, double b, double scale) {
  return std::abs(a - b) / std::max({std::abs(a), std::abs(b), scale});
}

template <class System>
struct Draws {
  static constexpr int N = System::kStates, M = System::kControls, P = System::kPrimitives,
                       K = System::kOrder;
  using Ranges = SystemCheckRanges<System>;
  explicit Draws(std::uint64_t seed) : stream(seed) {}
  StateVector<double, N> State() {
    StateVector<double, N> x;
    for (double& v : x) v = stream.Uniform(-Ranges::kState, Ranges::kState);
    return x;
  }
  ControlVector<double, M> Control() {
    ControlVector<double, M> u;
    for (double& v : u) v = stream.Uniform(-Ranges::kControl, Ranges::kControl);
    return u;
  }
  DerivativeVector<double, P, K> Derivatives() {
    DerivativeVector<double, P, K> xbar;
    for (double& v : xbar) v = stream.Uniform(-Ranges::kState, Ranges::kState);
    return xbar;
  }
  double Time() { return stream.Uniform(0.0, Ranges::kHorizon); }
  RandomStream stream;
};

/// A small T-mano model of the system (widths that keep the Jet oracle quick), R = 1 on x_0.
template <class System>
using CheckModel = TMano<System, 1, Eigen::Dynamic>;

template <class System>
CheckModel<System> MakeCheckModel() {
  using Model = CheckModel<System>;
  return Model(System{}, ReferencedStates<1>{0}, typename Model::StateGenerator(8, 2, 2),
               typename Model::CostateGenerator(6, 1, 1));
}

template <class Model>
std::vector<double> RandomWeights(const Model& model, std::uint64_t seed) {
  std::vector<double> p(static_cast<std::size_t>(model.num_params()));
  InitializeModelUniform(model, seed, p.data());
  return p;
}

/// A quadratic cost with every term switched on: each enters H and its gradients.
template <class System>
QuadraticCost<System::kStates, System::kControls, 1> CheckCost() {
  QuadraticCost<System::kStates, System::kControls, 1> cost;
  cost.referenced = {0};
  for (int i = 0; i < System::kStates; ++i) cost.state_weight[i] = 0.3 + 0.1 * i;
  cost.error_weight = {1.2};
  for (int j = 0; j < System::kControls; ++j) cost.control_weight[j] = 0.5;
  return cost;
}

}  // namespace internal

/// The typed suite; instantiate it with the system types to check (see the top of this file).
template <class System>
class SystemChecks : public ::testing::Test {};
TYPED_TEST_SUITE_P(SystemChecks);

TYPED_TEST_P(SystemChecks, ControlDefinitionInvertsTheDynamics) {
  using S = TypeParam;
  constexpr int N = S::kStates, P = S::kPrimitives, K = S::kOrder;
  static_assert(N == P * K, "kStates must be kPrimitives x kOrder");
  static_assert(S::kControls >= 1, "a system needs a control");
  const S system{};
  internal::Draws<S> draw(1);
  for (int trial = 0; trial < 200; ++trial) {
    const double t = draw.Time();
    const auto xbar = draw.Derivatives();
    StateVector<double, N> x;
    std::copy(xbar.begin(), xbar.begin() + N, x.begin());
    const auto u = system.Control(t, xbar);
    const auto f = system.Dynamics(t, x, u);
    for (int i = 0; i < N; ++i) {
      ASSERT_TRUE(std::isfinite(f[i])) << "f[" << i << "] at a finite point";
      double scale = 1.0;
      for (double v : xbar) scale = std::max(scale, std::abs(v));
      for (double v : u) scale = std::max(scale, std::abs(v));
      // f's row i is the derivative of x[i], which is x̄[i + P] (derivative-major layout).
      EXPECT_LT(internal::RelativeTo(f[i], xbar[i + P], scale), 1e-12)
          << "row " << i << " of f(x, F_u(x̄)) is not x̄[" << i + P << "]: the control definition "
          << "does not solve the dynamics for u, or the state is not derivative-major";
    }
  }
}

TYPED_TEST_P(SystemChecks, DeclaredInvariancesHold) {
  using S = TypeParam;
  const S system{};
  internal::Draws<S> draw(2);
  for (int i = 0; i < S::kPrimitives; ++i) {
    if (!S::kInvariant[i]) continue;
    for (int trial = 0; trial < 50; ++trial) {
      const double t = draw.Time();
      const auto x = draw.State();
      const auto u = draw.Control();
      auto shifted = x;
      shifted[i] += 3.7;  // q_i only: its derivatives stay
      const auto f = system.Dynamics(t, x, u), g = system.Dynamics(t, shifted, u);
      for (int r = 0; r < S::kStates; ++r)
        EXPECT_LT(internal::RelativeTo(f[r], g[r], 1.0), 1e-12)
            << "kInvariant[" << i << "] is true but f depends on q_" << i;
    }
  }
}

TYPED_TEST_P(SystemChecks, ConstantsAreNamedAndFinite) {
  using S = TypeParam;
  ASSERT_NE(S::kName, nullptr);
  EXPECT_GT(std::string(S::kName).size(), 0u) << "kName names the system in files";
  S system{};
  std::set<std::string> names;
  system.VisitConstants([&](const char* name, double& value) {
    ASSERT_NE(name, nullptr);
    EXPECT_TRUE(names.insert(name).second) << "constant '" << name << "' visited twice";
    EXPECT_TRUE(std::isfinite(value)) << "constant '" << name << "'";
  });
}

TYPED_TEST_P(SystemChecks, ModelSatisfiesTheOdeWithItsControl) {
  using S = TypeParam;
  constexpr int N = S::kStates, P = S::kPrimitives, K = S::kOrder;
  const S plant{};
  const auto model = internal::MakeCheckModel<S>();
  const auto w = internal::RandomWeights(model, 42);
  internal::Draws<S> draw(3);
  for (int trial = 0; trial < 30; ++trial) {
    const auto x_o = draw.State();
    const ReferenceVector<double, 1> x_r{x_o[0] + draw.stream.Normal()};
    for (int step = 0; step <= 10; ++step) {
      const double t = SystemCheckRanges<S>::kHorizon * step / 10;
      const auto p = model.template Evaluate<K>(w.data(), t, x_o, x_r);
      const auto x = p.State();
      const auto u = p.Control();
      const auto f = plant.Dynamics(t, x, u);
      double scale = 1.0;
      for (double v : x) scale = std::max(scale, std::abs(v));
      for (double v : u) scale = std::max(scale, std::abs(v));
      for (int i = 0; i < P; ++i)
        EXPECT_LT(internal::RelativeTo(p.primitive[i].derivative(K), f[(K - 1) * P + i], scale), 1e-10)
            << "q_" << i << "^(k) of the plan against f at t̂ = " << t;
      const double h = 1e-5;
      const auto ahead = model.template Evaluate<K>(w.data(), t + h, x_o, x_r).State();
      const auto behind = model.template Evaluate<K>(w.data(), t - h, x_o, x_r).State();
      for (int i = 0; i < N; ++i)
        EXPECT_LT(internal::RelativeTo((ahead[i] - behind[i]) / (2 * h), f[i], scale), 1e-6)
            << "x_h[" << i << "]'s rate against f at t̂ = " << t;
    }
  }
}

TYPED_TEST_P(SystemChecks, TimeDerivativesMatchFiniteDifferences) {
  using S = TypeParam;
  constexpr int K = S::kOrder + 3;  // u_h and λ_h to third order
  constexpr int KU = K - S::kOrder;
  const auto model = internal::MakeCheckModel<S>();
  const auto w = internal::RandomWeights(model, 43);
  internal::Draws<S> draw(4);
  const double h = 1e-5;
  for (int trial = 0; trial < 10; ++trial) {
    const auto x_o = draw.State();
    const ReferenceVector<double, 1> x_r{x_o[0] + draw.stream.Normal()};
    const double t = 0.1 + draw.Time();
    const auto at = model.template Evaluate<K>(w.data(), t, x_o, x_r);
    const auto plus = model.template Evaluate<K>(w.data(), t + h, x_o, x_r);
    const auto minus = model.template Evaluate<K>(w.data(), t - h, x_o, x_r);
    auto check = [&](const auto& a, const auto& ap, const auto& am, int order, const std::string& what) {
      const double fd = (ap.derivative(order - 1) - am.derivative(order - 1)) / (2 * h);
      EXPECT_LT(internal::RelativeTo(a.derivative(order), fd, 1.0), 1e-6)
          << what << " derivative " << order << " at t̂ = " << t << ": Taylor "
          << a.derivative(order) << ", central difference " << fd;
    };
    for (int i = 0; i < S::kPrimitives; ++i)
      for (int m = 1; m <= K; ++m)
        check(at.primitive[i], plus.primitive[i], minus.primitive[i], m, "q_" + std::to_string(i));
    for (int m = 1; m <= KU; ++m) {
      for (int j = 0; j < S::kControls; ++j)
        check(at.control[j], plus.control[j], minus.control[j], m, "u_" + std::to_string(j));
      for (int i = 0; i < S::kStates; ++i)
        check(at.costate[i], plus.costate[i], minus.costate[i], m, "λ_" + std::to_string(i));
    }
  }
}

TYPED_TEST_P(SystemChecks, HamiltonianGradientsMatchFiniteDifferences) {
  using S = TypeParam;
  constexpr int N = S::kStates, M = S::kControls;
  const S system{};
  const auto cost = internal::CheckCost<S>();
  internal::Draws<S> draw(5);
  for (int trial = 0; trial < 50; ++trial) {
    const double t = draw.Time();
    const auto x = draw.State();
    const auto u = draw.Control();
    const ReferenceVector<double, 1> x_r{x[0] + draw.stream.Normal()};
    StateVector<double, N> lambda;
    for (double& l : lambda) l = draw.stream.Normal();
    const auto g = ocp::HamiltonianGradients(system, cost, t, x, x_r, u, lambda);
    auto h_of = [&](const StateVector<double, N>& xx, const ControlVector<double, M>& uu) {
      return ocp::Hamiltonian(system, cost, t, xx, x_r, uu, lambda);
    };
    const double step = 1e-6;
    for (int i = 0; i < N; ++i) {
      auto xp = x, xm = x;
      xp[i] += step;
      xm[i] -= step;
      const double fd = (h_of(xp, u) - h_of(xm, u)) / (2 * step);
      EXPECT_LT(internal::RelativeTo(g.dx[i], fd, 1.0), 1e-6) << "dH/dx_" << i;
    }
    for (int j = 0; j < M; ++j) {
      auto up = u, um = u;
      up[j] += step;
      um[j] -= step;
      const double fd = (h_of(x, up) - h_of(x, um)) / (2 * step);
      EXPECT_LT(internal::RelativeTo(g.du[j], fd, 1.0), 1e-6) << "dH/du_" << j;
    }
  }
}

TYPED_TEST_P(SystemChecks, FastJacobianMatchesJetOracle) {
  using S = TypeParam;
  constexpr int N = S::kStates;
  using Model = internal::CheckModel<S>;
  const Model model = internal::MakeCheckModel<S>();
  const auto w = internal::RandomWeights(model, 21);
  const auto cost = internal::CheckCost<S>();
  model::ProblemSpec problem;
  problem.system = S::kName;
  problem.horizon = SystemCheckRanges<S>::kHorizon;
  problem.cost.referenced = {0};
  const double range = SystemCheckRanges<S>::kState;
  problem.sampling.observed.assign(N, {model::Distribution::Kind::kUniform, -range, range});
  problem.sampling.reference_noise = {{model::Distribution::Kind::kNormal, 0, 1}};
  const auto points = train::DrawCollocationPoints<N, 1>(problem, 6, 5);
  model::ResidualWeights weights;
  weights.stationarity = 0.5;
  const train::PmpScales scales = train::PmpScales::For<Model>(weights, 6);
  train::PmpCostFunction<Model, decltype(cost)> fast(&model, &cost, scales, problem.horizon, points);
  const int num_params = model.num_params();
  constexpr int R = train::PmpLayout<Model>::kResiduals;
  for (const auto& point : points) {
    std::unique_ptr<ceres::CostFunction> oracle(
        train::MakeJetCostFunction(&model, &cost, scales, problem.horizon, point));
    std::vector<double> r_fast(R), r_jet(R), j_fast(R * num_params), j_jet(R * num_params);
    const double* blocks[] = {w.data()};
    double* jacobian_jet[] = {j_jet.data()};
    ASSERT_TRUE(fast.EvaluatePoint(point, w.data(), r_fast.data(), j_fast.data()));
    ASSERT_TRUE(oracle->Evaluate(blocks, r_jet.data(), jacobian_jet));
    for (int s = 0; s < R; ++s) {
      EXPECT_LT(internal::RelativeTo(r_fast[s], r_jet[s], 1.0), 1e-12) << "residual " << s;
      double scale = 1e-300;  // relative to the largest entry of the residual's gradient
      for (int p = 0; p < num_params; ++p) scale = std::max(scale, std::abs(j_jet[s * num_params + p]));
      for (int p = 0; p < num_params; ++p)
        ASSERT_LT(std::abs(j_fast[s * num_params + p] - j_jet[s * num_params + p]) / scale, 1e-10)
            << "residual " << s << ", weight " << p << ": reverse pass "
            << j_fast[s * num_params + p] << ", Jets " << j_jet[s * num_params + p];
    }
  }
}

REGISTER_TYPED_TEST_SUITE_P(SystemChecks, ControlDefinitionInvertsTheDynamics,
                            DeclaredInvariancesHold, ConstantsAreNamedAndFinite,
                            ModelSatisfiesTheOdeWithItsControl,
                            TimeDerivativesMatchFiniteDifferences,
                            HamiltonianGradientsMatchFiniteDifferences,
                            FastJacobianMatchesJetOracle);

/// Names the instantiations by the systems' kName ("Shipped/SystemChecks/van_der_pol.…").
struct SystemName {
  template <class System>
  static std::string GetName(int) {
    return System::kName;
  }
};

/// ::testing::Types<...> of a model::SystemList (all the systems a build knows, say).
template <class List>
struct TypesOf;
template <template <class...> class List, class... Systems>
struct TypesOf<List<Systems...>> {
  using type = ::testing::Types<Systems...>;
};

}  // namespace hion::checks

#endif  // HION_CHECKS_SYSTEM_CHECKS_H_
