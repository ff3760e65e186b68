// fuzz_regressions: replays inputs through the fuzz targets without libFuzzer, with the regular
// compiler (and, under HION_SANITIZE, the sanitizers). CTest runs it on the seed corpus and on
// every saved crash input (fuzz/CMakeLists.txt), so a fixed finding stays fixed.
//
//   fuzz_regressions TARGET PATH...
//
// TARGET is weights, config, codegen, scenario, pinc or controller (the fuzz_<TARGET> sources, compiled in with their entry
// renamed). Each PATH is a file or a directory, whose regular files are replayed in name order
// (dot files and README.md skipped); a directory that does not exist counts as empty, since a
// target without findings has no regressions/<target>/. An invariant violation or a sanitizer
// report aborts, naming the input first; exit 0 after the last input, 2 on a usage error.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <vector>

extern "C" int HionFuzzWeights(const std::uint8_t* data, std::size_t size);
extern "C" int HionFuzzConfig(const std::uint8_t* data, std::size_t size);
extern "C" int HionFuzzCodegen(const std::uint8_t* data, std::size_t size);
extern "C" int HionFuzzScenario(const std::uint8_t* data, std::size_t size);
extern "C" int HionFuzzPinc(const std::uint8_t* data, std::size_t size);
extern "C" int HionFuzzController(const std::uint8_t* data, std::size_t size);

namespace {

using Entry = int (*)(const std::uint8_t*, std::size_t);

struct Target {
  const char* name;
  Entry entry;
};

const Target kTargets[] = {
    {"weights", HionFuzzWeights},
    {"config", HionFuzzConfig},
    {"codegen", HionFuzzCodegen},
    {"scenario", HionFuzzScenario},
    {"pinc", HionFuzzPinc},
    {"controller", HionFuzzController},
};

bool Replay(Entry entry, const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "fuzz_regressions: cannot read %s\n", file.c_str());
    return false;
  }
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::fprintf(stderr, "  %s (%zu bytes)\n", file.c_str(), bytes.size());
  std::fflush(stderr);  // named before it runs: an abort below shows which input it was
  // A copy of exactly the input's size, as libFuzzer passes it, so ASan sees reads past the end.
  std::vector<std::uint8_t> data(bytes.begin(), bytes.end());
  entry(data.empty() ? nullptr : data.data(), data.size());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: fuzz_regressions weights|config|codegen|scenario|pinc|controller PATH...\n");
    return 2;
  }
  Entry entry = nullptr;
  for (const Target& t : kTargets) {
    if (std::strcmp(argv[1], t.name) == 0) entry = t.entry;
  }
  if (entry == nullptr) {
    std::fprintf(stderr, "fuzz_regressions: unknown target '%s'\n", argv[1]);
    return 2;
  }
  int replayed = 0;
  bool ok = true;
  for (int i = 2; i < argc; ++i) {
    const std::filesystem::path path(argv[i]);
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
      std::fprintf(stderr, "%s: absent, nothing to replay\n", path.c_str());
      continue;
    }
    std::vector<std::filesystem::path> files;
    if (std::filesystem::is_directory(path, ec)) {
      for (const auto& item : std::filesystem::directory_iterator(path)) {
        const std::string name = item.path().filename().string();
        if (item.is_regular_file() && name[0] != '.' && name != "README.md")
          files.push_back(item.path());
      }
      std::sort(files.begin(), files.end());
    } else {
      files.push_back(path);
    }
    std::fprintf(stderr, "%s: %zu inputs\n", path.c_str(), files.size());
    for (const auto& file : files) {
      ok = Replay(entry, file) && ok;
      ++replayed;
    }
  }
  std::printf("fuzz_regressions %s: %d inputs replayed%s\n", argv[1], replayed,
              ok ? ", no invariant violated" : "; some could not be read");
  return ok ? 0 : 1;
}
