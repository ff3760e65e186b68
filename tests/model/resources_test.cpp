// Resources checked before work (hion/model/resources.h, issue #14 class 4): the memory limit
// seen through `ulimit -v`, and a JSON document refused before its tree is built when the tree
// would not fit — instead of std::bad_alloc half way. The limits are set in a forked child, so
// that the test binary keeps its own.
#include <gtest/gtest.h>

#include <string>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "hion/model/json_text.h"
#include "hion/model/resources.h"

namespace hion::model {
namespace {

// AddressSanitizer reserves terabytes of address space for its shadow memory, so an address-
// space limit makes its allocator fail: these tests are skipped under it (the rejected cases
// that need a limit are skipped there too).
#if defined(__SANITIZE_ADDRESS__)
#define HION_SKIP_UNDER_ASAN() GTEST_SKIP() << "an address-space limit and ASan do not mix"
#else
#define HION_SKIP_UNDER_ASAN() (void)0
#endif

/// Runs `body` in a child whose address space is limited to `bytes`; its exit status.
template <class Body>
int InChildWithAddressSpace(rlim_t bytes, Body body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    struct rlimit limit {bytes, bytes};
    if (::setrlimit(RLIMIT_AS, &limit) != 0) ::_exit(90);
    ::_exit(body());
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 100 + WTERMSIG(status);
}

TEST(ResourcesTest, MoreThanPhysicalMemoryIsRefusedWithTheLimitNamed) {
  std::string error;
  EXPECT_TRUE(CheckMemory(1e6, "a small job", &error));
  EXPECT_FALSE(CheckMemory(1e18, "a huge job", &error));
  EXPECT_EQ(error.rfind("a huge job needs about 1e+09 GB of memory, more than the ", 0), 0u) << error;
}

TEST(ResourcesTest, TheAddressSpaceLimitIsTheLimit) {
  HION_SKIP_UNDER_ASAN();
  const int status = InChildWithAddressSpace(rlim_t{512} << 20, [] {
    if (!(MemoryLimitBytes() <= 512.0 * (1 << 20))) return 1;
    std::string error;
    if (CheckMemory(600e6, "the job", &error)) return 2;
    if (error != "the job needs about 600 MB of memory, more than the 537 MB this process may use "
                 "(ulimit -v)")
      return 3;
    return 0;
  });
  EXPECT_EQ(status, 0);
}

// 12 MB of empty objects is a 400 MB tree by the estimate (nlohmann: ~100 bytes an object):
// under a 256 MB address space ParseJsonText refuses it with a message before parsing; the
// same process parses a small document fine.
TEST(ResourcesTest, ADocumentWhoseTreeWouldNotFitIsRefusedBeforeParsing) {
  HION_SKIP_UNDER_ASAN();
  std::string many_objects = "[";
  for (int i = 0; i < 4'000'000; ++i) many_objects += i ? ",{}" : "{}";
  many_objects += "]";
  EXPECT_GT(EstimateParseBytes(many_objects), 400e6);
  const int status = InChildWithAddressSpace(rlim_t{256} << 20, [&] {
    nlohmann::json j;
    std::string error;
    if (ParseJsonText(many_objects, &j, &error)) return 1;
    if (error.rfind("(top level): reading this 12 MB document needs about ", 0) != 0) return 2;
    if (error.find("this process may use (ulimit -v)") == std::string::npos) return 3;
    if (!ParseJsonText("[1, 2, {\"a\": [3]}]", &j, &error)) return 4;
    return 0;
  });
  EXPECT_EQ(status, 0);
}

TEST(ResourcesTest, TheEstimateCountsValuesOutsideStringsOnly) {
  const double plain = EstimateParseBytes("[1,2,3]");
  EXPECT_DOUBLE_EQ(plain, 7 + 40.0 * 3 + 80.0);
  // Commas, brackets and braces inside a string are text, not values.
  EXPECT_DOUBLE_EQ(EstimateParseBytes("[\"a,[{\\\",\"]"), 11 + 40.0 + 80.0);
}

}  // namespace
}  // namespace hion::model
