// Issue #14 class 5, the writer every tool uses (hion/model/files.h): temporary files created
// exclusively, never through a planted link; the replaced file's permissions kept; a set of
// outputs written all or none. (hion_sim_outputs.cmake checks hion-sim, which wrote its own
// temporary files with std::ofstream, through whatever link was planted under their names.)
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hion/model/files.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using hion::model::FileToWrite;
using hion::model::WriteFileAtomically;
using hion::model::WriteFilesAtomically;

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path FreshDirectory(const std::string& name) {
  const fs::path dir = fs::path(HION_TEST_OUT) / "atomic_outputs" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<std::string> Listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

unsigned Mode(const fs::path& path) {
  struct stat s {};
  EXPECT_EQ(::stat(path.c_str(), &s), 0) << path;
  return s.st_mode & 07777;
}

TEST(AtomicOutputs, AReplacedFileKeepsItsPermissions) {
  const fs::path dir = FreshDirectory("mode");
  const fs::path file = dir / "out.json";
  std::ofstream(file) << "old";
  ASSERT_EQ(::chmod(file.c_str(), 0640), 0);
  ASSERT_TRUE(WriteFileAtomically(file.string(), "new", nullptr));
  EXPECT_EQ(Slurp(file), "new");
  EXPECT_EQ(Mode(file), 0640u);
  ASSERT_EQ(::chmod(file.c_str(), 0604), 0);
  ASSERT_TRUE(WriteFilesAtomically({{file.string(), "newer"}, {(dir / "b").string(), "b"}}, nullptr));
  EXPECT_EQ(Mode(file), 0604u);
  // Set-id bits are not copied: an output is no program.
  ASSERT_EQ(::chmod(file.c_str(), 04755), 0);
  ASSERT_TRUE(WriteFileAtomically(file.string(), "x", nullptr));
  EXPECT_EQ(Mode(file), 0755u);
  // A new file: 0666 minus the umask.
  const mode_t mask = ::umask(022);
  ::umask(mask);
  ASSERT_TRUE(WriteFileAtomically((dir / "fresh").string(), "x", nullptr));
  EXPECT_EQ(Mode(dir / "fresh"), 0666u & ~static_cast<unsigned>(mask));
}

TEST(AtomicOutputs, LinksPlantedUnderTheTemporaryNamesAreNeverFollowed) {
  const fs::path dir = FreshDirectory("planted");
  const fs::path victim = dir / "victim";
  std::ofstream(victim) << "precious";
  // The names the writer will try first for each output, taken by links to the victim (and a
  // dangling one, which O_CREAT alone would follow and create).
  std::vector<fs::path> planted;
  for (const char* base : {"a.csv", "metrics.json"}) {
    for (int n = 0; n < 40; ++n) {
      const fs::path link = dir / ("." + std::string(base) + ".tmp-" + std::to_string(::getpid()) +
                                   "-" + std::to_string(n));
      fs::create_symlink(n % 2 == 0 ? "victim" : "nowhere", link);
      planted.push_back(link);
    }
  }
  std::string error;
  ASSERT_TRUE(WriteFilesAtomically({{(dir / "a.csv").string(), "a"}, {(dir / "metrics.json").string(), "m"}},
                                   &error))
      << error;
  EXPECT_EQ(Slurp(victim), "precious");
  EXPECT_FALSE(fs::exists(dir / "nowhere"));
  EXPECT_EQ(Slurp(dir / "a.csv"), "a");
  EXPECT_EQ(Slurp(dir / "metrics.json"), "m");
  EXPECT_FALSE(fs::is_symlink(dir / "a.csv"));
  for (const fs::path& link : planted) EXPECT_TRUE(fs::is_symlink(link)) << link;
}

TEST(AtomicOutputs, ASetIsWrittenAllOrNone) {
  const fs::path dir = FreshDirectory("set");
  std::ofstream(dir / "first.csv") << "old first";
  const std::vector<std::string> before = Listing(dir);
  // The second output cannot be written (no temporary file can be made in /proc, not even by
  // root): the first, written before it, must not be renamed into place.
  std::string error;
  EXPECT_FALSE(WriteFilesAtomically({{(dir / "first.csv").string(), "new first"},
                                     {(dir / "second.csv").string(), "second"},
                                     {"/proc/hion-atomic-outputs-test", "third"}},
                                    &error));
  EXPECT_THAT(error, HasSubstr("/proc/hion-atomic-outputs-test: cannot create a temporary file in /proc/"));
  EXPECT_EQ(Slurp(dir / "first.csv"), "old first");
  EXPECT_EQ(Listing(dir), before);  // no temporary file left, no second.csv

  // An output that is a directory is refused before anything is written.
  fs::create_directories(dir / "metrics.json");
  EXPECT_FALSE(WriteFilesAtomically({{(dir / "first.csv").string(), "new first"},
                                     {(dir / "metrics.json").string(), "m"}},
                                    &error));
  EXPECT_THAT(error, HasSubstr("metrics.json: is a directory"));
  EXPECT_EQ(Slurp(dir / "first.csv"), "old first");

  // And when all can be written, all are, and nothing else is left.
  fs::remove(dir / "metrics.json");
  ASSERT_TRUE(WriteFilesAtomically({{(dir / "first.csv").string(), "new first"},
                                    {(dir / "metrics.json").string(), "m"}},
                                   &error))
      << error;
  EXPECT_EQ(Slurp(dir / "first.csv"), "new first");
  EXPECT_EQ(Listing(dir), (std::vector<std::string>{"first.csv", "metrics.json"}));
}

}  // namespace
