#pragma once
// The operating system's own wake-up latency in the same session: Debian's cyclictest (rt-tests)
// with the same period, priority, CPU and duration, read from its --json. Our maximum total
// minus its maximum latency is the interpolator's share of the worst case; the same at p99 is
// the share where rare stalls (a hypervisor's) make the two maxima incomparable.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "realtime.hpp"

namespace nurbs_cyclic {

struct CyclictestResult {
  std::string command;
  std::uint64_t cycles = 0;
  double min_us = 0, avg_us = 0, max_us = 0;
  double p99_us = 0;                        ///< from the histogram: a bin's upper edge, at most max_us
  std::vector<std::uint64_t> histogram_us;  ///< counts per 1 us bin up to kCyclictestHistogramUs
};

/// cyclictest's histogram range, us (-h): longer latencies are its overflows; its max is exact.
inline constexpr int kCyclictestHistogramUs = 10000;

/// The latency at or below which a fraction q of cyclictest's cycles fall, us: the upper edge of
/// its 1 us bin (bin b holds [b, b + 1) us), never above max_us; max_us when q reaches past the
/// histogram into its overflows.
double cyclictest_percentile_us(const std::vector<std::uint64_t>& histogram_us, std::uint64_t cycles, double max_us,
                                double q);

/// Runs cyclictest for `seconds` at `period_ns` with the thread's request (no real-time request:
/// priority 0, SCHED_OTHER, no mlockall). Nothing when cyclictest is missing or fails; `error`
/// says why.
std::optional<CyclictestResult> run_cyclictest(std::uint64_t period_ns, double seconds, const RealtimeRequest& request,
                                               std::string& error);

}  // namespace nurbs_cyclic
