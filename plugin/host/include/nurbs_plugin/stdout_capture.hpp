#pragma once
// What a plug-in prints on standard output, kept out of the tool's tables and JSON: while a
// capture is open, file descriptor 1 is a pipe that a thread of the capture reads, counting the
// lines and keeping the first few (bounded memory, whatever the plug-in prints); the tool's own
// output goes to tool_stdout(), the descriptor 1 it had. No fork() while a capture is open: the
// child may need a lock the reader thread held, so --isolate runs count their child's prints
// through a pipe of their own (host.cpp's record_within).

#include <atomic>
#include <cstddef>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

namespace nurbs_plugin {

/// Lines printed, counted as they come: all of them, the first gates::kPluginKeptMessages kept
/// (each cut at 200 bytes, control characters as '?').
struct Printed {
  std::size_t lines = 0;           ///< every line (a last one without '\n' counts too)
  std::vector<std::string> first;  ///< the first kept
  void add(const char* bytes, std::size_t n);
  void finish();  ///< counts a last line without its '\n'

 private:
  std::string line_;
  bool partial_ = false;
};

class StdoutCapture {
 public:
  using Printed = nurbs_plugin::Printed;

  /// Opens the capture (stdout flushed first). Throws std::runtime_error if no pipe can be made.
  StdoutCapture();
  ~StdoutCapture();
  StdoutCapture(const StdoutCapture&) = delete;
  StdoutCapture& operator=(const StdoutCapture&) = delete;

  /// The tool's own standard output while the capture is open (a stream on its descriptor 1).
  std::FILE* tool_stdout() const { return tool_; }
  /// Closes the capture (stdout flushed into it first) and returns what it caught; once.
  Printed close();

 private:
  void read_all();

  int saved_ = -1, read_end_ = -1;
  std::FILE* tool_ = nullptr;
  bool open_ = false;
  std::atomic<bool> closing_{false};
  Printed printed_;
  std::thread reader_;
};

}  // namespace nurbs_plugin
