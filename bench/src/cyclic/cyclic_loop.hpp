#pragma once
// The periodic loop of a servo thread: wake at absolute times k T (clock_nanosleep with
// TIMER_ABSTIME on CLOCK_MONOTONIC, as cyclictest and LinuxCNC's servo thread do), run one
// interpolation period, record per cycle the wake-up latency, the compute time and their sum.

#include <cstdint>

#include "histogram.hpp"

namespace nurbs_cyclic {

/// One interpolation period per cycle; allocates nothing in period() or restart().
class PeriodicWork {
 public:
  virtual ~PeriodicWork() = default;
  /// Runs one period; true when it ended the curve (the loop then restarts it, untimed).
  virtual bool period() noexcept = 0;
  virtual void restart() noexcept = 0;
};

struct CycleStats {
  CycleHistogram latency, compute, total;  ///< ns: wake-up after k T, period's work, their sum
  std::uint64_t overruns = 0;              ///< cycles whose total passed T
  std::uint64_t overrun_max_ns = 0;        ///< how far the worst of them passed T
  std::uint64_t missed_periods = 0;        ///< boundaries already past when a cycle ended (skipped)
  std::uint64_t restarts = 0;              ///< curve ends (each restarted after its cycle's timing)
  std::uint64_t clock_overhead_ns = 0;     ///< one clock read, subtracted from compute
};

/// Runs `cycles` cycles of period_ns on the calling thread into `stats` (whose histograms are
/// allocated beforehand: the loop allocates nothing).
void run_cycles(PeriodicWork& work, std::uint64_t period_ns, std::uint64_t cycles, CycleStats& stats) noexcept;

}  // namespace nurbs_cyclic
