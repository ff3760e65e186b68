// Tests of the file helpers every tool writes through (model/include/hion/model/files.h): the
// atomic write, the output-path check, and SamePath.
//
// Oracle: the file system itself (entries, contents, permissions, a size limit, a FIFO).
#include "hion/model/files.h"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "format_fixtures.h"

namespace hion::model::format_test {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

// ---------------------------------------------------------------------------------------------
// Atomic write

TEST(JsonIoAtomicWrite, WritesAndReplacesExactly) {
  const TempDir dir;
  const std::string path = dir.File("out.json");
  const std::string binary("a\0b\n\xff", 5);
  std::string error;
  ASSERT_TRUE(WriteFileAtomically(path, binary, &error)) << error;
  EXPECT_EQ(ReadText(path), binary);
  ASSERT_TRUE(WriteFileAtomically(path, "second", &error)) << error;
  EXPECT_EQ(ReadText(path), "second");
  ASSERT_TRUE(WriteFileAtomically(path, "", &error)) << error;
  EXPECT_EQ(ReadText(path), "");
  EXPECT_EQ(dir.Entries(), std::set<std::string>{"out.json"});
}

TEST(JsonIoAtomicWrite, MissingDirectoryFailsAndCreatesNothing) {
  const TempDir dir;
  const std::string path = dir.File("missing/out.json");
  std::string error;
  EXPECT_FALSE(WriteFileAtomically(path, "x", &error));
  EXPECT_THAT(error, StartsWith(path + ": cannot create a temporary file in "));
  EXPECT_THAT(error, HasSubstr("No such file or directory"));
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(JsonIoAtomicWrite, ParentThatIsAFileFailsAndCreatesNothing) {
  const TempDir dir;
  WriteText(dir.File("plain"), "old");
  std::string error;
  EXPECT_FALSE(WriteFileAtomically(dir.File("plain/out.json"), "x", &error));
  EXPECT_THAT(error, HasSubstr("Not a directory"));
  EXPECT_EQ(dir.Entries(), std::set<std::string>{"plain"});
  EXPECT_EQ(ReadText(dir.File("plain")), "old");
}

TEST(JsonIoAtomicWrite, ReadOnlyDirectoryFailsAndCreatesNothing) {
  const TempDir dir;
  ASSERT_EQ(::chmod(dir.path().c_str(), 0555), 0);
  const std::string probe = dir.File("probe");
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd >= 0) {
    ::close(fd);
    ::unlink(probe.c_str());
    GTEST_SKIP() << "this process may write to a mode-0555 directory (root); see "
                    "UnwritableSystemDirectoryFailsAndCreatesNothing";
  }
  std::string error;
  EXPECT_FALSE(WriteFileAtomically(dir.File("out.json"), "x", &error));
  EXPECT_THAT(error, HasSubstr("Permission denied"));
  EXPECT_TRUE(dir.Entries().empty());
}

// /proc accepts no new files whatever the permissions, so this runs as root too.
TEST(JsonIoAtomicWrite, UnwritableSystemDirectoryFailsAndCreatesNothing) {
  const std::string path = "/proc/hion_json_io_test.json";
  std::string error;
  EXPECT_FALSE(WriteFileAtomically(path, "x", &error));
  EXPECT_THAT(error, StartsWith(path + ": cannot create a temporary file in /proc/"));
  EXPECT_FALSE(std::filesystem::exists(path));
}

// Makes writes past `bytes` fail with EFBIG (instead of killing the process with SIGXFSZ), so a
// write fails half way through, even as root. Restores both at scope exit.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &saved_);
    rlimit limit = saved_;
    limit.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &limit);
    saved_handler_ = std::signal(SIGXFSZ, SIG_IGN);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, saved_handler_);
  }

 private:
  rlimit saved_{};
  void (*saved_handler_)(int) = nullptr;
};

TEST(JsonIoAtomicWrite, FailedWriteLeavesTheExistingFileIntact) {
  const TempDir dir;
  const std::string path = dir.File("model.json");
  WriteText(path, "old contents\n");
  bool ok = true;
  std::string error;
  {
    const FileSizeLimit limit(1024);
    ok = WriteFileAtomically(path, std::string(1 << 16, 'x'), &error);
  }
  EXPECT_FALSE(ok);
  EXPECT_THAT(error, StartsWith(path + ": cannot write "));
  EXPECT_THAT(error, HasSubstr("File too large"));
  EXPECT_EQ(ReadText(path), "old contents\n");
  EXPECT_EQ(dir.Entries(), std::set<std::string>{"model.json"});  // no temporary file left
}

