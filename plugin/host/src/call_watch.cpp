#include "nurbs_plugin/call_watch.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace nurbs_plugin {
namespace {

/// This thread's watch, for the exit() handler: a plug-in's calls are made on the thread that
/// made their watch (the tools' main thread, an --isolate child's, each nurbs-stress worker's).
thread_local CallWatch* t_watch = nullptr;

long long now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

CallWatch::CallWatch(double limit_s, std::string advice, Report report, const void* context)
    : advice_(std::move(advice)), limit_s_(limit_s), report_(report), context_(context) {
  static std::once_flag registered;
  std::call_once(registered, [] { std::atexit(&CallWatch::on_exit); });
  t_watch = this;
  watcher_ = std::thread([this] { watch(); });
}

CallWatch::~CallWatch() {
  {
    std::lock_guard<std::mutex> lock(stop_mutex_);
    stop_ = true;
  }
  stop_signal_.notify_one();
  watcher_.join();
  if (t_watch == this) t_watch = nullptr;
}

void CallWatch::begin(const char* who, const char* call, std::size_t period) noexcept {
  who_.store(who, std::memory_order_relaxed);
  call_.store(call, std::memory_order_relaxed);
  period_.store(period, std::memory_order_relaxed);
  started_ns_.store(now_ns(), std::memory_order_release);
}

void CallWatch::end() noexcept { started_ns_.store(0, std::memory_order_release); }

void CallWatch::watch() {
  const auto limit_ns = static_cast<long long>(std::min(limit_s_, 1e9) * 1e9);  // 1e9 s: 31 years
  std::unique_lock<std::mutex> lock(stop_mutex_);
  while (!stop_signal_.wait_for(lock, std::chrono::milliseconds(20), [this] { return stop_; })) {
    const long long started = started_ns_.load(std::memory_order_acquire);
    if (started != 0 && now_ns() - started > limit_ns) {
      char what[96];
      std::snprintf(what, sizeof what, "did not return within %g s", limit_s_);
      fail(what);
    }
  }
}

void CallWatch::fail(const char* what) noexcept {
  static std::atomic<bool> failing{false};
  if (failing.exchange(true))  // another thread's watch reports and ends the process
    for (;;) pause();
  char line[1024];
  std::snprintf(line, sizeof line, "%s %s in period %zu%s", call_.load(), what, period_.load(), advice_.c_str());
  report_(context_, who_.load(), line);
  _exit(1);  // a Report returns only if it is broken
}

void CallWatch::on_exit() noexcept {
  // exit() from inside a plug-in call: the tool did not mean to end here, with its results lost.
  if (t_watch && t_watch->started_ns_.load() != 0) t_watch->fail("called exit()");
}

void report_and_exit(const void* tool, const char* who, const char* line) {
  std::fprintf(stderr, "%s: FAIL %s: %s\n", static_cast<const char*>(tool), who, line);
  std::fflush(stderr);
  _exit(1);
}

}  // namespace nurbs_plugin
