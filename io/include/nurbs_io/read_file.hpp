#pragma once
// The one way the suite reads an input file whole: a regular file, under a size limit.

#include <cstddef>
#include <string>

namespace nurbs_io {

/// Reads the regular file at `path` whole. Throws CurveFileError, one line naming the path,
/// what the file is to the tool (`what`: "the curve file", "the stream") and the reason: it
/// cannot be opened (with the system's reason), it is not a regular file (a directory, a FIFO,
/// a device), or it is larger than `max_bytes`.
std::string read_file_limited(const std::string& path, std::size_t max_bytes, const char* what);

}  // namespace nurbs_io
