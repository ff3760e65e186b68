// Issue #14 class 5, the writer every tool uses (hion/model/files.h): temporary files created
// exclusively, never through a planted link; the permissions of the user's own replaced file
// kept, nothing taken from a planted file or link; a set of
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

unsigned Owner(const fs::path& path) {
  struct stat s {};
  EXPECT_EQ(::lstat(path.c_str(), &s), 0) << path;
  return s.st_uid;
}

// Issue #27: what is found at the output's name lends nothing but a mode the user gave their own
// file. A link (to a file of this user's, mode 0666) is replaced by a new file with the umask's
// mode; a file of another user's planted there (root can make one) gives neither its mode nor
// its owner — root's saved weights once became world-writable that way.
TEST(AtomicOutputs, APlantedFileOrLinkLendsNoMode) {
  const fs::path dir = FreshDirectory("planted-mode");
  const mode_t mask = ::umask(022);
  ::umask(mask);
  const unsigned fresh = 0666u & ~static_cast<unsigned>(mask);
  ASSERT_NE(fresh, 0666u) << "the test needs a umask that removes a write bit";
  const fs::path target = dir / "target";
  std::ofstream(target) << "the link's target";
  ASSERT_EQ(::chmod(target.c_str(), 0666), 0);
  fs::create_symlink("target", dir / "linked.json");
  ASSERT_TRUE(WriteFileAtomically((dir / "linked.json").string(), "new", nullptr));
  EXPECT_FALSE(fs::is_symlink(dir / "linked.json"));
  EXPECT_EQ(Slurp(dir / "linked.json"), "new");
  EXPECT_EQ(Mode(dir / "linked.json"), fresh);
  EXPECT_EQ(Slurp(target), "the link's target");
  EXPECT_EQ(Mode(target), 0666u);

  if (::geteuid() != 0) GTEST_SKIP() << "planting another user's file needs root";
  const fs::path planted = dir / "weights.json";
  std::ofstream(planted) << "planted";
  ASSERT_EQ(::chown(planted.c_str(), 65534, 65534), 0);
  ASSERT_EQ(::chmod(planted.c_str(), 0666), 0);
  ASSERT_TRUE(WriteFileAtomically(planted.string(), "root's weights", nullptr));
  EXPECT_EQ(Slurp(planted), "root's weights");
  EXPECT_EQ(Mode(planted), fresh);
  EXPECT_EQ(Owner(planted), 0u);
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
