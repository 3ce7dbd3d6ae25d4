#pragma once
// How every tool writes a file: never over one of its inputs or another output of the same
// call (checked before anything is written), and through a temporary name beside the
// target renamed when complete, so a failed or killed run leaves the old file whole.

#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace nurbs_io {

/// An output that cannot be written, or would destroy an input (exit 2): one line naming
/// the option and the file.
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The path with links, "." and ".." resolved as far as it exists (what it would open).
std::string resolved_path(const std::string& path);

/// Throws OutputError if an output (option, path) resolves to an input or to an output
/// named before it.
void refuse_collisions(const std::vector<std::pair<std::string, std::string>>& outputs,
                       const std::vector<std::string>& inputs);

/// A file being written: a stream on a temporary name beside `path` (or on `path` itself
/// where that is not a regular file: /dev/stdout, a FIFO), renamed over it by commit();
/// destroyed uncommitted, it removes the temporary file.
class OutputFile {
 public:
  OutputFile(std::string path, std::string option);
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  ~OutputFile();
  std::ofstream& stream() { return out_; }
  /// Flushes, checks every write succeeded and renames; throws OutputError naming the file.
  void commit();

 private:
  std::string path_, temp_, option_;
  std::ofstream out_;
  bool committed_ = false;
  bool in_place_ = false;  ///< a device, a FIFO or the tool's standard output: written, never renamed
};

/// Writes `text` to `path` through an OutputFile.
void write_file(const std::string& path, const std::string& text, const std::string& option);

}  // namespace nurbs_io
