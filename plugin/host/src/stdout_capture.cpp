#include "nurbs_plugin/stdout_capture.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "nurbs_io/tool_stdout.hpp"
#include "nurbs_verify/gates.hpp"

namespace nurbs_plugin {
namespace {

constexpr std::size_t kKeptLineBytes = 200;
/// Longest a run's end waits for the capture to take what is in the pipe: a process the plug-in
/// forked may print for ever.
constexpr double kDrainLimitS = 1.0;

/// The capture: the pipe's read end and where its lines go. Never destroyed: its reader thread
/// runs until the process ends.
struct Capture {
  int read_end = -1;
  std::mutex mutex;            // held while a read is added: a drain sees an empty pipe only between
  Printed outside;             // lines of no open PrintsDuring
  Printed* current = nullptr;  // the open PrintsDuring's, or null
  Printed& sink() { return current ? *current : outside; }
};

Capture* g_capture = nullptr;
std::once_flag g_once;

void read_forever(Capture* c) {
  char buf[4096];
  for (;;) {
    pollfd p{c->read_end, POLLIN, 0};
    if (::poll(&p, 1, -1) < 0) continue;
    std::lock_guard<std::mutex> lock(c->mutex);
    const ssize_t n = ::read(c->read_end, buf, sizeof buf);
    if (n > 0) c->sink().add(buf, static_cast<std::size_t>(n));
    if (n == 0) return;  // no writer left
  }
}

/// Takes what is in the pipe into the current sink, then hands the sink to `next` (under the
/// lock, so that no line is split between them); gives up the wait after kDrainLimitS.
void drain_and_switch(Capture* c, Printed* next) {
  std::fflush(stdout);  // what the plug-in left in stdio's buffer belongs to the one now open
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(kDrainLimitS);
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(c->mutex);
      int unread = 0;
      if (::ioctl(c->read_end, FIONREAD, &unread) != 0 || unread == 0 || std::chrono::steady_clock::now() > deadline) {
        if (c->current && c->current != next) c->current->finish();
        c->current = next;
        return;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

}  // namespace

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

void capture_plugin_stdout() {
  std::call_once(g_once, [] {
    std::fflush(stdout);
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0)
      throw std::runtime_error(std::string("capturing a plug-in's stdout: pipe: ") + std::strerror(errno));
    const int tool = ::fcntl(1, F_DUPFD_CLOEXEC, 3);
    if (tool < 0 || ::dup2(fds[1], 1) < 0) {
      const std::string why = std::strerror(errno);
      ::close(fds[0]), ::close(fds[1]);
      if (tool >= 0) ::close(tool);
      throw std::runtime_error("capturing a plug-in's stdout: " + why);
    }
    ::close(fds[1]);  // descriptor 1 is the pipe's write end now
    nurbs_io::set_tool_stdout_fd(tool);
    g_capture = new Capture;
    g_capture->read_end = fds[0];
    std::thread(read_forever, g_capture).detach();
  });
}

PrintsDuring::PrintsDuring() {
  capture_plugin_stdout();
  drain_and_switch(g_capture, &printed_);
}

PrintsDuring::~PrintsDuring() {
  if (open_) close();
}

Printed PrintsDuring::close() {
  if (open_) drain_and_switch(g_capture, nullptr);
  open_ = false;
  return printed_;
}

Printed printed_outside_runs() {
  if (!g_capture) return {};
  drain_and_switch(g_capture, g_capture->current);
  std::lock_guard<std::mutex> lock(g_capture->mutex);
  return g_capture->outside;
}

}  // namespace nurbs_plugin
