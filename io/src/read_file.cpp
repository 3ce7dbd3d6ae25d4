#include "nurbs_io/read_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "nurbs_io/curve_file.hpp"

namespace nurbs_io {

std::string read_file_limited(const std::string& path, std::size_t max_bytes, const char* what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw CurveFileError(path + ": cannot open " + what + " (" + std::strerror(errno) + ")");
  // A FIFO would block for ever, a directory reads as garbage sizes: neither is an input.
  if (!S_ISREG(st.st_mode)) throw CurveFileError(path + ": " + what + " is not a regular file");
  const auto size = static_cast<std::size_t>(st.st_size);
  if (size > max_bytes)
    throw CurveFileError(path + ": " + what + " of " + std::to_string(size) + " bytes exceeds the limit of " +
                         std::to_string(max_bytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CurveFileError(path + ": cannot open " + what + " (" + std::strerror(errno) + ")");
  std::string text(size, '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (!in) throw CurveFileError(path + ": cannot read " + what);
  return text;
}

}  // namespace nurbs_io
