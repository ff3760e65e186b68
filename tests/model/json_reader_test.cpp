// Tests of JSON text in and out (model/include/hion/model/json_text.h: the strict parser and the
// formatter every file of Hion goes through) and of the shared reader that the config, weights,
// PINC and scenario formats use (model/include/hion/model/json_reader.h).
//
// Oracles: bit patterns for number round trips, the byte offsets of the input, and the messages
// docs/formats.md documents, written out here by hand.
#include "hion/model/formats.h"
#include "hion/model/json_reader.h"
#include "hion/model/json_text.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <new>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "format_fixtures.h"

namespace hion::model::format_test {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(JsonIoRoundTrip, DoublesSurviveWriteAndReadBitForBit) {
  const std::vector<double> values = HardDoubles(20000, 42);
  const Json read = Reparse(Format(Json(values)));
  ASSERT_EQ(read.size(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    ASSERT_EQ(Bits(read[i].get<double>()), Bits(values[i])) << i << ": " << values[i];
  }
}

TEST(JsonIoRoundTrip, LongArraysArePackedIntoLinesOf100Columns) {
  const std::string text = Format(WeightsJson());
  std::istringstream lines(text);
  std::size_t count = 0;
  for (std::string line; std::getline(lines, line); ++count) {
    EXPECT_LE(line.size(), 100u) << line;
  }
  // Over 2,000 parameters of up to 24 characters each: hundreds of lines, not thousands.
  EXPECT_LT(count, 1000u);
  EXPECT_EQ(Reparse(text), WeightsJson());
  EXPECT_EQ(Format(Json::array()), "[]\n");
  EXPECT_EQ(Format(Json::object()), "{}\n");
  EXPECT_EQ(
      Format(Json::parse(R"({"a": [[], {}, [1]], "b": {"c": null}})")),
      "{\n  \"a\": [\n    [],\n    {},\n    [1]\n  ],\n  \"b\": {\n    \"c\": null\n  }\n}\n");
}

TEST(JsonIoDefaults, SmallLiteralsUnderflowToZeroOrSubnormal) {
  const Json j = Reparse(R"([1e-999, 4.9406564584124654e-324])");
  EXPECT_EQ(Bits(j[0].get<double>()), Bits(0.0));
  EXPECT_EQ(j[1].get<double>(), std::numeric_limits<double>::denorm_min());
}

// ---------------------------------------------------------------------------------------------
// Rejected text

TEST(JsonIoRejectsText, NotJson) {
  const std::string error = TextError("format: hion-config");
  EXPECT_THAT(error, StartsWith("(top level): not valid JSON at byte 2: parse error at line 1, "
                                "column 2: syntax error while parsing value - invalid literal"));
}

TEST(JsonIoRejectsText, TruncatedDocumentNamesByteAndField) {
  const std::string text = kConfigText;
  const std::string truncated = text.substr(0, text.find("\"control_weight\""));
  const std::string error = TextError(truncated);
  // nlohmann counts bytes from 1 and the end of the input as one more.
  EXPECT_THAT(error, StartsWith("problem.cost: not valid JSON at byte " +
                                std::to_string(truncated.size() + 1)));
  EXPECT_THAT(error, HasSubstr("unexpected end of input"));
}

TEST(JsonIoRejectsText, TrailingContent) {
  EXPECT_THAT(TextError("{} {}"), HasSubstr("not valid JSON at byte 4"));
}

TEST(JsonIoRejectsText, EmptyFile) {
  EXPECT_THAT(TextError(""), HasSubstr("(top level): not valid JSON at byte 1"));
}

TEST(JsonIoRejectsText, LiteralThatOverflowsADouble) {
  std::string text = kConfigText;
  text.replace(text.find("\"horizon\": 2"), 12, "\"horizon\": 1e999");
  EXPECT_THAT(TextError(text), HasSubstr("problem.horizon: number out of range at byte"));
  EXPECT_THAT(TextError("[0, -1e400]"), HasSubstr("[1]: number out of range"));
}

TEST(JsonIoRejectsText, DuplicateKey) {
  std::string text = kConfigText;
  text.replace(text.find("\"error_weight\""), 14, "\"state_weight\"");
  EXPECT_EQ(TextError(text), "problem.cost.state_weight: duplicate field");
}

TEST(JsonIoRejectsText, AbsurdNesting) {
  EXPECT_THAT(TextError(std::string(100000, '[') + std::string(100000, ']')),
              HasSubstr("nested deeper than 64 levels"));
}

TEST(JsonIoRejectsText, FailedParseLeavesOutputUnchanged) {
  Json j = 5;
  std::string error;
  EXPECT_FALSE(ParseJsonText("[1,", &j, &error));
  EXPECT_EQ(j, Json(5));
}

TEST(JsonIoRejectsText, LoadMessagesStartWithThePath) {
  const TempDir dir;
  TrainingConfig config;
  std::string error;
  EXPECT_FALSE(LoadTrainingConfig(dir.File("missing.json"), &config, &error));
  EXPECT_EQ(error, dir.File("missing.json") + ": cannot open: No such file or directory");
  WriteText(dir.File("bad.json"), "{\"format\": \"hion-config\", \"version\": 1}");
  EXPECT_FALSE(LoadTrainingConfig(dir.File("bad.json"), &config, &error));
  EXPECT_EQ(error, dir.File("bad.json") + ": problem: required field is missing");
  EXPECT_FALSE(LoadTrainingConfig(dir.path(), &config, &error));
  EXPECT_EQ(error, dir.path() + ": is a directory");
  WeightsFile weights;
  WriteText(dir.File("truncated.json"), Format(WeightsJson()).substr(0, 5000));
  EXPECT_FALSE(LoadWeightsFile(dir.File("truncated.json"), &weights, &error));
  EXPECT_THAT(error, StartsWith(dir.File("truncated.json") + ": "));
  EXPECT_THAT(error, HasSubstr("not valid JSON at byte 5001"));
}

// The shared reader (hion/model/json_reader.h) that the config, weights, PINC and scenario
// formats use. Oracles: the messages docs/formats.md documents, written out here by hand.

// The message ReportErrors() makes of what `body` throws; "" if it returns.
template <class Body>
std::string ReaderMessage(Body&& body) {
  std::string error;
  return ReportErrors(&error, body) ? "" : error;
}

TEST(JsonReader, ObjectReaderNamesUnknownFieldsWithEveryNameAskedFor) {
  const Json j = Json::parse(R"({"a": 1, "b": 2, "c\nd": 3})");
  EXPECT_EQ(ReaderMessage([&] {
              const ObjectReader fields(j, "top", {"a"});
              fields.Find("b");
              fields.Find("a");  // asked twice, listed once
              fields.RejectUnknownFields();
            }),
            "top.\"c\\nd\": unknown field (known: a, b)");
  EXPECT_EQ(ReaderMessage([&] { ObjectReader(j, "").Required("e", "it says why"); }),
            "e: required field is missing; it says why");
  EXPECT_EQ(ReaderMessage([&] { ObjectReader(Json::array({1}), "x"); }),
            "x: expected an object; found an array of 1 element");
  EXPECT_EQ(ReaderMessage([&] {
              const ObjectReader fields(j, "");
              fields.Allow("a");
              fields.Allow("b");
              fields.Allow("c\nd");
              fields.RejectUnknownFields();
            }),
            "");
}

TEST(JsonReader, TypedReadersCheckTypeAndRange) {
  EXPECT_EQ(ReaderMessage([] { ReadInteger(Json(2.5), "n", 0, 9); }), "n: expected an integer; found 2.5");
  EXPECT_EQ(ReaderMessage([] { ReadInteger(Json(10), "n", 0, 9); }),
            "n: expected an integer in [0, 9]; found 10");
  EXPECT_EQ(ReaderMessage([] { ReadInteger(Json("3"), "n", 0, 9); }),
            "n: expected an integer in [0, 9]; found \"3\"");
  EXPECT_EQ(ReadInteger(Json(3.0), "n", 0, 9), 3);
  EXPECT_EQ(ReaderMessage([] { ReadChoice(Json("mid"), "hold", {"midpoint", "none"}); }),
            "hold: expected one of \"midpoint\", \"none\"; found \"mid\"");
  EXPECT_EQ(ReaderMessage([] { ReadPositive(Json(0.0), "h"); }), "h: expected a number > 0; found 0.0");
  EXPECT_EQ(ReaderMessage([] { ReadNumber(Json(std::nan("")), "x"); }),
            "x: expected a finite number; found NaN");
  EXPECT_EQ(ReaderMessage([] { ReadBool(Json(nullptr), "b"); }), "b: expected true or false; found null");
  EXPECT_EQ(ReaderMessage([] { ReadNumber(Json(std::string(61, 'x')), "s"); }),
            "s: expected a number; found a string of 61 bytes");
  EXPECT_EQ(ReaderMessage([] { ReadUnsigned64(Json(-1), "seed"); }),
            "seed: expected an integer in [0, 2^64 - 1]; found -1");
  EXPECT_EQ(ReadUnsigned64(Json(std::uint64_t{18446744073709551615u}), "seed"),
            18446744073709551615u);
}

TEST(JsonReader, NumberArraysHaveTheirSizeExplained) {
  EXPECT_EQ(ReaderMessage([] { ReadNumbers(Json::array({1, 2, 3}), "x0", 2, "one per state"); }),
            "x0: expected 2 numbers (one per state); found 3");
  EXPECT_EQ(ReaderMessage([] { ReadNumbers(Json(1), "u", 1, "one per control"); }),
            "u: expected an array of 1 number (one per control); found 1");
  EXPECT_EQ(ReaderMessage([] { ReadNumbers(Json::array({1, "2"}), "x0", 2, "one per state"); }),
            "x0[1]: expected a number; found \"2\"");
  EXPECT_EQ(ReadNumbers(Json::array({1, 2.5}), "x0", 2, "one per state"), (std::vector<double>{1, 2.5}));
}

TEST(JsonReader, ReportErrorsTurnsEveryExceptionIntoAMessage) {
  std::string error;
  EXPECT_FALSE(ReportErrors(&error, [] { throw std::bad_alloc(); }));
  EXPECT_EQ(error, "internal error: std::bad_alloc");
  EXPECT_FALSE(ReportErrors(nullptr, [] { Fail("", "x"); }));  // a null error is allowed
  try {
    Fail("a.b", "bad");
    ADD_FAILURE() << "Fail returned";
  } catch (const InvalidDocument& e) {
    EXPECT_EQ(e.path, "a.b");
    EXPECT_EQ(e.message, "a.b: bad");
  }
}

TEST(JsonReader, CostBlockIsReadWithTheConfigRulesUnderItsOwnPath) {
  const Json good = Json::parse(R"({"referenced": [0], "state_weight": [0, 1], "error_weight": [1]})");
  CostSpec cost;
  EXPECT_EQ(ReaderMessage([&] { cost = ReadCostBlock(good, "runs[0].cost", "van_der_pol"); }), "");
  EXPECT_EQ(cost.referenced, std::vector<int>{0});
  EXPECT_EQ(cost.state_weight, (std::vector<double>{0, 1}));
  EXPECT_EQ(cost.control_weight, std::vector<double>{0});
  Json bad = good;
  bad["state_weight"] = {0, 1, 2};
  EXPECT_EQ(ReaderMessage([&] { ReadCostBlock(bad, "cost", "van_der_pol"); }),
            "cost.state_weight: expected 2 numbers (one per state of van_der_pol); found 3");
  // The same block inside a config gives the same message at the config's path.
  Json config = {{"format", kConfigFormat}, {"version", kFormatVersion},
                 {"problem", {{"system", "van_der_pol"}, {"cost", bad}}}};
  TrainingConfig parsed;
  std::string error;
  EXPECT_FALSE(ParseTrainingConfig(config, &parsed, &error));
  EXPECT_EQ(error, "problem.cost.state_weight: expected 2 numbers (one per state of van_der_pol); found 3");
  EXPECT_EQ(ReaderMessage([&] { ReadCostBlock(good, "cost", "pendulum"); }),
            "cost: unknown system \"pendulum\"");
}

}  // namespace
}  // namespace hion::model::format_test
