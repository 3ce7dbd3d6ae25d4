#pragma once
// The periodic loop of a servo thread: wake at absolute times k T (clock_nanosleep with
// TIMER_ABSTIME on CLOCK_MONOTONIC, as cyclictest and LinuxCNC's servo thread do), run one
// interpolation period, record per cycle the wake-up latency, the compute time and their sum.

#include <cstdint>

#include "histogram.hpp"
#include "nurbs/period.hpp"

namespace nurbs_cyclic {

/// One interpolation period per cycle; allocates nothing in period() or restart().
class PeriodicWork {
 public:
  virtual ~PeriodicWork() = default;
  /// Runs one period; true when it ended the curve (the loop then restarts it, untimed).
  virtual bool period() noexcept = 0;
  virtual void restart() noexcept = 0;
  /// The last period of channel 0 (every channel runs the same curve at the same feed).
  virtual nurbs::Period<double> last() const noexcept = 0;
};

struct CycleStats {
  CycleHistogram latency, compute, total;  ///< ns: wake-up after k T, period's work, their sum
  std::uint64_t overruns = 0;              ///< cycles whose total passed T
  std::uint64_t overrun_max_ns = 0;        ///< how far the worst of them passed T
  std::uint64_t missed_periods = 0;        ///< boundaries already past when a cycle ended (skipped)
  std::uint64_t restarts = 0;              ///< curve ends (each restarted after its cycle's timing)
  std::uint64_t boundaries = 0;            ///< period boundaries passed, measured or missed
  std::uint64_t clock_overhead_ns = 0;     ///< one clock read, subtracted from compute
};

/// How long the loop runs: until `cycles` cycles are measured or `boundaries` period boundaries
/// have passed (a late cycle skips the boundaries it missed), whichever comes first. --duration
/// is boundaries (wall time, however slow a cycle), --cycles is cycles.
struct LoopLength {
  std::uint64_t cycles = UINT64_MAX;
  std::uint64_t boundaries = UINT64_MAX;
};

/// Runs the loop at period_ns on the calling thread into `stats` (whose histograms are allocated
/// beforehand: the loop allocates nothing).
void run_cycles(PeriodicWork& work, std::uint64_t period_ns, LoopLength length, CycleStats& stats) noexcept;

/// One pass of the curve before the loop, untimed: the loop must time periods of a curve, not an
/// interpolator that runs away (a position not finite, or a period moving over
/// kRunawayFeedRatio x V T) nor restarts of a curve that ends in under kMinPeriodsPerPass periods.
struct PassCheck {
  std::uint64_t periods = 0;
  bool ended = false;                ///< the curve ended within the pass's limit
  std::uint64_t runaway_period = 0;  ///< 1-based period that ran away, 0: none
  double runaway_move_mm = 0;        ///< its move (NaN: its position is not finite)
};
inline constexpr double kRunawayFeedRatio = 2;
inline constexpr std::uint64_t kMinPeriodsPerPass = 10;
/// Runs up to max_periods periods at most `feed_mm_s` x `period_s` each, then restarts the work.
PassCheck check_one_pass(PeriodicWork& work, double feed_mm_s, double period_s, std::uint64_t max_periods) noexcept;

}  // namespace nurbs_cyclic
