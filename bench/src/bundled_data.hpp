#pragma once
// Where the bundled curves are: the source tree's data/ when it is there (a build tree), else
// the data/ beside the binary's bin/ (the bundle a user copies to a board: bin/ and data/).

#include <filesystem>
#include <string>
#include <system_error>

namespace bench {

inline std::string bundled_data_dir() {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(fs::path(NURBS_DATA_DIR) / "curves", ec)) return NURBS_DATA_DIR;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path beside = exe.parent_path().parent_path() / "data";
    if (fs::is_directory(beside / "curves", ec)) return beside.string();
  }
  return NURBS_DATA_DIR;
}

}  // namespace bench
