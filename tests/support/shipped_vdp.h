// weights/vdp-compare.json as a host loads it — the template model, its parameters in double and
// float — for the tests and the fuzz target that drive RecedingController with the shipped
// controller. Each caller reports a failed load its own way.
#ifndef HION_TESTS_SHIPPED_VDP_H_
#define HION_TESTS_SHIPPED_VDP_H_

#include <string>
#include <vector>

#include "hion/model/formats.h"
#include "hion/model/setup.h"
#include "hion/systems/van_der_pol.h"

namespace hion::testing {

struct ShippedVdp {
  using Setup = model::Setup<VanDerPol>;
  model::WeightsFile weights;
  Setup setup;
  std::vector<double> params;
  std::vector<float> params_float;

  /// False with a message when the file does not load or does not build a model.
  bool Load(const std::string& path, std::string* error) {
    if (!model::LoadWeightsFile(path, &weights, error) ||
        !setup.Build(weights.problem, weights.state_network, weights.costate_network, error))
      return false;
    params = model::FlatParams(weights);
    params_float.assign(params.begin(), params.end());
    return true;
  }
};

}  // namespace hion::testing

#endif  // HION_TESTS_SHIPPED_VDP_H_
