#include "cyclic_loop.hpp"

#include <time.h>

#include <algorithm>
#include <cerrno>

namespace nurbs_cyclic {
namespace {

constexpr std::uint64_t kNsPerS = 1'000'000'000;

std::uint64_t now_ns() noexcept {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::uint64_t>(t.tv_sec) * kNsPerS + static_cast<std::uint64_t>(t.tv_nsec);
}

timespec to_timespec(std::uint64_t ns) noexcept {
  return {static_cast<time_t>(ns / kNsPerS), static_cast<long>(ns % kNsPerS)};
}

/// The least of many back-to-back clock reads: what one read adds to a measured interval.
std::uint64_t clock_overhead() noexcept {
  std::uint64_t best = UINT64_MAX;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t a = now_ns(), b = now_ns();
    best = std::min(best, b - a);
  }
  return best;
}

}  // namespace

void run_cycles(PeriodicWork& work, std::uint64_t period_ns, std::uint64_t cycles, CycleStats& stats) noexcept {
  stats.clock_overhead_ns = clock_overhead();
  std::uint64_t next = now_ns() + period_ns;
  for (std::uint64_t c = 0; c < cycles; ++c) {
    const timespec wake = to_timespec(next);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr) == EINTR) {
    }
    const std::uint64_t woke = now_ns();
    const bool ended = work.period();
    const std::uint64_t done = now_ns();
    if (ended) {
      work.restart();
      ++stats.restarts;
    }
    const std::uint64_t latency = woke > next ? woke - next : 0;
    const std::uint64_t compute = done - woke > stats.clock_overhead_ns ? done - woke - stats.clock_overhead_ns : 0;
    stats.latency.add(latency);
    stats.compute.add(compute);
    stats.total.add(latency + compute);
    if (latency + compute > period_ns) {
      ++stats.overruns;
      stats.overrun_max_ns = std::max(stats.overrun_max_ns, latency + compute - period_ns);
    }
    // A servo thread that ran late does not run the periods it missed: it waits for the next
    // boundary still ahead.
    next += period_ns;
    for (const std::uint64_t t = now_ns(); next <= t; next += period_ns) ++stats.missed_periods;
  }
}

}  // namespace nurbs_cyclic
