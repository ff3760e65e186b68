// Hion model — reading files whole and replacing them atomically, for every tool that reads or
// writes a Hion file. Host (POSIX) only. No function throws but with std::bad_alloc; each
// returns false with a message starting with the path in `error`, which may be null.
#ifndef HION_MODEL_FILES_H_
#define HION_MODEL_FILES_H_

#include <cstddef>
#include <string>
#include <vector>

namespace hion::model {

/// The largest input any Hion reader takes: 64 MiB, a thousand times a shipped weights file
/// (~60 KB at width 20; ~0.3 MB at width 48). The readers build a JSON document of about 20×
/// the file's size, so the cap also bounds their memory (to ~1.3 GB) before any work.
inline constexpr std::size_t kMaxInputBytes = std::size_t{64} << 20;

/// Reads the whole regular file at `path` into `*contents`, at most `max_bytes` of it. Fails on
/// a directory ("PATH: is a directory"), on anything but a regular file — a FIFO would block
/// the tool, /dev/zero would fill its memory ("PATH: is not a regular file (a FIFO)") —, on a
/// file larger than `max_bytes` ("PATH: is larger than 1 MiB, the most a training config may
/// be", `what` naming the format), and on an unreadable file ("PATH: cannot open: No such file or
/// directory").
bool ReadFile(const std::string& path, std::string* contents, std::string* error,
              std::size_t max_bytes = kMaxInputBytes, const char* what = "a Hion file");

/// Replaces the file at `path` by `contents` so that readers see either the old file or the
/// whole new one: writes a temporary file in the same directory, fsyncs it and renames it over
/// `path` (then fsyncs the directory, best effort). On failure nothing is created at `path`, an
/// existing file there is untouched and the temporary file is removed. The temporary file is
/// created exclusively (O_EXCL | O_NOFOLLOW: a file or symbolic link planted under its name makes
/// the next name be tried, never followed or reused). The new file gets the permission bits
/// (0777) of the regular file it replaces when that file is this user's (lstat, st_uid ==
/// geteuid()), else 0666 minus the umask: a symbolic link at `path` is replaced, not followed,
/// and another user's file planted there lends neither its mode nor its owner. Refuses a `path` that is a directory, device, FIFO or socket. The
/// temporary file is ".NAME.tmp-PID-N"; one left by a killed writer is removed by the next
/// successful write of the same file.
bool WriteFileAtomically(const std::string& path, const std::string& contents, std::string* error);

/// One file of the set WriteFilesAtomically() writes.
struct FileToWrite {
  std::string path;
  std::string contents;
};

/// Writes all of `files` or none, each as WriteFileAtomically() writes one: every temporary
/// file is written and synced first (a failure there removes them all and touches no target),
/// then they are renamed into place; if a rename fails, the files already replaced get their
/// old contents back (kept as hard links ".NAME.old-PID-N" until the end) and the new ones are
/// removed. Paths must be distinct.
bool WriteFilesAtomically(const std::vector<FileToWrite>& files, std::string* error);

/// Whether WriteFileAtomically(path, ...) can work, asked before a long computation: the path
/// names a file (not a directory, device, FIFO or socket) and a temporary file can be created
/// next to it (created and removed at once). Messages as WriteFileAtomically() gives them.
bool CheckOutputPath(const std::string& path, std::string* error);

/// Whether `a` and `b` name the same file: the same inode when both exist, else the same
/// path after resolving "." , ".." and symbolic links of the existing part.
bool SamePath(const std::string& a, const std::string& b);

/// The directory of the running executable (from /proc/self/exe), or "" where it is unknown.
std::string ExecutableDirectory();

}  // namespace hion::model

#endif  // HION_MODEL_FILES_H_
