// Shared helpers for Hion's tests: random models and inputs from the paper's distributions.
#ifndef HION_TESTS_TEST_SUPPORT_H_
#define HION_TESTS_TEST_SUPPORT_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "hion/initialization.h"

namespace hion::testing {

/// Uniform and normal draws from raw mt19937_64 output, so tests see the same numbers everywhere.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  double Uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(engine_() >> 11) * 0x1.0p-53;
  }
  double Normal() {  // Box-Muller
    const double u1 = Uniform(0x1.0p-53, 1.0), u2 = Uniform(0.0, 1.0);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::mt19937_64 engine_;
};

/// Random weights for both generators of a T-mano model.
template <class Model>
std::vector<double> RandomParams(const Model& model, std::uint64_t seed) {
  std::vector<double> p(static_cast<std::size_t>(model.num_params()));
  InitializeUniform(model.state_generator(), seed, p.data());
  InitializeUniform(model.costate_generator(), seed + 1000, p.data() + model.costate_offset());
  return p;
}

/// |a - b| relative to the larger magnitude, with an absolute floor for values near zero.
inline double RelativeError(double a, double b, double floor = 1e-300) {
  return std::abs(a - b) / std::max({std::abs(a), std::abs(b), floor});
}

}  // namespace hion::testing

#endif  // HION_TESTS_TEST_SUPPORT_H_
