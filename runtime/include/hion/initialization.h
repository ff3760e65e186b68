// Hion — deterministic initial weights for the generator networks.
//
// Host-side helper (the trainer starts from it; tests and examples use it for random models).
#ifndef HION_INITIALIZATION_H_
#define HION_INITIALIZATION_H_

#include <cmath>
#include <cstdint>

#include "hion/random.h"

namespace hion {

/// Fills `params` (net.num_params() values) like PyTorch's nn.Linear default: every weight and
/// bias of a layer with fan-in `in` uniform in [-1/sqrt(in), 1/sqrt(in)].
///
/// Draws from hion::RandomStream (hion/random.h: std::mt19937_64's raw output, never a
/// std::*_distribution), so a seed gives the same weights on every platform and standard library.
template <class Net, class T>
void InitializeUniform(const Net& net, std::uint64_t seed, T* params) {
  RandomStream stream(seed);
  net.ForEachLayer([&](int out, int in) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(in));
    for (int i = 0; i < out * in + out; ++i) {
      // 53 random bits -> [0, 1) exactly representable, then to [-bound, bound).
      *params++ = static_cast<T>((2.0 * stream.Unit() - 1.0) * bound);
    }
  });
}

/// Fills a T-mano model's `params` (model.num_params() values): the state generator from `seed`,
/// the co-state generator from seed + 1000, each as InitializeUniform. Random models for tests
/// and checks; the trainer seeds its generators from the config instead.
template <class Model, class T>
void InitializeModelUniform(const Model& model, std::uint64_t seed, T* params) {
  InitializeUniform(model.state_generator(), seed, params);
  InitializeUniform(model.costate_generator(), seed + 1000, params + model.costate_offset());
}

}  // namespace hion

#endif  // HION_INITIALIZATION_H_
