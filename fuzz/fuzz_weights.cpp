// Fuzz target: the weights-file reader (hion-weights; trainer/include/hion/train/json_io.h),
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

train::WeightsFile Sentinel() {
  train::WeightsFile w;
  w.problem.system = "(sentinel)";
  w.state_params = {1.0, -2.0};
  w.provenance.parent = "(sentinel)";
  return w;
}

}  // namespace

extern "C" int HION_FUZZ_ENTRY(const std::uint8_t* data, std::size_t size) {
  Json document;
  if (!fuzz::CheckJsonText(fuzz::Text(data, size), &document)) return 0;

  const train::WeightsFile sentinel = Sentinel();
  train::WeightsFile weights = sentinel;
  std::string error;
  if (!train::ParseWeightsFile(document, &weights, &error)) {
    HION_FUZZ_CHECK(!error.empty(), "rejected without a message");
    HION_FUZZ_CHECK(error.find(": ") != std::string::npos, "message names no field: " + error);
    HION_FUZZ_CHECK(fuzz::Same(weights, sentinel), "a rejected file changed the output");
    return 0;
  }
  fuzz::CheckWeightsFile(weights);

  // The provenance config is a config: the config reader agrees.
  train::TrainingConfig config;
  HION_FUZZ_CHECK(train::ParseTrainingConfig(document.at("provenance").at("config"), &config,
                                             &error),
                  "provenance.config is rejected as a config: " + error);
  HION_FUZZ_CHECK(fuzz::Same(config, weights.provenance.config),
                  "the two readers read provenance.config differently");

  const Json written = train::WeightsFileToJson(weights);
  const std::string lost = fuzz::Uncovered(written, document, "", fuzz::WriterOmits);
  HION_FUZZ_CHECK(lost.empty(), "the writer does not say what the file said: " + lost);
  std::string text;
  HION_FUZZ_CHECK(train::FormatJson(written, &text, &error), "cannot format: " + error);
  Json reread;
  HION_FUZZ_CHECK(train::ParseJsonText(text, &reread, &error), "written text: " + error);
  train::WeightsFile back;
  HION_FUZZ_CHECK(train::ParseWeightsFile(reread, &back, &error),
                  "the written file is rejected: " + error + "\n" + text);
  HION_FUZZ_CHECK(fuzz::Same(weights, back), "write -> read changes the weights:\n" + text);
  std::string again;
  HION_FUZZ_CHECK(train::FormatJson(train::WeightsFileToJson(back), &again, &error), error);
  HION_FUZZ_CHECK(again == text, "write -> read -> write changes the bytes");
  return 0;
}
