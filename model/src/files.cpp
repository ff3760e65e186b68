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
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <vector>

#include "hion/model/json_reader.h"

namespace hion::model {

namespace {

const char* FileKind(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a file";
}

std::string SizeText(std::size_t bytes) {
  if (bytes % (std::size_t{1} << 20) == 0) return std::to_string(bytes >> 20) + " MiB";
  return std::to_string(bytes) + " bytes";
}

// A path with a NUL byte names another file to the system than to the program (the system
// stops at the NUL): refused wherever a path is opened. "" when `path` has none.
std::string NulInPath(const std::string& path) {
  const std::size_t nul = path.find('\0');
  if (nul == std::string::npos) return "";
  return path.substr(0, nul) + "\\0...: a path with a NUL byte (byte " + std::to_string(nul + 1) +
         ") names no file";
}

}  // namespace

bool ReadFile(const std::string& path, std::string* contents, std::string* error,
              std::size_t max_bytes, const char* what) {
  if (const std::string nul = NulInPath(path); !nul.empty()) {
    SetError(error, nul);
    return false;
  }
  // O_NONBLOCK: opening a FIFO without a writer must not block before fstat can refuse it.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    SetError(error, path + ": cannot open: " + std::strerror(errno));
    return false;
  }
  struct stat status {};
  if (::fstat(fd, &status) != 0) {
    const int saved = errno;
    ::close(fd);
    SetError(error, path + ": cannot read: " + std::strerror(saved));
    return false;
  }
  if (S_ISDIR(status.st_mode) || !S_ISREG(status.st_mode)) {
    ::close(fd);
    SetError(error, path + (S_ISDIR(status.st_mode)
                                ? std::string(": is a directory")
                                : ": is not a regular file (" + std::string(FileKind(status.st_mode)) + ")"));
    return false;
  }
  const std::string too_large =
      path + ": is larger than " + SizeText(max_bytes) + ", the most " + what + " may be";
  if (static_cast<std::uintmax_t>(status.st_size) > max_bytes) {
    ::close(fd);
    SetError(error, too_large);
    return false;
  }
  contents->clear();
  contents->reserve(static_cast<std::size_t>(status.st_size));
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
    if (contents->size() + static_cast<std::size_t>(got) > max_bytes) {  // grew while read
      ::close(fd);
      contents->clear();
      SetError(error, too_large);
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
  if (const std::string nul = NulInPath(path); !nul.empty()) {
    SetError(error, nul);
    return false;
  }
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
// before their rename (".BASE.tmp-PID-N", and ".BASE.old-PID-N" kept during a set's renames,
// whose process no longer exists). Best effort.
void RemoveStaleTemporaries(const std::string& prefix, const std::string& base,
                            const std::string& directory) {
  DIR* dir = ::opendir(directory.c_str());
  if (dir == nullptr) return;
  const std::string start = "." + base + ".tmp-", kept = "." + base + ".old-";
  std::vector<std::string> stale;
  while (const dirent* entry = ::readdir(dir)) {
    const std::string name = entry->d_name;
    if (name.compare(0, start.size(), start) != 0 && name.compare(0, kept.size(), kept) != 0)
      continue;
    const std::string rest = name.substr(start.size());  // PID-N (".old-" is as long)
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

int CreateTemporary(const std::string& prefix, const std::string& base, const char* kind,
                    std::string* temp);

}  // namespace

bool CheckOutputPath(const std::string& path, std::string* error) {
  std::string prefix, base, directory;
  if (!SplitOutputPath(path, &prefix, &base, &directory, error)) return false;
  // The probe is the temporary file WriteFileAtomically() would create, so the answer is the
  // file system's own (also for root, read-only mounts and /proc), not a guess from the mode.
  std::string probe;
  const int fd = CreateTemporary(prefix, base, ".tmp-", &probe);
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

namespace {

// A file of WriteFilesAtomically() on its way: its temporary file is complete and synced.
struct PendingFile {
  std::string path, prefix, base, directory, temp;
  std::string backup;  // a hard link to the file it replaces, while the set is renamed
};

// Creates the temporary file of `path` next to it, exclusively, under a name no other file has;
// -1 with errno set when none can be created.
int CreateTemporary(const std::string& prefix, const std::string& base, const char* kind,
                    std::string* temp) {
  // Same directory, so the rename cannot cross file systems; hidden, and named after the target
  // and this process so a leftover is recognisable; O_EXCL | O_NOFOLLOW so that nothing planted
  // under the name (a file, a symbolic link to one) is ever opened: the next name is tried.
  static std::atomic<unsigned> counter{0};
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    *temp = prefix + "." + base + kind + std::to_string(::getpid()) + "-" +
            std::to_string(counter++);
    fd = ::open(temp->c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  return fd;
}

// Writes `contents` to a new temporary file for `path`, with the permission bits of the file
// it will replace, and syncs it. On failure the temporary file is removed.
bool WriteTemporary(const std::string& path, const std::string& contents, PendingFile* out,
                    std::string* error) {
  PendingFile& p = *out;
  p.path = path;
  if (!SplitOutputPath(path, &p.prefix, &p.base, &p.directory, error)) return false;
  const auto fail = [&](const std::string& what, int errno_value) {
    SetError(error, path + ": " + what + ": " + std::strerror(errno_value));
    return false;
  };
  int fd = CreateTemporary(p.prefix, p.base, ".tmp-", &p.temp);
  if (fd < 0) return fail("cannot create a temporary file in " + p.directory, errno);

  const auto discard = [&](const std::string& what) {
    const int saved = errno;
    if (fd >= 0) ::close(fd);
    ::unlink(p.temp.c_str());
    return fail(what, saved);
  };
  // A file of this user's keeps the permissions they gave it (not set-id bits: a tool's output
  // is no program). Anything else at the name — a link (lstat: never followed), another user's
  // file planted in a shared directory — lends nothing: the new file has 0666 minus the umask,
  // as open() made it, and this process's owner.
  struct stat old {};
  if (::lstat(path.c_str(), &old) == 0 && S_ISREG(old.st_mode) && old.st_uid == ::geteuid() &&
      ::fchmod(fd, old.st_mode & 0777) != 0)
    return discard("cannot set the mode of " + p.temp);
  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      return discard("cannot write " + p.temp);
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
  if (::fsync(fd) != 0) return discard("cannot sync " + p.temp);
  const int closed = ::close(fd);
  fd = -1;
  if (closed != 0) return discard("cannot close " + p.temp);
  return true;
}

// Puts back what the renames of pending[0, renamed) replaced and removes every temporary file
// and backup: the state before WriteFilesAtomically().
void RollBack(std::vector<PendingFile>* pending, std::size_t renamed) {
  for (std::size_t i = 0; i < pending->size(); ++i) {
    PendingFile& p = (*pending)[i];
    if (i < renamed) {
      if (!p.backup.empty()) {
        ::rename(p.backup.c_str(), p.path.c_str());
      } else {
        ::unlink(p.path.c_str());
      }
    } else {
      ::unlink(p.temp.c_str());
      if (!p.backup.empty()) ::unlink(p.backup.c_str());
    }
  }
}

}  // namespace

bool WriteFilesAtomically(const std::vector<FileToWrite>& files, std::string* error) {
  std::vector<PendingFile> pending(files.size());
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (!WriteTemporary(files[i].path, files[i].contents, &pending[i], error)) {
      pending.resize(i);  // pending[i] has removed its own temporary file
      RollBack(&pending, 0);
      return false;
    }
  }
  // With more than one file, a rename that fails after others succeeded must be undone: keep
  // each file about to be replaced as a hard link until all are in place.
  if (pending.size() > 1) {
    for (PendingFile& p : pending) {
      struct stat status {};
      if (::lstat(p.path.c_str(), &status) != 0) continue;  // nothing to keep
      std::string backup;
      const int fd = CreateTemporary(p.prefix, p.base, ".old-", &backup);
      const int saved = errno;
      if (fd >= 0) {
        ::close(fd);
        ::unlink(backup.c_str());  // the name is ours now; link() needs it free
      }
      if (fd < 0 || ::link(p.path.c_str(), backup.c_str()) != 0) {
        const int why = fd < 0 ? saved : errno;
        RollBack(&pending, 0);
        SetError(error, p.path + ": cannot keep the file being replaced until the other outputs "
                                 "are written: " + std::strerror(why));
        return false;
      }
      p.backup = backup;
    }
  }
  for (std::size_t i = 0; i < pending.size(); ++i) {
    if (::rename(pending[i].temp.c_str(), pending[i].path.c_str()) != 0) {
      const int saved = errno;
      const std::string what = pending[i].temp;
      RollBack(&pending, i);
      SetError(error, pending[i].path + ": cannot rename " + what + ": " + std::strerror(saved));
      return false;
    }
  }
  for (const PendingFile& p : pending) {
    if (!p.backup.empty()) ::unlink(p.backup.c_str());
    RemoveStaleTemporaries(p.prefix, p.base, p.directory);
  }
  // Makes the renames durable. Best effort: the new files are complete and in place, and some
  // file systems cannot sync a directory.
  std::vector<std::string> synced;
  for (const PendingFile& p : pending) {
    if (std::find(synced.begin(), synced.end(), p.directory) != synced.end()) continue;
    synced.push_back(p.directory);
    const int directory_fd = ::open(p.directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (directory_fd >= 0) {
      (void)::fsync(directory_fd);
      ::close(directory_fd);
    }
  }
  return true;
}

bool WriteFileAtomically(const std::string& path, const std::string& contents, std::string* error) {
  return WriteFilesAtomically({FileToWrite{path, contents}}, error);
}

std::string ExecutableDirectory() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

}  // namespace hion::model
