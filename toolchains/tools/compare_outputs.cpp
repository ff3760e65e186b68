// Hion — compares the outputs of two builds of the same program (host vs firmware under QEMU).
//
//   hion_compare_outputs [--rtol R] [--atol A] [--quiet] EXPECTED ACTUAL
//
// Both files are read line by line; empty lines and lines starting with '#' are skipped (costs,
// stack figures and other target-specific remarks go there). The remaining lines must pair up:
// same count, same whitespace-separated tokens, where two tokens that both parse completely as
// numbers (strtod: decimal, exponent, hex floats, inf, nan) match when
//   |a - b| <= atol + rtol * max(|a|, |b|)      (NaN matches NaN, inf matches the same inf)
// and any other tokens must be equal. Prints the largest absolute and relative differences.
// Exit status: 0 all match, 1 a mismatch, 2 usage or I/O error.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Line {
  int number;  // 1-based, in its file
  std::vector<std::string> tokens;
};

bool ReadLines(const char* path, std::vector<Line>* lines) {
  std::ifstream in(path);
  if (!in) {
    std::cerr << "hion_compare_outputs: cannot read " << path << ": " << std::strerror(errno)
              << "\n";
    return false;
  }
  std::string text;
  int number = 0;
  while (std::getline(in, text)) {
    ++number;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    const auto first = text.find_first_not_of(" \t");
    if (first == std::string::npos || text[first] == '#') continue;
    Line line{number, {}};
    std::istringstream words(text);
    std::string word;
    while (words >> word) line.tokens.push_back(word);
    lines->push_back(line);
  }
  return true;
}

bool ParseNumber(const std::string& s, double* value) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *value = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

double ParseTolerance(const char* flag, const char* text) {
  double v = 0;
  if (text == nullptr || !ParseNumber(text, &v) || !(v >= 0) || std::isinf(v)) {
    std::cerr << "hion_compare_outputs: " << flag << " needs a finite number >= 0\n";
    std::exit(2);
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  double rtol = 1e-4, atol = 1e-6;
  bool quiet = false;
  std::vector<const char*> files;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--rtol") == 0) {
      rtol = ParseTolerance("--rtol", i + 1 < argc ? argv[++i] : nullptr);
    } else if (std::strcmp(argv[i], "--atol") == 0) {
      atol = ParseTolerance("--atol", i + 1 < argc ? argv[++i] : nullptr);
    } else if (std::strcmp(argv[i], "--quiet") == 0) {
      quiet = true;
    } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
      std::cerr << "hion_compare_outputs: unknown option " << argv[i] << "\n";
      return 2;
    } else {
      files.push_back(argv[i]);
    }
  }
  if (files.size() != 2) {
    std::cerr << "usage: hion_compare_outputs [--rtol R] [--atol A] [--quiet] EXPECTED ACTUAL\n";
    return 2;
  }
  std::vector<Line> expected, actual;
  if (!ReadLines(files[0], &expected) || !ReadLines(files[1], &actual)) return 2;

  int mismatches = 0;
  auto report = [&](const Line& a, const Line& b, const std::string& why) {
    if (++mismatches <= 20) {
      std::cerr << "mismatch: " << files[0] << ":" << a.number << " vs " << files[1] << ":"
                << b.number << ": " << why << "\n";
    }
  };
  if (expected.size() != actual.size()) {
    std::cerr << "mismatch: " << expected.size() << " compared lines in " << files[0] << " but "
              << actual.size() << " in " << files[1] << "\n";
    ++mismatches;
  }
  long numbers = 0;
  double max_abs = 0, max_rel = 0;
  std::string max_rel_where = "-";
  const std::size_t n = std::min(expected.size(), actual.size());
  for (std::size_t i = 0; i < n; ++i) {
    const Line& a = expected[i];
    const Line& b = actual[i];
    if (a.tokens.size() != b.tokens.size()) {
      report(a, b, "different number of fields");
      continue;
    }
    for (std::size_t k = 0; k < a.tokens.size(); ++k) {
      double x = 0, y = 0;
      if (ParseNumber(a.tokens[k], &x) && ParseNumber(b.tokens[k], &y)) {
        ++numbers;
        if (std::isnan(x) || std::isnan(y) || std::isinf(x) || std::isinf(y)) {
          const bool same = (std::isnan(x) && std::isnan(y)) || x == y;
          if (!same) report(a, b, a.tokens[k] + " vs " + b.tokens[k]);
          continue;
        }
        const double diff = std::fabs(x - y);
        const double scale = std::fmax(std::fabs(x), std::fabs(y));
        max_abs = std::fmax(max_abs, diff);
        if (scale > atol && diff / scale > max_rel) {
          max_rel = diff / scale;
          max_rel_where = a.tokens[0] + " (line " + std::to_string(a.number) + ")";
        }
        if (!(diff <= atol + rtol * scale)) {
          std::ostringstream why;
          why.precision(9);
          why << (a.tokens.empty() ? "" : a.tokens[0]) << ": " << a.tokens[k] << " vs "
              << b.tokens[k] << " (|diff| " << diff << ", relative " << diff / scale << ")";
          report(a, b, why.str());
        }
      } else if (a.tokens[k] != b.tokens[k]) {
        report(a, b, "'" + a.tokens[k] + "' vs '" + b.tokens[k] + "'");
      }
    }
  }
  if (!quiet || mismatches != 0) {
    std::printf("hion_compare_outputs: %zu lines, %ld numbers; max |diff| %.3g; max relative "
                "difference %.3g at %s; tolerance atol %.3g + rtol %.3g: %s\n",
                n, numbers, max_abs, max_rel, max_rel_where.c_str(), atol, rtol,
                mismatches == 0 ? "match" : "MISMATCH");
  }
  if (mismatches > 20) std::cerr << "(" << mismatches - 20 << " more mismatches)\n";
  return mismatches == 0 ? 0 : 1;
}
