// Shared helpers for Hion's tests: random models and inputs from the paper's distributions.
#ifndef HION_TESTS_TEST_SUPPORT_H_
#define HION_TESTS_TEST_SUPPORT_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "hion/initialization.h"
#include "hion/random.h"

namespace hion::testing {

/// The tests' random stream: hion::RandomStream (hion/random.h) with its NormalAwayFromZero()
/// variant of Box–Muller, the numbers the tests' inputs and tolerances were chosen with.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : stream_(seed) {}
  double Uniform(double lo, double hi) { return stream_.Uniform(lo, hi); }
  double Normal() { return stream_.NormalAwayFromZero(); }

 private:
  RandomStream stream_;
};

/// Random weights for both generators of a T-mano model.
template <class Model>
std::vector<double> RandomParams(const Model& model, std::uint64_t seed) {
  std::vector<double> p(static_cast<std::size_t>(model.num_params()));
  InitializeModelUniform(model, seed, p.data());
  return p;
}

/// |a - b| relative to the larger magnitude, with an absolute floor for values near zero.
inline double RelativeError(double a, double b, double floor = 1e-300) {
  return std::abs(a - b) / std::max({std::abs(a), std::abs(b), floor});
}

}  // namespace hion::testing

#endif  // HION_TESTS_TEST_SUPPORT_H_
