// Fuzz target: the weights-file reader (hion-weights; model/include/hion/model/formats.h),
// from text as LoadWeightsFile() reads it: ParseJsonText, then ParseWeightsFile.
//
// Invariants besides "no crash, no sanitizer report" (fuzz_common.h): the JSON layer round-trips
// any document; a rejected file has a message and leaves the output as it was; an accepted one
// has exactly the runtime's parameter counts, finite parameters, a provenance config that is
// itself a valid config (ParseTrainingConfig agrees with ParseWeightsFile) and the same
// architectures, keeps every field the text gave, and write -> format -> parse -> read gives the
// same file bit for bit.
#include <string>

#include "fuzz_common.h"

namespace {

using namespace hion;
using hion::fuzz::Json;

model::WeightsFile Sentinel() {
  model::WeightsFile w;
  w.problem.system = "(sentinel)";
  w.state_params = {1.0, -2.0};
  w.provenance.parent = "(sentinel)";
  return w;
}

}  // namespace

extern "C" int HION_FUZZ_ENTRY(const std::uint8_t* data, std::size_t size) {
  Json document;
  if (!fuzz::CheckJsonText(fuzz::Text(data, size), &document)) return 0;

  model::WeightsFile weights;
  std::string error;
  if (!fuzz::ReadOrCheckRejection(document, model::ParseWeightsFile, Sentinel(), &weights, &error))
    return 0;
  fuzz::CheckWeightsFile(weights);

  // The provenance config is a config: the config reader agrees.
  model::TrainingConfig config;
  HION_FUZZ_CHECK(model::ParseTrainingConfig(document.at("provenance").at("config"), &config,
                                             &error),
                  "provenance.config is rejected as a config: " + error);
  HION_FUZZ_CHECK(fuzz::Same(config, weights.provenance.config),
                  "the two readers read provenance.config differently");

  fuzz::CheckWriteReadWrite(document, weights, model::ParseWeightsFile, model::WeightsFileToJson);
  return 0;
}
