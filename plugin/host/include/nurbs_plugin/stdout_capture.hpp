#pragma once
// What a plug-in prints on standard output, kept out of the tool's tables and JSON for the
// library's whole life: from the first plug-in loaded into the process on, descriptor 1 is a
// pipe that a thread reads, counting the lines and keeping the first few (bounded memory,
// whatever it prints, from a constructor, its entry, a call or a thread of its own); the tool
// writes to nurbs_io::tool_stdout(), the descriptor 1 it had. No fork() once it is open: the
// child may need a lock the reader thread held, so --isolate runs count their child's prints
// through a pipe of their own (host.cpp's record_within).

#include <cstddef>
#include <string>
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

/// Opens the process's capture (once; later calls do nothing). Throws std::runtime_error if no
/// pipe can be made. The plug-in host calls it before it loads a library into this process.
void capture_plugin_stdout();

/// What the plug-ins printed while one object of it was open (the lines before and after go
/// to the others, or to printed_outside_runs); one open at a time.
class PrintsDuring {
 public:
  PrintsDuring();  ///< the capture opened, what came before counted elsewhere
  ~PrintsDuring();
  PrintsDuring(const PrintsDuring&) = delete;
  PrintsDuring& operator=(const PrintsDuring&) = delete;
  /// What came until now (stdout flushed into the capture first); once.
  Printed close();

 private:
  Printed printed_;
  bool open_ = true;
};

/// What the plug-ins printed outside every PrintsDuring so far: while loading, from threads.
Printed printed_outside_runs();

}  // namespace nurbs_plugin
