#include "nurbs_io/tool_stdout.hpp"

#include <ext/stdio_sync_filebuf.h>

#include <iostream>
#include <stdexcept>

namespace nurbs_io {
namespace {

int g_fd = 1;
std::FILE* g_file = nullptr;  // on g_fd once moved; flushed by exit() like every stdio stream
std::ostream* g_stream = nullptr;

}  // namespace

int tool_stdout_fd() { return g_fd; }

void set_tool_stdout_fd(int fd) {
  if (g_file) throw std::logic_error("the tool's standard output was moved already");
  std::cout.flush();
  std::fflush(stdout);
  g_file = ::fdopen(fd, "w");
  if (!g_file) throw std::runtime_error("cannot open a stream on the tool's standard output");
  // Never destroyed: a plug-in's thread may outlive main, and exit() flushes g_file.
  static auto* buf = new __gnu_cxx::stdio_sync_filebuf<char>(g_file);
  g_stream = new std::ostream(buf);
  g_fd = fd;
}

std::FILE* tool_stdout() { return g_file ? g_file : stdout; }

std::ostream& tool_cout() { return g_stream ? *g_stream : std::cout; }

std::string tool_output_path(const std::string& path) {
  if (g_fd == 1 || (path != "/dev/stdout" && path != "/dev/fd/1" && path != "/proc/self/fd/1")) return path;
  std::fflush(g_file);  // what the tool wrote before goes first
  return "/proc/self/fd/" + std::to_string(g_fd);
}

}  // namespace nurbs_io
