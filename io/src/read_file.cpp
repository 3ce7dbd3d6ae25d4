#include "nurbs_io/read_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "nurbs_io/curve_file.hpp"

namespace nurbs_io {

std::string read_file_limited(const std::string& path, std::size_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw CurveFileError(path + ": cannot open the curve file (" + std::strerror(errno) + ")");
  // A FIFO would block for ever, a directory reads as garbage sizes: neither is a curve.
  if (!S_ISREG(st.st_mode)) throw CurveFileError(path + ": not a regular file");
  const auto size = static_cast<std::size_t>(st.st_size);
  if (size > max_bytes)
    throw CurveFileError(path + ": file of " + std::to_string(size) + " bytes exceeds the limit of " +
                         std::to_string(max_bytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CurveFileError(path + ": cannot open the curve file (" + std::strerror(errno) + ")");
  std::string text(size, '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (!in) throw CurveFileError(path + ": cannot read the curve file");
  return text;
}

}  // namespace nurbs_io
