// Hion bench — the shipped comparison controller (weights/vdp-compare.json) as the template
// model, its inputs drawn from the training distribution, and the evaluation variants the
// benchmarks and hion-flop-count share.
//
// Host only (reads the weights with the trainer's validating reader).
#ifndef HION_BENCH_VDP_COMPARE_H_
#define HION_BENCH_VDP_COMPARE_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hion/systems/van_der_pol.h"
#include "hion/tmano.h"
#include "hion/train/collocation.h"
#include "hion/model/formats.h"
#include "hion/model/shipped_files.h"
#include "hion/model/spec.h"
#include "hion/model/systems.h"

namespace hion::bench {

/// vdp-compare's architecture as the firmware's template model: fixed width 20 (no heap).
using VdpModel = TMano<VanDerPol, 1, 20>;
using VdpInput = train::CollocationPoint<2, 1>;

/// The weights file, the model and its flat parameters in every scalar type the benches use.
struct VdpCompare {
  model::WeightsFile file;
  VdpModel model{VanDerPol{}, {0}, VdpModel::StateGenerator(), VdpModel::CostateGenerator()};
  std::vector<double> params;

  /// Reads `path` (default: the shipped file); false with a message if it does not fit VdpModel.
  bool Load(const std::string& path, std::string* error) {
    if (!model::LoadWeightsFile(path, &file, error)) return false;
    const auto& s = file.state_network;
    const auto& c = file.costate_network;
    if (file.problem.system != VanDerPol::kName || s.width != 20 || c.width != 20 ||
        file.problem.cost.referenced.size() != 1) {
      *error = path + ": expected a van_der_pol model with one reference and width 20";
      return false;
    }
    VanDerPol system;
    model::ApplyConstants(file.problem.constants, &system);
    std::array<bool, 1> invariant{{file.problem.invariant[0]}};
    model = VdpModel(system, {file.problem.cost.referenced[0]},
                     VdpModel::StateGenerator(s.depth, s.blocks),
                     VdpModel::CostateGenerator(c.depth, c.blocks), invariant);
    params = model::FlatParams(file);
    if (static_cast<int>(params.size()) != model.num_params()) {
      *error = path + ": parameter count does not match the model";
      return false;
    }
    return true;
  }

  /// The parameters converted to T.
  template <class T>
  std::vector<T> Params() const {
    return std::vector<T>(params.begin(), params.end());
  }

  /// `count` inputs (t̂, x_o, x_r) from the training distribution (t̂ uniform on [0, t_f]).
  std::vector<VdpInput> Inputs(int count, std::uint64_t seed = 7) const {
    return train::DrawCollocationPoints<2, 1>(file.problem, count, seed);
  }
};

/// weights/vdp-compare.json of the source tree the running executable was built from (recorded
/// relative to it: hion_record_locations() in bench/CMakeLists.txt), or "" when there is none
/// or another user controls it: no path is built into the bench tools.
inline std::string DefaultVdpCompareWeights() {
  std::string why;
  return model::FindShippedFile(model::RecordedLocationsOfThisExecutable(),
                                "weights/vdp-compare.json", "", &why);
}

}  // namespace hion::bench

#endif  // HION_BENCH_VDP_COMPARE_H_
