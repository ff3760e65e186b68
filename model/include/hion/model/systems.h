// Hion model — the systems a config or weights file may name, and dispatch on that name.
//
// Adding a system to the runtime (one header in runtime/include/hion/systems/) and listing it
// in KnownSystems here is all the trainer, the file readers and the tools need; a project's own
// system needs no change here (HION_EXTRA_SYSTEMS below).
#ifndef HION_MODEL_SYSTEMS_H_
#define HION_MODEL_SYSTEMS_H_

#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "hion/systems/damped_pendulum.h"
#include "hion/systems/double_integrator.h"
#include "hion/systems/rate_limited.h"
#include "hion/systems/van_der_pol.h"

// A project's own systems (hion_add_system() in cmake/HionSystem.cmake, docs/own-plant.md):
// the header named by HION_EXTRA_SYSTEMS_HEADER includes the project's system headers and
// defines HION_EXTRA_SYSTEMS as their types, each after a comma (", ::Duffing"). The libraries
// and tools built with it know those systems besides the shipped ones.
#ifdef HION_EXTRA_SYSTEMS_HEADER
#include HION_EXTRA_SYSTEMS_HEADER
#endif
#ifndef HION_EXTRA_SYSTEMS
#define HION_EXTRA_SYSTEMS
#endif

namespace hion::model {

/// A list of system types.
template <class... Systems>
struct SystemList {
  static constexpr int kSize = sizeof...(Systems);
};

/// The systems this build knows: the shipped ones, then the project's own (HION_EXTRA_SYSTEMS).
using KnownSystems =
    SystemList<DoubleIntegrator, VanDerPol, DampedPendulum, RateLimited<VanDerPol> HION_EXTRA_SYSTEMS>;

namespace internal {
constexpr bool SameName(const char* a, const char* b) {
  while (*a != '\0' && *a == *b) ++a, ++b;
  return *a == *b;
}
template <class... Systems>
constexpr bool NamesAreUnique(SystemList<Systems...>) {
  const char* names[] = {Systems::kName...};
  for (std::size_t i = 0; i < sizeof...(Systems); ++i)
    for (std::size_t j = i + 1; j < sizeof...(Systems); ++j)
      if (SameName(names[i], names[j])) return false;
  return true;
}
template <class... Systems, class Visitor>
void VisitEach(SystemList<Systems...>, Visitor&& visit) {
  (visit(Systems{}), ...);
}
}  // namespace internal

static_assert(internal::NamesAreUnique(KnownSystems{}),
              "two systems have the same kName: a file could not say which it means");

/// Calls visit(System{}) for every known system type.
template <class Visitor>
void ForEachSystem(Visitor&& visit) {
  internal::VisitEach(KnownSystems{}, visit);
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
