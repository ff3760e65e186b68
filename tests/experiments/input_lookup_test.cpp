// Where a scenario's relative paths are looked for (issue #27): next to the scenario, in --repo,
// in the directory the tool was built for (ExperimentOptions::shipped_directory) — and nowhere
// else: a file planted in a directory above the scenario's (a shared one) must not replace the
// one meant. A file of the shipped directory that another user controls is refused, and so is
// a path with a NUL byte. And the tool (hion-sim): a run that does not stay finite fails it.
//
// Oracle: the file system as laid out here, and the tool's own outputs.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hion/experiments/experiment.h"
#include "hion/experiments/scenario.h"

namespace {

namespace fs = std::filesystem;
using hion::experiments::ExperimentOptions;
using hion::experiments::ParseScenario;
using hion::experiments::PreparedScenario;
using hion::experiments::PrepareScenario;
using hion::experiments::Scenario;
using Json = nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;

fs::path FreshDirectory(const std::string& name) {
  const fs::path dir = fs::path(HION_TEST_OUT) / "input_lookup" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void CopyWeights(const fs::path& to) {
  fs::create_directories(to.parent_path());
  fs::copy_file(fs::path(HION_REJECTED_INPUTS) / "good.weights.json", to,
                fs::copy_options::overwrite_existing);
  ::chmod(to.c_str(), 0644);
}

Json ScenarioNaming(const std::string& weights) {
  Json j = Json::parse(std::ifstream(fs::path(HION_REJECTED_INPUTS) / "good.scenario.json"));
  j["controller"]["weights"] = weights;
  return j;
}

/// The first problem of preparing `j` as if it were a file in `directory` ("" if none) and the
/// weights file it resolved to.
std::string Prepare(const Json& j, const fs::path& directory, const ExperimentOptions& options,
                    std::string* resolved = nullptr) {
  Scenario scenario;
  std::string error;
  if (!ParseScenario(j, "s", directory.string(), &scenario, &error)) return error;
  PreparedScenario prepared;
  if (!PrepareScenario(scenario, options, &prepared, &error)) return error;
  if (resolved != nullptr && !prepared.inputs.empty()) *resolved = prepared.inputs.front();
  return "";
}

TEST(InputLookup, NoDirectoryAboveTheScenarioIsSearched) {
  const fs::path shared = FreshDirectory("shared");
  CopyWeights(shared / "weights" / "planted.json");  // planted in a directory above
  const fs::path scenario_dir = shared / "project" / "scenarios";
  fs::create_directories(scenario_dir);
  const std::string problem = Prepare(ScenarioNaming("weights/planted.json"), scenario_dir, {});
  EXPECT_THAT(problem, HasSubstr("controller.weights: file not found: \"weights/planted.json\""));
  EXPECT_THAT(problem, HasSubstr("(tried " + (scenario_dir / "weights/planted.json").string() + ")"));
  EXPECT_THAT(problem, Not(HasSubstr((shared / "weights").string() + "/")))
      << "the message names a directory above the scenario's";
  // Named by the user, the same directory is used.
  ExperimentOptions repo;
  repo.repo_directory = shared.string();
  std::string resolved;
  EXPECT_EQ(Prepare(ScenarioNaming("weights/planted.json"), scenario_dir, repo, &resolved), "");
  EXPECT_EQ(resolved, (shared / "weights" / "planted.json").string());
}

TEST(InputLookup, TheShippedDirectoryIsTriedLastAndOnlyForFilesNoOtherUserControls) {
  const fs::path tree = FreshDirectory("tree");
  ::chmod(tree.c_str(), 0755);
  CopyWeights(tree / "weights" / "w.json");
  const fs::path scenario_dir = FreshDirectory("elsewhere");
  ExperimentOptions options;
  options.shipped_directory = tree.string();
  std::string resolved;
  EXPECT_EQ(Prepare(ScenarioNaming("weights/w.json"), scenario_dir, options, &resolved), "");
  EXPECT_EQ(resolved, (tree / "weights" / "w.json").string());
  // Next to the scenario comes first.
  CopyWeights(scenario_dir / "weights" / "w.json");
  EXPECT_EQ(Prepare(ScenarioNaming("weights/w.json"), scenario_dir, options, &resolved), "");
  EXPECT_EQ(resolved, (scenario_dir / "weights" / "w.json").string());
  fs::remove_all(scenario_dir / "weights");

  ASSERT_EQ(::chmod((tree / "weights").c_str(), 0777), 0);
  EXPECT_THAT(Prepare(ScenarioNaming("weights/w.json"), scenario_dir, options),
              HasSubstr("controller.weights: " + (tree / "weights" / "w.json").string() +
                        " is not used: " + (tree / "weights").string() +
                        " may be written by every user"));
  ASSERT_EQ(::chmod((tree / "weights").c_str(), 0755), 0);
  if (::geteuid() != 0) GTEST_SKIP() << "giving a file to another user needs root";
  ASSERT_EQ(::chown((tree / "weights" / "w.json").c_str(), 65534, 65534), 0);
  EXPECT_THAT(Prepare(ScenarioNaming("weights/w.json"), scenario_dir, options),
              HasSubstr("w.json is owned by uid 65534, not by this user (uid 0) or root"));
}

TEST(InputLookup, APathWithANulByteIsRefused) {
  const fs::path dir = FreshDirectory("nul");
  CopyWeights(dir / "w.json");  // what the part before the NUL names
  EXPECT_EQ(Prepare(ScenarioNaming("w.json"), dir, {}), "");
  EXPECT_THAT(Prepare(ScenarioNaming(std::string("w.json\0.other", 12)), dir, {}),
              HasSubstr("controller.weights: a path with a NUL byte (byte 7) names no file"));
}

int RunSim(const std::string& arguments) {
  const std::string command = "'" + std::string(HION_SIM_EXE) + "' " + arguments + " > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// hion-sim exits 1, as its documentation says, when a run is not finite or its cost is not a
// number: an initial state or a reference of 1e300 keeps the states finite while J overflows,
// and once gave exit 0 with "finite": true and "J": null. The outputs are written and say so.
TEST(InputLookup, ARunThatIsNotFiniteFailsTheTool) {
  for (const char* field : {"initial_state", "references"}) {
    const fs::path dir = FreshDirectory(std::string("unfinite-") + field);
    CopyWeights(dir / "good.weights.json");
    Json j = ScenarioNaming("good.weights.json");
    if (std::string(field) == "initial_state") j["initial_state"] = {1e300, 0.0};
    else j["references"] = Json::parse("[[0.0, 1e300]]");
    std::ofstream(dir / "s.json") << j.dump();
    EXPECT_EQ(RunSim("'" + (dir / "s.json").string() + "' -o '" + (dir / "out").string() + "'"), 1)
        << field;
    const Json metrics = Json::parse(std::ifstream(dir / "out" / "metrics.json"));
    EXPECT_EQ(metrics["runs"][0]["finite"], false) << field;
  }
  // And a finite run still exits 0 (the bound is not what fails).
  const fs::path dir = FreshDirectory("finite");
  CopyWeights(dir / "good.weights.json");
  std::ofstream(dir / "s.json") << ScenarioNaming("good.weights.json").dump();
  EXPECT_EQ(RunSim("'" + (dir / "s.json").string() + "' -o '" + (dir / "out").string() + "'"), 0);
}

}  // namespace
