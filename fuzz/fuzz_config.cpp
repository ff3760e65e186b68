// Fuzz target: the training-config reader (hion-config; trainer/include/hion/train/json_io.h),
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

train::TrainingConfig Sentinel() {
  train::TrainingConfig c;
  c.problem.system = "(sentinel)";
  c.seed = 0x5eed;
  c.schedule.assign(3, train::StageSpec{});
  return c;
}

}  // namespace

extern "C" int HION_FUZZ_ENTRY(const std::uint8_t* data, std::size_t size) {
  Json document;
  if (!fuzz::CheckJsonText(fuzz::Text(data, size), &document)) return 0;

  const train::TrainingConfig sentinel = Sentinel();
  train::TrainingConfig config = sentinel;
  std::string error;
  if (!train::ParseTrainingConfig(document, &config, &error)) {
    HION_FUZZ_CHECK(!error.empty(), "rejected without a message");
    HION_FUZZ_CHECK(error.find(": ") != std::string::npos, "message names no field: " + error);
    HION_FUZZ_CHECK(fuzz::Same(config, sentinel), "a rejected config changed the output");
    return 0;
  }
  fuzz::CheckConfig(config);

  const Json written = train::TrainingConfigToJson(config);
  const std::string lost = fuzz::Uncovered(written, document, "", fuzz::WriterOmits);
  HION_FUZZ_CHECK(lost.empty(), "the writer does not say what the file said: " + lost);
  std::string text;
  HION_FUZZ_CHECK(train::FormatJson(written, &text, &error), "cannot format: " + error);
  Json reread;
  HION_FUZZ_CHECK(train::ParseJsonText(text, &reread, &error), "written text: " + error);
  train::TrainingConfig back;
  HION_FUZZ_CHECK(train::ParseTrainingConfig(reread, &back, &error),
                  "the written config is rejected: " + error + "\n" + text);
  HION_FUZZ_CHECK(fuzz::Same(config, back), "write -> read changes the config:\n" + text);
  std::string again;
  HION_FUZZ_CHECK(train::FormatJson(train::TrainingConfigToJson(back), &again, &error), error);
  HION_FUZZ_CHECK(again == text, "write -> read -> write changes the bytes");
  return 0;
}
