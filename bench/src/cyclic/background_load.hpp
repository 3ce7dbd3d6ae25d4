#pragma once
// Interference during a measurement, as people load a machine around cyclictest: Debian's
// stress-ng with CPU, cache and memory stressors on chosen CPUs, a nurbs_io::ChildProcess: stopped with
// its whole process group, so that no stressor outlives the run. Its own --timeout ends it even
// if this process is killed without a chance to stop it (SIGKILL).

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "nurbs_io/child_process.hpp"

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

  /// Ends the stressors (nurbs_io::ChildProcess::stop). Idempotent.
  void stop() noexcept { stress_ng_.reset(); }
  const std::string& command() const { return command_; }

 private:
  std::optional<nurbs_io::ChildProcess> stress_ng_;
  std::string command_;
};

}  // namespace nurbs_cyclic
