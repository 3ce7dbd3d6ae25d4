#pragma once
// A shared library checked before dlopen(): the loader maps its segments, and a segment that
// runs past the end of a truncated file (an interrupted copy) is SIGBUS on first touch, and a
// library built for another machine is "No such file or directory" in dlerror().

#include <string>

namespace nurbs_plugin {

/// Why the file at `path` cannot be this process's library, one line ("" when it may be):
/// not ELF, another class, byte order or machine than this tool's, no shared object, or a
/// header, program header or segment that ends past the file's end (the byte and the size).
std::string elf_fault(const std::string& path);

}  // namespace nurbs_plugin
