// Hion model — where a tool finds the files Hion ships (hion-sim's plot script, the default
// weights of hion-plan and the benchmarks) when the user names none: only in the places
// recorded when the executable was built, relative to it, never by searching the directories
// above it (a copy or a build under a shared directory would take whatever another user put
// there). Host (POSIX) only.
#ifndef HION_MODEL_SHIPPED_FILES_H_
#define HION_MODEL_SHIPPED_FILES_H_

#include <string>

namespace hion::model {

/// Two paths relative to an executable's directory, recorded when it was built: the install's
/// data directory (bindir to datadir/hion, "../share/hion") and the source tree it was built
/// from ("../.." for build/experiments/hion-sim). Relative, so that a tree that moves as a whole
/// keeps working and no binary holds a source path.
struct RecordedLocations {
  std::string install_data;
  std::string source_tree;
};

/// The locations recorded for this executable: defined by a source that CMake's
/// hion_record_locations(<target>) (cmake/HionLocations.cmake) generates for each executable
/// that calls it. Libraries never call it; a tool passes what it found on.
RecordedLocations RecordedLocationsOfThisExecutable();

/// The one directory a tool takes shipped files from, resolved from `recorded` and the
/// directory of the executable (`executable_directory`, ExecutableDirectory() of files.h): the
/// install's data directory when it exists (an installed tool takes only what was installed),
/// else the source tree it was built from when that exists, else "". `install` says which.
struct ShippedDirectory {
  std::string path;
  bool install = false;
};
ShippedDirectory FindShippedDirectory(const RecordedLocations& recorded,
                                      const std::string& executable_directory);

/// `directory`/`relative` when it is a regular file that no other user controls; "" when there
/// is no such file (then `*why` is empty) or it is refused (then `*why` says why: "PATH is owned
/// by uid 1000, not by this user (uid 0) or root"). Refused, in the spirit of git's
/// safe.directory: a file or a directory on the way from `directory` down to it (the links
/// resolved) that belongs to another user than this process's or root, and one that others may
/// write (a directory with the sticky bit aside). The directories above `directory` are not
/// looked at: they are the user's choice of where to build or install.
std::string FindTrustedFile(const std::string& directory, const std::string& relative,
                            std::string* why);

/// The shipped file at `relative` (source layout) or `installed` (install layout, relative to
/// share/hion; "" when it is not installed) in FindShippedDirectory() of this executable, as
/// FindTrustedFile() gives it.
std::string FindShippedFile(const RecordedLocations& recorded, const std::string& relative,
                            const std::string& installed, std::string* why);

}  // namespace hion::model

#endif  // HION_MODEL_SHIPPED_FILES_H_
