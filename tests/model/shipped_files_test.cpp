// Where a tool finds what Hion ships (hion/model/shipped_files.h, issue #27): only in the
// directory recorded for it (its install's share/hion, else its source tree), never above it,
// and there only a file no other user controls; and a path with a NUL byte is refused by the
// file helpers (the system would open the part before the NUL).
//
// Oracle: the file system (owners and modes set here, with chown as root).
#include "hion/model/shipped_files.h"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hion/model/files.h"

namespace {

namespace fs = std::filesystem;
using hion::model::FindShippedDirectory;
using hion::model::FindTrustedFile;
using hion::model::RecordedLocations;
using ::testing::HasSubstr;

fs::path FreshDirectory(const std::string& name) {
  const fs::path dir = fs::path(HION_TEST_OUT) / "shipped_files" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  ::chmod(dir.c_str(), 0755);
  return dir;
}

void Write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
  ::chmod(path.c_str(), 0644);
}

TEST(ShippedFiles, TheInstallWhenThereIsOneElseTheSourceTreeNeverAnotherDirectory) {
  const fs::path root = FreshDirectory("layout");
  const fs::path exe = root / "build" / "experiments";
  fs::create_directories(exe);
  const RecordedLocations recorded{"../share/hion", "../.."};
  // The source tree the executable was built in: root.
  auto found = FindShippedDirectory(recorded, exe.string());
  EXPECT_EQ(fs::path(found.path), root.lexically_normal());
  EXPECT_FALSE(found.install);
  // With an install's data directory beside it, only that.
  fs::create_directories(root / "build" / "share" / "hion");
  found = FindShippedDirectory(recorded, exe.string());
  EXPECT_EQ(fs::path(found.path), (root / "build" / "share" / "hion").lexically_normal());
  EXPECT_TRUE(found.install);
  // Neither: nothing, whatever the directories above hold.
  const fs::path elsewhere = root / "a" / "b" / "c";
  fs::create_directories(elsewhere);
  EXPECT_EQ(FindShippedDirectory({"../share/hion", "../../missing"}, elsewhere.string()).path, "");
  EXPECT_EQ(FindShippedDirectory(recorded, "").path, "");
}

TEST(ShippedFiles, AFileOfThisUserIsTakenOneEveryUserMayWriteIsNot) {
  const fs::path tree = FreshDirectory("modes");
  Write(tree / "weights" / "w.json", "w");
  std::string why;
  EXPECT_EQ(FindTrustedFile(tree.string(), "weights/w.json", &why), (tree / "weights/w.json").string());
  EXPECT_EQ(why, "");
  EXPECT_EQ(FindTrustedFile(tree.string(), "weights/missing.json", &why), "");
  EXPECT_EQ(why, "");  // not there: no reason to give

  ASSERT_EQ(::chmod((tree / "weights" / "w.json").c_str(), 0666), 0);
  EXPECT_EQ(FindTrustedFile(tree.string(), "weights/w.json", &why), "");
  EXPECT_THAT(why, HasSubstr("w.json may be written by every user"));
  ASSERT_EQ(::chmod((tree / "weights" / "w.json").c_str(), 0644), 0);

  // A directory on the way that every user may write: anyone could swap the file.
  ASSERT_EQ(::chmod((tree / "weights").c_str(), 0777), 0);
  EXPECT_EQ(FindTrustedFile(tree.string(), "weights/w.json", &why), "");
  EXPECT_THAT(why, HasSubstr("weights may be written by every user"));
  // ... unless it is sticky, as /tmp is: then no one can replace another's entry.
  ASSERT_EQ(::chmod((tree / "weights").c_str(), 01777), 0);
  EXPECT_NE(FindTrustedFile(tree.string(), "weights/w.json", &why), "") << why;
  ASSERT_EQ(::chmod((tree / "weights").c_str(), 0755), 0);

  // A link out of the tree is followed, and where it leads is checked up to /.
  const fs::path outside = FreshDirectory("outside");
  Write(outside / "x.json", "x");
  ASSERT_EQ(::chmod(outside.c_str(), 0777), 0);
  fs::create_symlink(outside / "x.json", tree / "linked.json");
  EXPECT_EQ(FindTrustedFile(tree.string(), "linked.json", &why), "");
  EXPECT_THAT(why, HasSubstr("outside may be written by every user"));
}

TEST(ShippedFiles, AFileOrDirectoryOfAnotherUserIsNotTaken) {
  if (::geteuid() != 0) GTEST_SKIP() << "giving a file to another user needs root";
  const fs::path tree = FreshDirectory("owners");
  Write(tree / "examples" / "experiments" / "plot.py", "planted");
  ASSERT_EQ(::chown((tree / "examples").c_str(), 65534, 65534), 0);
  std::string why;
  EXPECT_EQ(FindTrustedFile(tree.string(), "examples/experiments/plot.py", &why), "");
  EXPECT_THAT(why, HasSubstr("examples is owned by uid 65534, not by this user (uid 0) or root"));
  ASSERT_EQ(::chown((tree / "examples").c_str(), 0, 0), 0);
  ASSERT_EQ(::chown((tree / "examples" / "experiments" / "plot.py").c_str(), 65534, 65534), 0);
  EXPECT_EQ(FindTrustedFile(tree.string(), "examples/experiments/plot.py", &why), "");
  EXPECT_THAT(why, HasSubstr("plot.py is owned by uid 65534"));
  ASSERT_EQ(::chown(tree.c_str(), 65534, 65534), 0);  // the tree itself
  ASSERT_EQ(::chown((tree / "examples" / "experiments" / "plot.py").c_str(), 0, 0), 0);
  EXPECT_EQ(FindTrustedFile(tree.string(), "examples/experiments/plot.py", &why), "");
  EXPECT_THAT(why, HasSubstr("owners is owned by uid 65534"));
}

TEST(ShippedFiles, APathWithANulByteNamesNoFile) {
  const fs::path dir = FreshDirectory("nul");
  Write(dir / "a", "the part before the NUL");
  const std::string path = (dir / "a").string() + std::string("\0.json", 6);
  std::string contents, error;
  EXPECT_FALSE(hion::model::ReadFile(path, &contents, &error));
  EXPECT_THAT(error, HasSubstr("a path with a NUL byte"));
  EXPECT_FALSE(hion::model::WriteFileAtomically(path, "x", &error));
  EXPECT_THAT(error, HasSubstr("a path with a NUL byte"));
  EXPECT_FALSE(hion::model::CheckOutputPath(path, &error));
  std::ifstream in(dir / "a");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "the part before the NUL");
}

}  // namespace
