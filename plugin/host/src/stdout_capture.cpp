#include "nurbs_plugin/stdout_capture.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "nurbs_verify/gates.hpp"

namespace nurbs_plugin {
namespace {
constexpr std::size_t kKeptLineBytes = 200;
}

StdoutCapture::StdoutCapture() {
  std::fflush(stdout);
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("capturing a plug-in's stdout: pipe: ") + std::strerror(errno));
  saved_ = ::fcntl(1, F_DUPFD_CLOEXEC, 3);
  if (saved_ < 0 || ::dup2(fds[1], 1) < 0) {
    const std::string why = std::strerror(errno);
    ::close(fds[0]), ::close(fds[1]);
    if (saved_ >= 0) ::close(saved_);
    throw std::runtime_error("capturing a plug-in's stdout: " + why);
  }
  ::close(fds[1]);  // descriptor 1 is the pipe's write end now
  read_end_ = fds[0];
  tool_ = ::fdopen(::fcntl(saved_, F_DUPFD_CLOEXEC, 3), "w");
  open_ = true;
  reader_ = std::thread([this] { read_all(); });
}

StdoutCapture::~StdoutCapture() {
  if (open_) close();
  if (tool_) std::fclose(tool_);
}

void Printed::add(const char* bytes, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if (bytes[i] == '\n') {
      if (first.size() < nurbs_verify::gates::kPluginKeptMessages) first.push_back(line_);
      ++lines;
      line_.clear();
      partial_ = false;
      continue;
    }
    partial_ = true;
    if (line_.size() < kKeptLineBytes) line_ += static_cast<unsigned char>(bytes[i]) < 0x20 ? '?' : bytes[i];
  }
}

void Printed::finish() {
  if (!partial_) return;
  if (first.size() < nurbs_verify::gates::kPluginKeptMessages) first.push_back(line_);
  ++lines;
  line_.clear();
  partial_ = false;
}

void StdoutCapture::read_all() {
  char buf[4096];
  for (;;) {
    // A process the plug-in started may hold the pipe open for ever: once closing, quiet means done.
    pollfd p{read_end_, POLLIN, 0};
    const int ready = ::poll(&p, 1, 50);
    if (ready == 0 && closing_.load()) break;
    if (ready == 0 || (ready < 0 && errno == EINTR)) continue;
    const ssize_t n = ::read(read_end_, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    printed_.add(buf, static_cast<std::size_t>(n));
  }
  printed_.finish();
}

StdoutCapture::Printed StdoutCapture::close() {
  if (!open_) return printed_;
  open_ = false;
  std::fflush(stdout);  // what the plug-in left in stdio's buffer belongs to the capture
  if (tool_) std::fflush(tool_);
  ::dup2(saved_, 1);  // the pipe's last write end in this process closes here
  ::close(saved_);
  closing_ = true;
  reader_.join();
  ::close(read_end_);
  return printed_;
}

}  // namespace nurbs_plugin
