// Hion codegen — names the C library declares at global scope, which a --namespace may not take
// as its first component (namespace_name.cpp). Internal to codegen/src.
#ifndef HION_CODEGEN_GLOBAL_NAMES_H_
#define HION_CODEGEN_GLOBAL_NAMES_H_

#include <string>

namespace hion::codegen {

/// Whether the identifier `id` is taken at global scope by the C library of the headers a
/// generated header includes (a namespace of that name does not compile next to them): the
/// headers or the rule that takes it ("<cmath>, <cstring>, <cstdlib>", "POSIX reserves ..."),
/// or "" when it is free.
std::string GlobalLibraryName(const std::string& id);

}  // namespace hion::codegen

#endif  // HION_CODEGEN_GLOBAL_NAMES_H_
