// Hion benchmarks — the command-line lists of the bench tools.
#ifndef HION_BENCH_ARGUMENTS_H_
#define HION_BENCH_ARGUMENTS_H_

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace hion::bench {

/// The positive integers of a comma-separated list ("16,20,32"); other items are skipped.
inline std::vector<int> ParseList(const std::string& s) {
  std::vector<int> v;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    const int x = std::atoi(item.c_str());
    if (x > 0) v.push_back(x);
  }
  return v;
}

}  // namespace hion::bench

#endif  // HION_BENCH_ARGUMENTS_H_
