// Hion model — what a tool may use, checked before it starts work (issue #14 class 4): the
// memory this process may allocate, and a check that names the work and the limit. Host
// (POSIX) only; nothing throws.
#ifndef HION_MODEL_RESOURCES_H_
#define HION_MODEL_RESOURCES_H_

#include <string>

namespace hion::model {

/// The bytes this process may allocate: the least of the machine's physical memory and the soft
/// limits on its address space (`ulimit -v`) and data segment (`ulimit -d`), as far as they are
/// known; infinity if none is.
double MemoryLimitBytes();

/// True when `bytes` (an estimate of what `work` needs) is within MemoryLimitBytes(); else false
/// with "WORK needs about 3.2 GB of memory, more than the 2.1 GB this process may use (ulimit -v)"
/// in `error` (which may be null), so that a tool fails with a message before allocating instead
/// of dying of std::bad_alloc — or being killed — halfway through.
bool CheckMemory(double bytes, const std::string& work, std::string* error);

/// "3.2 GB": a byte count for messages.
std::string MemoryText(double bytes);

}  // namespace hion::model

#endif  // HION_MODEL_RESOURCES_H_
