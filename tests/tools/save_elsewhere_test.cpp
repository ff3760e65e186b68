// hion::cli::SaveElsewhere (issue #14 class 6): where a finished result goes when its output
// cannot be written — $TMPDIR, then /tmp, then the current directory, under a name that
// carries the tool and the process — and what the message says. The `save` here records the
// paths it is given instead of writing, and fails where the test says.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include <unistd.h>

#include "hion/cli/cli.h"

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

}  // namespace
