// Hion model — the systems a config or weights file may name, and dispatch on that name.
//
// Adding a system to the runtime (one header in runtime/include/hion/systems/) and listing it
// here is all the trainer, the file readers and the tools need.
#ifndef HION_MODEL_SYSTEMS_H_
#define HION_MODEL_SYSTEMS_H_

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "hion/systems/damped_pendulum.h"
#include "hion/systems/double_integrator.h"
#include "hion/systems/van_der_pol.h"

namespace hion::model {

/// Calls visit(System{}) for every known system type.
template <class Visitor>
void ForEachSystem(Visitor&& visit) {
  visit(DoubleIntegrator{});
  visit(VanDerPol{});
  visit(DampedPendulum{});
}

/// Calls visit(system) with a default-constructed system of the named type; false if unknown.
template <class Visitor>
bool DispatchSystem(const std::string& name, Visitor&& visit) {
  bool found = false;
  ForEachSystem([&](auto system) {
    if (!found && name == decltype(system)::kName) {
      found = true;
      visit(system);
    }
  });
  return found;
}

/// Names of all known systems, for error messages.
inline std::vector<std::string> SystemNames() {
  std::vector<std::string> names;
  ForEachSystem([&](auto system) { names.emplace_back(decltype(system)::kName); });
  return names;
}

/// The named constants of a system with their default values.
template <class System>
std::map<std::string, double> DefaultConstants(System system) {
  std::map<std::string, double> out;
  system.VisitConstants([&](const char* name, double& value) { out[name] = value; });
  return out;
}

/// Sets a system's constants from a name -> value map (names must be known: see json_io).
template <class System>
void ApplyConstants(const std::map<std::string, double>& constants, System* system) {
  system->VisitConstants([&](const char* name, double& value) {
    const auto it = constants.find(name);
    if (it != constants.end()) value = it->second;
  });
}

}  // namespace hion::model

#endif  // HION_MODEL_SYSTEMS_H_