// A directory at the target is refused before anything is written (a rename would fail only
// after the temporary file, and a tool's whole run, had been made).
TEST(JsonIoAtomicWrite, DirectoryTargetIsRefusedAndLeftIntact) {
  const TempDir dir;
  const std::string path = dir.File("target");
  ASSERT_EQ(::mkdir(path.c_str(), 0755), 0);
  WriteText(path + "/inside", "kept");
  std::string error;
  EXPECT_FALSE(WriteFileAtomically(path, "x", &error));
  EXPECT_EQ(error, path + ": is a directory");
  EXPECT_FALSE(CheckOutputPath(path, &error));
  EXPECT_EQ(error, path + ": is a directory");
  EXPECT_EQ(ReadText(path + "/inside"), "kept");
  EXPECT_EQ(dir.Entries(), std::set<std::string>{"target"});
}

// A device, FIFO or socket is never replaced: as root, `-o /dev/null` used to rename a regular
// file over /dev/null. (Checked on a FIFO of our own: a regression must not touch /dev.)
TEST(JsonIoAtomicWrite, SpecialFileTargetIsRefused) {
  const TempDir dir;
  const std::string fifo = dir.File("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  std::string error;
  EXPECT_FALSE(WriteFileAtomically(fifo, "x", &error));
  EXPECT_THAT(error, StartsWith(fifo + ": not a regular file"));
  EXPECT_FALSE(CheckOutputPath(fifo, &error));
  EXPECT_THAT(error, StartsWith(fifo + ": not a regular file"));
  struct stat status {};
  ASSERT_EQ(::stat(fifo.c_str(), &status), 0);
  EXPECT_TRUE(S_ISFIFO(status.st_mode));
  EXPECT_EQ(dir.Entries(), std::set<std::string>{"fifo"});
}

TEST(JsonIoAtomicWrite, CheckOutputPathCreatesNothing) {
  const TempDir dir;
  std::string error;
  EXPECT_TRUE(CheckOutputPath(dir.File("out.json"), &error)) << error;
  EXPECT_TRUE(dir.Entries().empty());
  WriteText(dir.File("out.json"), "old");
  EXPECT_TRUE(CheckOutputPath(dir.File("out.json"), &error)) << error;
  EXPECT_EQ(ReadText(dir.File("out.json")), "old");
  EXPECT_FALSE(CheckOutputPath(dir.File("missing/out.json"), &error));
  EXPECT_EQ(error, dir.File("missing/out.json") + ": cannot create a temporary file in " +
                       dir.File("missing/") + ": No such file or directory");
  EXPECT_FALSE(CheckOutputPath("/proc/hion_json_io_test.json", &error));
  EXPECT_EQ(dir.Entries(), std::set<std::string>{"out.json"});
}

// A writer killed between creating its temporary file and the rename leaves the temporary file;
// the next successful write of the same file removes it, but not one of a live writer.
TEST(JsonIoAtomicWrite, StaleTemporaryFilesOfDeadWritersAreRemoved) {
  const TempDir dir;
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(0);
  ASSERT_EQ(::waitpid(child, nullptr, 0), child);  // now a pid no process has
  const std::string dead = ".out.json.tmp-" + std::to_string(child) + "-3";
  const std::string live = ".out.json.tmp-1-0";  // init: alive
  const std::string other = ".other.json.tmp-" + std::to_string(child) + "-0";
  for (const std::string& name : {dead, live, other}) WriteText(dir.File(name), "partial");
  std::string error;
  ASSERT_TRUE(WriteFileAtomically(dir.File("out.json"), "new", &error)) << error;
  EXPECT_EQ(dir.Entries(), (std::set<std::string>{"out.json", live, other}));
  EXPECT_EQ(ReadText(dir.File("out.json")), "new");
}

TEST(JsonIoAtomicWrite, SamePathSeesThroughSpellings) {
  const TempDir dir;
  WriteText(dir.File("a.json"), "x");
  EXPECT_TRUE(SamePath(dir.File("a.json"), dir.File("./a.json")));
  EXPECT_TRUE(SamePath(dir.File("new.json"), dir.File("sub/../new.json")));  // neither exists
  EXPECT_FALSE(SamePath(dir.File("a.json"), dir.File("b.json")));
  ASSERT_EQ(::symlink("a.json", dir.File("link.json").c_str()), 0);
  EXPECT_TRUE(SamePath(dir.File("a.json"), dir.File("link.json")));
}

TEST(JsonIoAtomicWrite, RejectsAPathWithoutAFileName) {
  std::string error;
  EXPECT_FALSE(WriteFileAtomically("/tmp/", "x", &error));
  EXPECT_EQ(error, "/tmp/: not a file name");
}

}  // namespace
}  // namespace hion::model::format_test
