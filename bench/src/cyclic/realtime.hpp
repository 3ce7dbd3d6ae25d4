#pragma once
// What a periodic real-time thread asks of the operating system (SCHED_FIFO at a priority,
// one CPU, memory locked, its stack touched) and what it obtained: without the privilege the
// measurement still runs, under the normal scheduler, and says so.

#include <string>
#include <vector>

namespace nurbs_cyclic {

struct RealtimeRequest {
  bool realtime = true;  ///< false: ask for nothing (--no-realtime)
  int priority = 80;     ///< SCHED_FIFO priority, 1..99
  int cpu = -1;          ///< CPU to pin the thread to; -1: none
};

struct RealtimeObtained {
  std::string policy = "SCHED_OTHER";  ///< what the thread runs under
  int priority = 0;
  int cpu = -1;  ///< pinned CPU, or -1
  bool memory_locked = false;
  std::vector<std::string> refusals;  ///< each request the system refused, with its reason
  /// SCHED_FIFO and locked memory: a real-time measurement (on a PREEMPT_RT kernel, a bounded one).
  bool realtime() const { return policy == "SCHED_FIFO" && memory_locked; }
};

/// Applies the request to the calling thread (call it from the thread that will loop) and
/// touches kStackPrefaultBytes of its stack so that no page fault waits inside the loop.
RealtimeObtained enter_realtime(const RealtimeRequest& request);

/// Stack touched before the loop, bytes.
inline constexpr std::size_t kStackPrefaultBytes = 256 * 1024;

}  // namespace nurbs_cyclic
