// Fuzz target: the training-config reader (hion-config; model/include/hion/model/formats.h),
// from text as LoadTrainingConfig() reads it: ParseJsonText, then ParseTrainingConfig.
//
// Invariants besides "no crash, no sanitizer report" (fuzz_common.h): the JSON layer round-trips
// any document; a rejected config has a message and leaves the output as it was; an accepted one
// satisfies docs/formats.md (sizes, ranges, the invariant mask's rule), keeps every field the
// text gave, and write -> format -> parse -> read gives the same config bit for bit.
#include <string>

#include "fuzz_common.h"

namespace {

using namespace hion;
using hion::fuzz::Json;

model::TrainingConfig Sentinel() {
  model::TrainingConfig c;
  c.problem.system = "(sentinel)";
  c.seed = 0x5eed;
  c.schedule.assign(3, model::StageSpec{});
  return c;
}

}  // namespace

extern "C" int HION_FUZZ_ENTRY(const std::uint8_t* data, std::size_t size) {
  Json document;
  if (!fuzz::CheckJsonText(fuzz::Text(data, size), &document)) return 0;

  model::TrainingConfig config;
  std::string error;
  if (!fuzz::ReadOrCheckRejection(document, model::ParseTrainingConfig, Sentinel(), &config, &error))
    return 0;
  fuzz::CheckConfig(config);
  fuzz::CheckWriteReadWrite(document, config, model::ParseTrainingConfig,
                            model::TrainingConfigToJson);
  return 0;
}
