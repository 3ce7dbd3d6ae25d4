#pragma once
// A plug-in's calls watched as they run: a run of calls on a thread of its own, the waiting
// thread its watch. A call that has not returned within its time limit is that run's fault
// (its thread is left behind at idle priority, owning its state) and the caller goes on; a
// call of exit() from inside the plug-in ends the process with one line (exit 1), never with
// the tool's results silently lost. begin() and end() touch atomics only: the watch costs a
// period no allocation and no lock.

#include <atomic>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>

namespace nurbs_plugin {

class CallWatch {
 public:
  /// What ends the process when a plug-in calls exit(): in the tool, one line on stderr; in an
  /// --isolate child, a fault record to the parent. `who` is the interpolator, `line` what its
  /// call did and where. Must not return.
  using Report = void (*)(const void* context, const char* who, const char* line);

  CallWatch(Report on_exit, const void* context) : report_(on_exit), context_(context) {}
  CallWatch(const CallWatch&) = delete;
  CallWatch& operator=(const CallWatch&) = delete;

  /// A call that belongs to no period (create(), loading).
  static constexpr std::size_t kNoPeriod = static_cast<std::size_t>(-1);

  /// A call of the interpolator `who` (its own name, alive until end()) starts: `call` is
  /// "step()", "create()", ... (a literal), in period `period` (or kNoPeriod).
  void begin(const char* who, const char* call, std::size_t period) noexcept;
  /// A call after the run's `periods` periods starts (destroy()).
  void begin_after(const char* who, const char* call, std::size_t periods) noexcept;
  /// It returned.
  void end() noexcept;

  /// Nanoseconds the call in progress has run, or -1 between calls.
  long long running_ns() const noexcept;
  /// "step() in period 50", "destroy() after 200 periods": the call in progress, or the last one.
  std::string call() const;

 private:
  friend std::optional<std::string> run_watched(double, Report, const void*, std::function<void(CallWatch&)>);
  friend class ExitGuard;
  static void on_exit() noexcept;
  std::string where() const;  ///< " in period 50", " after 200 periods" or ""
  static void register_exit_handler();

  Report report_;
  const void* context_;
  std::atomic<const char*> who_{""}, call_{""};
  std::atomic<std::size_t> period_{0};
  std::atomic<bool> after_{false};        ///< period_ counts the periods before the call
  std::atomic<long long> started_ns_{0};  ///< steady clock at begin(); 0 between calls
};

/// Runs `job` on a thread of its own, each plug-in call it makes watched (begin/end on the
/// watch it is handed); an exception of the job is rethrown here. Returns nothing when the job
/// ended, or the line "step() did not return within 10 s in period 50" of the call that did
/// not: its thread then goes on alone at idle priority, so the job must own what it touches
/// (captured by value or by shared pointer). Past gates::kPluginMaxAbandonedCalls such threads
/// the job is not started and the line says so. `on_exit`, `context`: as CallWatch's.
std::optional<std::string> run_watched(double limit_s, CallWatch::Report on_exit, const void* context,
                                       std::function<void(CallWatch&)> job);

/// While alive, exit() called on this thread (from a library's constructor, during dlopen) ends
/// the process through `report` as it would inside a watched call, naming `who` and `call`.
class ExitGuard {
 public:
  ExitGuard(const char* who, const char* call, CallWatch::Report report, const void* context);
  ~ExitGuard();
  ExitGuard(const ExitGuard&) = delete;
  ExitGuard& operator=(const ExitGuard&) = delete;

 private:
  CallWatch watch_;
  CallWatch* previous_;
};

/// Calls left running by run_watched in this process.
std::size_t abandoned_calls() noexcept;

/// Whether this thread is inside a watched plug-in call (async-signal-safe: a crash handler
/// asks whose code faulted).
bool plugin_call_in_progress() noexcept;

/// Reports "TOOL: FAIL WHO: LINE" on stderr (the context is the tool's name, a const char*) and
/// exits 1: the exit() Report of a watch inside a tool.
[[noreturn]] void report_and_exit(const void* tool, const char* who, const char* line);

}  // namespace nurbs_plugin
