#pragma once
// A plug-in's calls watched as they run: a call that has not returned within its time limit,
// or that calls exit() from inside the plug-in, ends the process with one line naming the call
// and the period (exit 1), instead of a tool that waits for ever or exits 0 with no result.
// begin() and end() touch atomics only: the watch costs a period no allocation and no lock.

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <string>
#include <thread>

namespace nurbs_plugin {

class CallWatch {
 public:
  /// What ends the process: in the tool, one line on stderr; in an --isolate child, a fault
  /// record to the parent. `who` is the interpolator, `line` what its call did and where.
  /// Called from the watcher thread or from exit(); must not return.
  using Report = void (*)(const void* context, const char* who, const char* line);

  /// Watches plug-in calls made on this thread, each within `limit_s` seconds; `advice` ends
  /// the line (what the user can do).
  CallWatch(double limit_s, std::string advice, Report report, const void* context);
  ~CallWatch();
  CallWatch(const CallWatch&) = delete;
  CallWatch& operator=(const CallWatch&) = delete;

  /// A call of the interpolator `who` (its own name, alive until end()) starts: `call` is
  /// "step()", "create()", ... (a literal), in period `period`.
  void begin(const char* who, const char* call, std::size_t period) noexcept;
  /// It returned.
  void end() noexcept;

 private:
  void watch();
  [[noreturn]] void fail(const char* what) noexcept;
  static void on_exit() noexcept;

  std::string advice_;
  double limit_s_;
  Report report_;
  const void* context_;
  std::atomic<const char*> who_{""}, call_{""};
  std::atomic<std::size_t> period_{0};
  std::atomic<long long> started_ns_{0};  ///< steady clock at begin(); 0 between calls
  std::mutex stop_mutex_;                 ///< the watcher's wait and the destructor's stop only; never a call's
  std::condition_variable stop_signal_;
  bool stop_ = false;
  std::thread watcher_;
};

/// Reports "TOOL: FAIL WHO: LINE" on stderr (the context is the tool's name, a const char*) and
/// exits 1: the Report of a watch inside a tool.
[[noreturn]] void report_and_exit(const void* tool, const char* who, const char* line);

}  // namespace nurbs_plugin
