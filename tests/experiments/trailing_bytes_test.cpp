// Issue #14 class 8: every reader stops where the document stops, and refuses what follows it.
// nlohmann's lexer takes a NUL byte for the end of its input, so before ParseJsonText checked,
// "{valid document}\0garbage" was read as the valid document by every reader. Each reader is
// given a good file of its format (which it must accept: the control), then the same file
// with a NUL byte, a NUL and more text, or text after the document appended.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hion/baselines/pinc.h"
#include "hion/experiments/scenario.h"
#include "hion/model/formats.h"
#include "hion/model/json_text.h"
#include "hion/train/checkpoint.h"

namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string ParseError(const std::string& text) {
  nlohmann::json j;
  std::string error;
  return hion::model::ParseJsonText(text, &j, &error) ? "<accepted>" : error;
}

TEST(TrailingBytes, ParseJsonTextRefusesANulByteAfterTheDocument) {
  EXPECT_EQ(ParseError(std::string("{}")), "<accepted>");
  EXPECT_EQ(ParseError(std::string("{} \n\t")), "<accepted>");  // white space may follow
  EXPECT_EQ(ParseError(std::string("{}\0", 3)),
            "(top level): not valid JSON at byte 3: a NUL byte (JSON text holds none; in a "
            "string write \\u0000) after the document; nothing but white space may follow it");
  EXPECT_THAT(ParseError(std::string("{\"a\": 1}\n\0{\"b\": 2}", 19)),
              HasSubstr("not valid JSON at byte 10: a NUL byte"));
  EXPECT_THAT(ParseError(std::string("[1, 2]\0\0\0", 9)), HasSubstr("at byte 7: a NUL byte"));
  EXPECT_THAT(ParseError(std::string("{}{}")), HasSubstr("at byte 3: "));
  EXPECT_THAT(ParseError(std::string("{} x")), HasSubstr("expected end of input"));
}

TEST(TrailingBytes, ParseJsonTextRefusesANulByteInsideTheDocumentWithItsPath) {
  // A NUL cutting a document short is named as the NUL, at the field being read.
  EXPECT_EQ(ParseError(std::string("{\"a\": [1, \0 2]}", 15)),
            "a[1]: not valid JSON at byte 11: a NUL byte (JSON text holds none; in a string "
            "write \\u0000)");
  EXPECT_THAT(ParseError(std::string("{\"a\": \"x\0y\"}", 12)),
              HasSubstr("a: not valid JSON at byte 9: a NUL byte"));
  EXPECT_THAT(ParseError(std::string("\0{}", 3)), HasSubstr("(top level): not valid JSON at byte 1: a NUL"));
  // An error before the NUL is that error, not the NUL's.
  EXPECT_THAT(ParseError(std::string("{\"a\": x}\0", 9)), HasSubstr("a: not valid JSON at byte 7: "));
  EXPECT_THAT(ParseError(std::string("{\"a\": x}\0", 9)), ::testing::Not(HasSubstr("NUL")));
  // The escaped form is text, and fine.
  EXPECT_EQ(ParseError(std::string("{\"a\": \"\\u0000\"}")), "<accepted>");
}

// A reader: loads `path`, returns its message ("" on success).
using Reader = std::function<std::string(const std::string& path)>;

struct ReaderCase {
  const char* name;
  std::string good_file;
  Reader read;
};

template <class T, class Load>
Reader ReaderOf(Load load) {
  return [load](const std::string& path) {
    T out;
    std::string error;
    return load(path, &out, &error) ? std::string() : error;
  };
}

std::vector<ReaderCase> Readers() {
  const std::string in = HION_REJECTED_INPUTS;
  const std::string weights = HION_WEIGHTS_DIR;
  return {
      {"config", in + "/good.config.json", ReaderOf<hion::model::TrainingConfig>(hion::model::LoadTrainingConfig)},
      {"weights", in + "/good.weights.json", ReaderOf<hion::model::WeightsFile>(hion::model::LoadWeightsFile)},
      {"checkpoint", in + "/good.checkpoint.json", ReaderOf<hion::train::Checkpoint>(hion::train::LoadCheckpoint)},
      {"scenario", in + "/good.scenario.json", ReaderOf<hion::experiments::Scenario>(hion::experiments::LoadScenario)},
      {"pinc-config", in + "/good.pinc-config.json",
       ReaderOf<hion::baselines::PincTrainingConfig>(hion::baselines::LoadPincTrainingConfig)},
      {"pinc-weights", weights + "/pinc-vdp.json",
       ReaderOf<hion::baselines::PincWeightsFile>(hion::baselines::LoadPincWeightsFile)},
      {"pinc-model", weights + "/pinc-vdp.json", ReaderOf<hion::baselines::PincModel>(hion::baselines::LoadPincModel)},
  };
}

TEST(TrailingBytes, EveryReaderRefusesWhatFollowsItsDocument) {
  const fs::path dir = fs::path(HION_TEST_OUT) / "trailing_bytes";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::vector<std::pair<std::string, std::string>> tails = {
      {"a NUL byte", std::string(1, '\0')},
      {"a NUL and a second document", std::string("\0{}", 3)},
      {"a NUL and garbage", std::string("\0\xff\xfe garbage", 11)},
      {"a second document", "{}"},
      {"a stray brace", "}"},
  };
  for (const ReaderCase& reader : Readers()) {
    const std::string good = Slurp(reader.good_file);
    ASSERT_FALSE(good.empty()) << reader.good_file;
    const fs::path copy = dir / (std::string(reader.name) + ".json");
    {
      std::ofstream(copy, std::ios::binary) << good;
    }
    // The control: the file as it is is accepted (from its copy, next to nothing it names but
    // what the copy of the scenario names: good.weights.json, copied too).
    fs::copy_file(fs::path(HION_REJECTED_INPUTS) / "good.weights.json", dir / "good.weights.json",
                  fs::copy_options::overwrite_existing);
    EXPECT_EQ(reader.read(copy.string()), "") << reader.name;
    for (const auto& [what, tail] : tails) {
      {
        std::ofstream(copy, std::ios::binary | std::ios::trunc) << good << tail;
      }
      const std::string error = reader.read(copy.string());
      EXPECT_THAT(error, HasSubstr(copy.string() + ": ")) << reader.name << ", " << what;
      EXPECT_THAT(error, HasSubstr("not valid JSON at byte " + std::to_string(good.size() + 1)))
          << reader.name << ", " << what;
      if (tail[0] == '\0') EXPECT_THAT(error, HasSubstr("a NUL byte")) << reader.name << ", " << what;
    }
  }
}

}  // namespace
