// Hion benchmarks — what the bench tools' command lines share (hion::cli handlers).
#ifndef HION_BENCH_ARGUMENTS_H_
#define HION_BENCH_ARGUMENTS_H_

#include <sstream>
#include <string>
#include <vector>

#include "hion/cli/cli.h"

namespace hion::bench {

/// A hion::cli handler for a comma-separated list of integers in [lo, hi] ("16,20,32"): every
/// item must be one, else the usage error names the flag and the item.
inline cli::ValueHandler IntegerList(long long lo, long long hi, std::vector<int>* target) {
  return [=](const std::string& flag, const std::string& value, std::string* error) {
    std::vector<int> list;
    std::stringstream in(value);
    std::string item;
    while (std::getline(in, item, ',')) {
      long long x = 0;
      if (!cli::ParseInteger(item, lo, hi, &x)) {
        *error = flag + ": expected integers in [" + std::to_string(lo) + ", " +
                 std::to_string(hi) + "] separated by commas; found '" + item + "'";
        return false;
      }
      list.push_back(static_cast<int>(x));
    }
    if (list.empty()) {
      *error = flag + ": expected a list of integers, found none";
      return false;
    }
    *target = list;
    return true;
  };
}

/// The default weights for a tool's --weights: the value found, or a note that none was.
inline std::string WeightsDefaultText(const std::string& found) {
  return found.empty() ? "weights/vdp-compare.json above this executable: not found, give it"
                       : found;
}

}  // namespace hion::bench

#endif  // HION_BENCH_ARGUMENTS_H_
