// Hion model — where a tool finds what Hion ships (hion/model/shipped_files.h).
#include "hion/model/shipped_files.h"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <system_error>
#include <vector>

#include "hion/model/files.h"

namespace hion::model {

namespace fs = std::filesystem;

namespace {

// "" when `path` (no links in it) is one no other user controls, else why not.
std::string Untrusted(const fs::path& path) {
  struct stat status {};
  if (::stat(path.c_str(), &status) != 0) return path.string() + " cannot be examined";
  const uid_t me = ::geteuid();
  if (status.st_uid != me && status.st_uid != 0)
    return path.string() + " is owned by uid " + std::to_string(status.st_uid) +
           ", not by this user (uid " + std::to_string(me) + ") or root";
  const bool sticky_directory = S_ISDIR(status.st_mode) && (status.st_mode & S_ISVTX) != 0;
  if ((status.st_mode & S_IWOTH) != 0 && !sticky_directory)
    return path.string() + " may be written by every user";
  return "";
}

// `base`/`relative` without "." or ".." components or a trailing separator.
fs::path Normal(const fs::path& base, const std::string& relative) {
  fs::path p = (base / relative).lexically_normal();
  if (!p.has_filename() && p.has_relative_path()) p = p.parent_path();
  return p;
}

}  // namespace

ShippedDirectory FindShippedDirectory(const RecordedLocations& recorded,
                                      const std::string& executable_directory) {
  if (executable_directory.empty()) return {};
  std::error_code ec;
  const fs::path base(executable_directory);
  if (!recorded.install_data.empty()) {
    const fs::path install = Normal(base, recorded.install_data);
    if (fs::is_directory(install, ec)) return {install.string(), true};
  }
  if (!recorded.source_tree.empty()) {
    const fs::path source = Normal(base, recorded.source_tree);
    if (fs::is_directory(source, ec)) return {source.string(), false};
  }
  return {};
}

std::string FindTrustedFile(const std::string& directory, const std::string& relative,
                            std::string* why) {
  why->clear();
  if (directory.empty() || relative.empty()) return "";
  std::error_code ec;
  const fs::path candidate = (fs::path(directory) / relative).lexically_normal();
  if (!fs::is_regular_file(candidate, ec)) return "";
  const fs::path root = fs::canonical(directory, ec);
  if (ec) return "";
  const fs::path file = fs::canonical(candidate, ec);
  if (ec) return "";
  // The file, then its directories up to the root (or up to / when a link leads out of it).
  std::vector<fs::path> checked = {file};
  for (fs::path dir = file.parent_path();; dir = dir.parent_path()) {
    checked.push_back(dir);
    if (dir == root || dir == dir.parent_path()) break;
  }
  if (checked.back() != root) checked.push_back(root);
  for (const fs::path& p : checked) {
    if (std::string problem = Untrusted(p); !problem.empty()) {
      *why = candidate.string() + " is not used: " + problem +
             " (another user could have put anything there)";
      return "";
    }
  }
  return candidate.string();
}

std::string FindShippedFile(const RecordedLocations& recorded, const std::string& relative,
                            const std::string& installed, std::string* why) {
  why->clear();
  const ShippedDirectory shipped = FindShippedDirectory(recorded, ExecutableDirectory());
  const std::string& name = shipped.install ? installed : relative;
  if (shipped.path.empty() || name.empty()) return "";
  return FindTrustedFile(shipped.path, name, why);
}

}  // namespace hion::model
