// Hion model — resource limits. See resources.h.
#include "hion/model/resources.h"

#include <cstdio>
#include <limits>

#include <sys/resource.h>
#include <unistd.h>

namespace hion::model {
namespace {

struct Limit {
  double bytes;
  const char* source;
};

Limit LeastLimit() {
  Limit least{std::numeric_limits<double>::infinity(), ""};
  const long pages = ::sysconf(_SC_PHYS_PAGES), page_size = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && page_size > 0) least = {double(pages) * double(page_size), "physical memory"};
  const auto soft = [&](int resource, const char* source) {
    struct rlimit limit {};
    if (::getrlimit(resource, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY &&
        double(limit.rlim_cur) < least.bytes)
      least = {double(limit.rlim_cur), source};
  };
  soft(RLIMIT_AS, "ulimit -v");
  soft(RLIMIT_DATA, "ulimit -d");
  return least;
}

}  // namespace

double MemoryLimitBytes() { return LeastLimit().bytes; }

std::string MemoryText(double bytes) {
  char buffer[32];
  if (bytes >= 1e9) std::snprintf(buffer, sizeof buffer, "%.3g GB", bytes / 1e9);
  else std::snprintf(buffer, sizeof buffer, "%.3g MB", bytes / 1e6);
  return buffer;
}

bool CheckMemory(double bytes, const std::string& work, std::string* error) {
  const Limit limit = LeastLimit();
  if (!(bytes > limit.bytes)) return true;
  if (error != nullptr)
    *error = work + " needs about " + MemoryText(bytes) + " of memory, more than the " +
             MemoryText(limit.bytes) + " this process may use (" + limit.source + ")";
  return false;
}

}  // namespace hion::model
