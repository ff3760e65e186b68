// Hion — the finiteness guard of the runtime, the baselines and the trainer.
//
// Header-only, no heap, no exceptions, no RTTI.
#ifndef HION_FINITE_H_
#define HION_FINITE_H_

#include <cmath>

namespace hion {

/// True when every element of `values` (std::array, std::vector, a C array; float, double, or a
/// type with an isfinite found by argument-dependent lookup, such as ceres::Jet) is finite.
template <class Range>
bool AllFinite(const Range& values) {
  using std::isfinite;
  for (const auto& v : values)
    if (!isfinite(v)) return false;
  return true;
}

}  // namespace hion

#endif  // HION_FINITE_H_
