// Hion model — reading and atomically writing files (hion/model/files.h).
#include "hion/model/files.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <limits>
#include <vector>

#include "hion/model/json_reader.h"

namespace hion::model {

bool ReadFile(const std::string& path, std::string* contents, std::string* error) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    SetError(error, path + ": cannot open: " + std::strerror(errno));
    return false;
  }
  struct stat status {};
  if (::fstat(fd, &status) == 0 && S_ISDIR(status.st_mode)) {
    ::close(fd);
    SetError(error, path + ": is a directory");
    return false;
  }
  contents->clear();
  char buffer[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got == 0) break;
    if (got < 0) {
      if (errno == EINTR) continue;
      const int saved = errno;
      ::close(fd);
      SetError(error, path + ": cannot read: " + std::strerror(saved));
      return false;
    }
    contents->append(buffer, static_cast<std::size_t>(got));
  }
  ::close(fd);
  return true;
}

namespace {

// Splits `path` for WriteFileAtomically(): the directory part with its slash ("" for none), the
// file name, the directory to open. False (with a message) when the path names no file or names
// something a rename must not replace: a directory (the rename would fail half way, after the
// work), a device, FIFO or socket (as root, `-o /dev/null` would replace /dev/null).
bool SplitOutputPath(const std::string& path, std::string* prefix, std::string* base,
                     std::string* directory, std::string* error) {
  const std::size_t slash = path.find_last_of('/');
  *prefix = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  *base = path.substr(prefix->size());
  *directory = prefix->empty() ? "." : *prefix;
  if (base->empty() || *base == "." || *base == "..") {
    SetError(error, path + ": not a file name");
    return false;
  }
  struct stat status {};
  if (::stat(path.c_str(), &status) == 0) {
    if (S_ISDIR(status.st_mode)) {
      SetError(error, path + ": is a directory");
      return false;
    }
    if (!S_ISREG(status.st_mode)) {
      SetError(error, path + ": not a regular file (a device, FIFO or socket is never replaced)");
      return false;
    }
  }
  return true;
}

// Removes the temporary files of earlier writers of `base` in `directory` that were killed
// before their rename (".BASE.tmp-PID-N" whose process no longer exists). Best effort.
void RemoveStaleTemporaries(const std::string& prefix, const std::string& base,
                            const std::string& directory) {
  DIR* dir = ::opendir(directory.c_str());
  if (dir == nullptr) return;
  const std::string start = "." + base + ".tmp-";
  std::vector<std::string> stale;
  while (const dirent* entry = ::readdir(dir)) {
    const std::string name = entry->d_name;
    if (name.compare(0, start.size(), start) != 0) continue;
    const std::string rest = name.substr(start.size());  // PID-N
    const std::size_t dash = rest.find('-');
    const auto digits = [](const std::string& s) {
      return !s.empty() && s.size() <= 18 &&
             std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
    };
    if (dash == std::string::npos || !digits(rest.substr(0, dash)) || !digits(rest.substr(dash + 1)))
      continue;
    const long long pid = std::stoll(rest.substr(0, dash));
    if (pid <= 0 || pid == ::getpid() || pid > std::numeric_limits<pid_t>::max()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) stale.push_back(prefix + name);
  }
  ::closedir(dir);
  for (const std::string& file : stale) ::unlink(file.c_str());
}

}  // namespace

bool CheckOutputPath(const std::string& path, std::string* error) {
  std::string prefix, base, directory;
  if (!SplitOutputPath(path, &prefix, &base, &directory, error)) return false;
  // The probe is the temporary file WriteFileAtomically() would create, so the answer is the
  // file system's own (also for root, read-only mounts and /proc), not a guess from the mode.
  static std::atomic<unsigned> counter{0};
  std::string probe;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    probe = prefix + "." + base + ".tmp-" + std::to_string(::getpid()) + "-" +
            std::to_string(counter++);
    fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) {
    SetError(error, path + ": cannot create a temporary file in " + directory + ": " +
                        std::strerror(errno));
    return false;
  }
  ::close(fd);
  ::unlink(probe.c_str());
  return true;
}

bool SamePath(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0) {
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  }
  std::error_code ea, eb;
  const std::filesystem::path ca = std::filesystem::weakly_canonical(a, ea);
  const std::filesystem::path cb = std::filesystem::weakly_canonical(b, eb);
  return !ea && !eb ? ca == cb : a == b;
}

bool WriteFileAtomically(const std::string& path, const std::string& contents, std::string* error) {
  std::string prefix, base, directory;
  if (!SplitOutputPath(path, &prefix, &base, &directory, error)) return false;
  const auto fail = [&](const std::string& what, int errno_value) {
    SetError(error, path + ": " + what + ": " + std::strerror(errno_value));
    return false;
  };

  // Same directory, so the rename cannot cross file systems; hidden, and named after the target
  // and this process so a leftover is recognisable; O_EXCL so two writers never share one.
  static std::atomic<unsigned> counter{0};
  std::string temp;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    temp = prefix + "." + base + ".tmp-" + std::to_string(::getpid()) + "-" +
           std::to_string(counter++);
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) return fail("cannot create a temporary file in " + directory, errno);

  const auto discard = [&](const std::string& what) {
    const int saved = errno;
    if (fd >= 0) ::close(fd);
    ::unlink(temp.c_str());
    return fail(what, saved);
  };
  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      return discard("cannot write " + temp);
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
  if (::fsync(fd) != 0) return discard("cannot sync " + temp);
  const int closed = ::close(fd);
  fd = -1;
  if (closed != 0) return discard("cannot close " + temp);
  if (::rename(temp.c_str(), path.c_str()) != 0) return discard("cannot rename " + temp);
  RemoveStaleTemporaries(prefix, base, directory);

  // Makes the rename itself durable. Best effort: the new file is complete and in place, and
  // some file systems cannot sync a directory.
  const int directory_fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (directory_fd >= 0) {
    (void)::fsync(directory_fd);
    ::close(directory_fd);
  }
  return true;
}

}  // namespace hion::model
