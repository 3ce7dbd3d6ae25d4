#include "cyclic_loop.hpp"

#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>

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

void run_cycles(PeriodicWork& work, std::uint64_t period_ns, LoopLength length, CycleStats& stats) noexcept {
  stats.clock_overhead_ns = clock_overhead();
  std::uint64_t next = now_ns() + period_ns;
  for (std::uint64_t c = 0; c < length.cycles && stats.boundaries < length.boundaries; ++c) {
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
    ++stats.boundaries;
    for (const std::uint64_t t = now_ns(); next <= t; next += period_ns) {
      ++stats.missed_periods;
      ++stats.boundaries;
    }
  }
}

PassCheck check_one_pass(PeriodicWork& work, double feed_mm_s, double period_s, std::uint64_t max_periods) noexcept {
  PassCheck pass;
  const double max_move = kRunawayFeedRatio * feed_mm_s * period_s;
  nurbs::Vec3<double> at;
  while (pass.periods < max_periods && !pass.ended) {
    pass.ended = work.period();
    ++pass.periods;
    const nurbs::Vec3<double> next = work.last().position;
    // The first period's start is not reported: its own position must be finite.
    const double move = pass.periods == 1 ? next.x * 0 + next.y * 0 + next.z * 0
                                          : std::hypot(next.x - at.x, next.y - at.y, next.z - at.z);
    if (!(move <= max_move)) {  // NaN too
      pass.runaway_period = pass.periods;
      pass.runaway_move_mm = move;
      break;
    }
    at = next;
  }
  work.restart();
  return pass;
}

}  // namespace nurbs_cyclic
