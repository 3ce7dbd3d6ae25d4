#include "nurbs_plugin/call_watch.hpp"

#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include "nurbs_verify/gates.hpp"

namespace nurbs_plugin {
namespace {

/// This thread's watch, for the exit() handler: a watched run's calls are made on its thread.
thread_local CallWatch* t_watch = nullptr;

/// Threads left running a call that never returned (run_watched).
std::atomic<std::size_t> g_abandoned{0};

long long now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// A thread left in a call for ever: it runs only when a core is idle (SCHED_IDLE; nice 19
/// where that is refused), so the runs after it keep their speed.
void lower_to_idle(long tid) {
  sched_param none{};
  if (syscall(SYS_sched_setscheduler, tid, SCHED_IDLE, &none) != 0)
    setpriority(PRIO_PROCESS, static_cast<id_t>(tid), 19);
}

}  // namespace

void CallWatch::begin(const char* who, const char* call, std::size_t period) noexcept {
  who_.store(who, std::memory_order_relaxed);
  call_.store(call, std::memory_order_relaxed);
  period_.store(period, std::memory_order_relaxed);
  after_.store(false, std::memory_order_relaxed);
  started_ns_.store(now_ns(), std::memory_order_release);
}

void CallWatch::begin_after(const char* who, const char* call, std::size_t periods) noexcept {
  begin(who, call, periods);
  after_.store(true, std::memory_order_relaxed);
}

void CallWatch::end() noexcept { started_ns_.store(0, std::memory_order_release); }

long long CallWatch::running_ns() const noexcept {
  const long long started = started_ns_.load(std::memory_order_acquire);
  return started == 0 ? -1 : now_ns() - started;
}

std::string CallWatch::where() const {
  const std::size_t period = period_.load();
  if (period == kNoPeriod) return "";
  if (!after_.load()) return " in period " + std::to_string(period);
  return " after " + std::to_string(period) + (period == 1 ? " period" : " periods");
}

std::string CallWatch::call() const { return call_.load() + where(); }

void CallWatch::on_exit() noexcept {
  // exit() from inside a plug-in call: the tool did not mean to end here, with its results lost.
  CallWatch* w = t_watch;
  if (!w || w->started_ns_.load() == 0) return;
  const std::string line = w->call_.load() + std::string(" called exit()") + w->where();
  w->report_(w->context_, w->who_.load(), line.c_str());
  _exit(1);  // a Report returns only if it is broken
}

void CallWatch::register_exit_handler() {
  static std::once_flag registered;
  std::call_once(registered, [] { std::atexit(&CallWatch::on_exit); });
}

ExitGuard::ExitGuard(const char* who, const char* call, CallWatch::Report report, const void* context)
    : watch_(report, context), previous_(t_watch) {
  CallWatch::register_exit_handler();
  t_watch = &watch_;
  watch_.begin(who, call, CallWatch::kNoPeriod);
}

ExitGuard::~ExitGuard() {
  watch_.end();
  t_watch = previous_;
}

/// A run's state, shared by its thread and the caller: the thread keeps it alive if left behind.
struct WatchedRun {
  WatchedRun(CallWatch::Report report, const void* context, std::function<void(CallWatch&)> f)
      : watch(report, context), job(std::move(f)) {}
  CallWatch watch;
  std::function<void(CallWatch&)> job;
  std::exception_ptr error;
  std::mutex mutex;
  std::condition_variable ended;
  bool done = false;
  std::atomic<long> tid{0};
};

std::optional<std::string> run_watched(double limit_s, CallWatch::Report on_exit, const void* context,
                                       std::function<void(CallWatch&)> job) {
  CallWatch::register_exit_handler();
  if (g_abandoned.load() >= nurbs_verify::gates::kPluginMaxAbandonedCalls)
    return "not run: " + std::to_string(g_abandoned.load()) +
           " plug-in calls that never returned are still running in this process";
  auto run = std::make_shared<WatchedRun>(on_exit, context, std::move(job));
  std::thread thread([run] {
    run->tid = static_cast<long>(syscall(SYS_gettid));
    t_watch = &run->watch;
    try {
      run->job(run->watch);
    } catch (...) {
      run->error = std::current_exception();
    }
    t_watch = nullptr;
    std::lock_guard<std::mutex> lock(run->mutex);
    run->done = true;
    run->ended.notify_all();
  });
  const auto limit_ns = static_cast<long long>(std::min(limit_s, 1e9) * 1e9);  // 1e9 s: 31 years
  std::unique_lock<std::mutex> lock(run->mutex);
  while (!run->ended.wait_for(lock, std::chrono::milliseconds(20), [&] { return run->done; }))
    if (run->watch.running_ns() > limit_ns) {
      lock.unlock();
      thread.detach();
      ++g_abandoned;
      lower_to_idle(run->tid.load());
      char within[64];
      std::snprintf(within, sizeof within, " did not return within %g s", limit_s);
      return run->watch.call_.load() + std::string(within) + run->watch.where();
    }
  lock.unlock();
  thread.join();
  if (run->error) std::rethrow_exception(run->error);
  return std::nullopt;
}

std::size_t abandoned_calls() noexcept { return g_abandoned.load(); }

bool plugin_call_in_progress() noexcept { return t_watch && t_watch->running_ns() >= 0; }

void report_and_exit(const void* tool, const char* who, const char* line) {
  const char* name = static_cast<const char*>(tool);
  const bool isolates = std::strcmp(name, "nurbs-verify") == 0 || std::strcmp(name, "nurbs-stress") == 0;
  std::fprintf(stderr, "%s: FAIL %s: %s (the plug-in runs in this process%s)\n", name, who, line,
               isolates ? ": --isolate runs each in a child, and goes on" : "; nurbs-verify --isolate runs it apart");
  std::fflush(stderr);
  _exit(1);
}

}  // namespace nurbs_plugin
