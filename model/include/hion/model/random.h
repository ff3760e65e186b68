// Hion model — the seeded random stream of the tools (hion/random.h), drawing from the
// distributions of a problem's sampling block.
#ifndef HION_MODEL_RANDOM_H_
#define HION_MODEL_RANDOM_H_

#include <cstdint>

#include "hion/model/spec.h"
#include "hion/random.h"

namespace hion::model {

/// The runtime's seeded stream (hion/random.h) that also draws from a Distribution.
class Sampler : public RandomStream {
 public:
  explicit Sampler(std::uint64_t seed) : RandomStream(seed) {}

  double Draw(const Distribution& d) {
    return d.kind == Distribution::Kind::kUniform ? Uniform(d.a, d.b) : d.a + d.b * Normal();
  }
};

using hion::SplitMix64;

}  // namespace hion::model

#endif  // HION_MODEL_RANDOM_H_
