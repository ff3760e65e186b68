// Hion model — a system's T-mano model and cost, built from the plain specs of a file.
//
// Host-side: the networks have run-time widths (Eigen::Dynamic).
#ifndef HION_MODEL_SETUP_H_
#define HION_MODEL_SETUP_H_

#include <algorithm>
#include <array>
#include <optional>
#include <string>

#include "hion/control_box.h"
#include "hion/cost.h"
#include "hion/tmano.h"
#include "hion/model/spec.h"
#include "hion/model/systems.h"

namespace hion::model {

/// The QuadraticCost of a cost spec with one referenced state, whose sizes fit `system`; its
/// control terms measured from `system`'s equilibrium input where the spec asks for that.
/// False, with a message, if the system has more constants than EquilibriumInput keeps.
template <class System>
bool BuildCost(const CostSpec& spec, const System& system,
               QuadraticCost<System::kStates, System::kControls, 1>* cost, std::string* error) {
  cost->referenced[0] = spec.referenced.at(0);
  for (int i = 0; i < System::kStates; ++i) cost->state_weight[i] = spec.state_weight.at(i);
  cost->error_weight[0] = spec.error_weight.at(0);
  for (int c = 0; c < System::kControls; ++c) cost->control_weight[c] = spec.control_weight.at(c);
  cost->control_origin = {};
  if (spec.control_origin == CostSpec::ControlOrigin::kEquilibrium &&
      !cost->control_origin.Set(system, cost->referenced)) {
    *error = std::string("cost.control_origin: system '") + System::kName + "' has more than " +
             std::to_string(decltype(cost->control_origin)::kMaxConstants) +
             " constants, the most an equilibrium input keeps";
    return false;
  }
  return true;
}

/// A system's model and cost built from the plain specs.
template <class System>
struct Setup {
  static constexpr int N = System::kStates, M = System::kControls, P = System::kPrimitives;
  using Model = TMano<System, 1, Eigen::Dynamic>;
  using Cost = QuadraticCost<N, M, 1>;
  std::optional<Model> model;
  Cost cost;
  ControlBox<M> box;  ///< unbounded unless the problem has control_bounds

  bool Build(const ProblemSpec& problem, const NetworkSpec& state_net,
             const NetworkSpec& costate_net, std::string* error) {
    if (problem.cost.referenced.size() != 1 || problem.cost.state_weight.size() != N ||
        problem.cost.error_weight.size() != 1 || problem.cost.control_weight.size() != M ||
        problem.invariant.size() != P || problem.sampling.observed.size() != N ||
        problem.sampling.reference_noise.size() != 1 ||
        (problem.HasControlBounds() && (problem.control_min.size() != M ||
                                        problem.control_max.size() != M))) {
      *error = "problem: sizes do not match system '" + problem.system + "'";
      return false;
    }
    System system;
    ApplyConstants(problem.constants, &system);
    if (!BuildCost(problem.cost, system, &cost, error)) return false;
    if (problem.HasControlBounds()) {
      std::copy(problem.control_min.begin(), problem.control_min.end(), box.min.begin());
      std::copy(problem.control_max.begin(), problem.control_max.end(), box.max.begin());
    }
    std::array<bool, P> invariant;
    for (int i = 0; i < P; ++i) invariant[i] = problem.invariant[i];
    model.emplace(system, ReferencedStates<1>{cost.referenced[0]},
                  typename Model::StateGenerator(state_net.width, state_net.depth, state_net.blocks),
                  typename Model::CostateGenerator(costate_net.width, costate_net.depth,
                                                   costate_net.blocks),
                  invariant);
    return true;
  }
};

/// Calls f(setup) with the problem's system; false with a message if the system is unknown or
/// the specs do not fit it.
template <class F>
bool WithSetup(const ProblemSpec& problem, const NetworkSpec& state_net,
               const NetworkSpec& costate_net, std::string* error, F&& f) {
  bool ok = false;
  const bool known = DispatchSystem(problem.system, [&](auto system) {
    Setup<decltype(system)> setup;
    if (setup.Build(problem, state_net, costate_net, error)) ok = f(setup);
  });
  if (!known) *error = "problem.system: unknown system '" + problem.system + "'";
  return known && ok;
}

}  // namespace hion::model

#endif  // HION_MODEL_SETUP_H_
