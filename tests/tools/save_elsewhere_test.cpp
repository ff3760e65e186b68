// hion::cli::SaveElsewhere (issue #14 class 6): where a finished result goes when its output
// cannot be written — $TMPDIR, then /tmp, then the current directory, under a name that
// carries the tool and the process — and what the message says. The `save` here records the
// paths it is given instead of writing, and fails where the test says; the last test saves for
// real, through the tools' writer, over what another user planted at the name (issue #27).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include "hion/cli/cli.h"
#include "hion/model/files.h"

namespace {

TEST(SaveElsewhere, TriesTmpdirThenTmpThenHereAndSaysWhereAndHow) {
  ASSERT_EQ(::setenv("TMPDIR", "/nonexistent-tmpdir", 1), 0);
  std::vector<std::string> tried;
  const std::string name = "hion-x-" + std::to_string(::getpid()) + "-out.json";
  std::string sentence;
  EXPECT_TRUE(hion::cli::SaveElsewhere(
      "hion-x", "some/dir/out.json",
      [&](const std::string& path, std::string* error) {
        tried.push_back(path);
        *error = path + ": cannot write";
        return path.rfind("/tmp/", 0) == 0;  // only /tmp takes it
      },
      &sentence));
  EXPECT_EQ(tried, (std::vector<std::string>{"/nonexistent-tmpdir/" + name, "/tmp/" + name}));
  EXPECT_EQ(sentence, "the result was saved to /tmp/" + name + " instead: `mv /tmp/" + name +
                          " some/dir/out.json` puts it where it was asked for");
}

TEST(SaveElsewhere, SaysWhatEachPlaceSaidWhenNoneTakesIt) {
  ASSERT_EQ(::unsetenv("TMPDIR"), 0);
  int calls = 0;
  std::string sentence;
  EXPECT_FALSE(hion::cli::SaveElsewhere(
      "hion-x", "out.json",
      [&](const std::string& path, std::string* error) {
        ++calls;
        *error = path + ": No space left on device";
        return false;
      },
      &sentence));
  EXPECT_EQ(calls, 2);  // /tmp and the current directory
  const std::string name = "hion-x-" + std::to_string(::getpid()) + "-out.json";
  EXPECT_EQ(sentence, "the result could not be saved anywhere either (/tmp/" + name +
                          ": No space left on device; ./" + name + ": No space left on device)");
}

// The saved-elsewhere name is predictable (tool, PID, name), so another user may plant a file
// or a link there in a shared $TMPDIR. The result is a new file of this user's with the umask's
// mode: a planted 0666 file once made root's saved weights world-writable (the writer took the
// mode of what it found, following links).
TEST(SaveElsewhere, WhatIsPlantedAtTheNameLendsNoMode) {
  char directory[] = "/tmp/hion-save-elsewhere-XXXXXX";
  ASSERT_NE(::mkdtemp(directory), nullptr);
  ASSERT_EQ(::setenv("TMPDIR", directory, 1), 0);
  const std::string name = "hion-x-" + std::to_string(::getpid()) + "-out.json";
  const std::string planted = std::string(directory) + "/" + name;
  const std::string target = std::string(directory) + "/target";
  std::ofstream(target) << "planted";
  ASSERT_EQ(::chmod(target.c_str(), 0666), 0);
  if (::geteuid() == 0) {  // another user's file at the name
    ASSERT_EQ(::rename(target.c_str(), planted.c_str()), 0);
    ASSERT_EQ(::chown(planted.c_str(), 65534, 65534), 0);
  } else {  // a link to a file every user may write
    ASSERT_EQ(::symlink(target.c_str(), planted.c_str()), 0);
  }
  const mode_t mask = ::umask(022);
  std::string sentence;
  EXPECT_TRUE(hion::cli::SaveElsewhere(
      "hion-x", "missing/out.json",
      [](const std::string& path, std::string* error) {
        return hion::model::WriteFileAtomically(path, "the result", error);
      },
      &sentence))
      << sentence;
  ::umask(mask);
  struct stat saved {};
  ASSERT_EQ(::lstat(planted.c_str(), &saved), 0);
  EXPECT_TRUE(S_ISREG(saved.st_mode));
  EXPECT_EQ(saved.st_mode & 07777, 0644u);
  EXPECT_EQ(saved.st_uid, ::geteuid());
  std::ifstream in(planted);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "the result");
  ::unlink(planted.c_str());
  ::unlink(target.c_str());
  ::rmdir(directory);
}

}  // namespace
