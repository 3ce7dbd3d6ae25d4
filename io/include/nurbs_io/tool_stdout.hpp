#pragma once
// Where a tool's own standard output is. It is descriptor 1 until a plug-in is loaded into the
// process: from then on descriptor 1 is the capture of what the plug-in prints
// (nurbs_plugin/stdout_capture.hpp), and the tool writes its tables and "/dev/stdout" files to
// a copy of the descriptor it had.

#include <cstdio>
#include <ostream>
#include <string>

namespace nurbs_io {

/// The descriptor of the tool's standard output: 1, or the copy set_tool_stdout_fd gave.
int tool_stdout_fd();

/// Moves the tool's standard output to `fd` (a copy of its descriptor 1, kept open for the
/// process's life): tool_stdout() and tool_cout() write there from now on. Once.
void set_tool_stdout_fd(int fd);

/// The tool's standard output as a C stream (stdout until moved).
std::FILE* tool_stdout();

/// The tool's standard output as a C++ stream, in order with tool_stdout() (std::cout until moved).
std::ostream& tool_cout();

/// `path` as the tool opens it: "/dev/stdout", "/dev/fd/1" and "/proc/self/fd/1" name the tool's
/// standard output (/proc/self/fd/N once moved); any other path is itself.
std::string tool_output_path(const std::string& path);

}  // namespace nurbs_io
