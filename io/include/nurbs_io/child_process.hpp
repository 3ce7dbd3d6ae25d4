#pragma once
// The programs a tool starts (rs274 for nurbs-verify and nurbs-convert; stress-ng and cyclictest
// beside nurbs-cyclic's loop): never through a shell, each in a session of its own (a terminal's Ctrl-C reaches the
// tool, not them alone), and stopped with its whole process group however the tool ends: stop(), the destructor on an
// exception, or a terminating signal (SIGINT, SIGTERM, SIGHUP, SIGQUIT), whose handler also
// removes the files registered with remove_on_signal (Cyclic.ASignalLeavesNoChildBehind).

#include <sys/types.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace nurbs_io {

/// A program that cannot be started (not on PATH, not executable).
struct SpawnError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class ChildProcess {
 public:
  /// Starts argv[0] (searched on PATH) in `folder` ("": this process's), with stdin from
  /// /dev/null and stdout and stderr to the given files ("": /dev/null). Throws SpawnError naming
  /// the program and the reason.
  ChildProcess(const std::vector<std::string>& argv, const std::string& stdout_path, const std::string& stderr_path,
               const std::string& folder = "");
  ~ChildProcess() { stop(); }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// Its exit code (128 + the signal that ended it) once it has ended, without blocking.
  std::optional<int> poll() noexcept;
  /// Blocks until it ends; its exit code as poll() gives it.
  int wait() noexcept;
  /// SIGTERM to its group, SIGKILL after kChildStopGraceSeconds; then SIGKILL to any member
  /// that outlived it. Idempotent.
  void stop() noexcept;

 private:
  void forget() noexcept;
  pid_t pid_ = -1;
  std::optional<int> status_;
};

/// Seconds a child's group gets to end on SIGTERM before SIGKILL.
inline constexpr double kChildStopGraceSeconds = 2;

/// Whether `program` is an executable file in a folder of PATH.
bool on_path(const std::string& program);

/// Installs the handler that stops every running child's group (and removes the registered
/// files) on SIGINT, SIGTERM, SIGHUP and SIGQUIT, then ends the tool by the same signal.
void stop_children_on_signals();

/// Registers a file or an empty folder for the signal handler to remove (at most 8; the path is
/// copied; files before the folder that holds them); unregister once it is gone.
void remove_on_signal(const std::string& path);
void unregister_removal(const std::string& path);

}  // namespace nurbs_io
