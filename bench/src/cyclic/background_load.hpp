#pragma once
// Interference during a measurement, as people load a machine around cyclictest: Debian's
// stress-ng with CPU, cache and memory stressors on chosen CPUs, started in its own session and
// stopped with its whole process group, so that no stressor outlives the run. Its own --timeout
// ends it even if this process dies without stopping it.

#include <sys/types.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace nurbs_cyclic {

/// stress-ng missing, or exiting at once (exit 2 of nurbs-cyclic).
struct LoadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class BackgroundLoad {
 public:
  /// One CPU, one cache and one memory stressor per CPU in `cpus`, pinned to them, for at most
  /// `seconds` (the run's duration and a margin). Throws LoadError.
  BackgroundLoad(const std::vector<int>& cpus, double seconds);
  ~BackgroundLoad() { stop(); }
  BackgroundLoad(const BackgroundLoad&) = delete;
  BackgroundLoad& operator=(const BackgroundLoad&) = delete;

  /// SIGTERM to the group, SIGKILL after kStopGraceSeconds; waits for stress-ng. Idempotent.
  void stop() noexcept;
  const std::string& command() const { return command_; }
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  std::string command_;
};

/// Seconds a stressor group gets to end on SIGTERM before SIGKILL.
inline constexpr double kStopGraceSeconds = 2;

}  // namespace nurbs_cyclic
