#pragma once
// The look-ahead planner: a jerk-limited feed profile s(t) under a feed limit sampled along
// the arc length (feed_scan.hpp). Runs before motion, on the whole curve; allocates, may
// throw. The interpolator then reads s(t) period by period (lookahead.hpp).
//
// 1. Critical points: the start, the end, and every local minimum of the limit (both ends
//    of a flat minimum), where the feed must come down to the limit.
// 2. Backward and forward scans over the critical points: where the S-curve (s_curve.hpp)
//    from one critical feed cannot reach the next within their distance, the higher one is
//    lowered to what can (so every slow-down starts early enough).
// 3. Between two critical points, an S-curve up to the highest feed the distance allows
//    (at most the largest limit between them), a cruise, an S-curve down.
// 4. Check the profile at every sample between; where it exceeds the limit, the worst
//    sample of each stretch above it becomes a critical point too, and 2-4 repeat.
// Every join has zero acceleration, so the jerk is bounded by J and the acceleration by A
// everywhere, and the profile meets the limit at every sample.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "nurbs/feed_scan.hpp"
#include "nurbs/s_curve.hpp"

namespace nurbs {

/// A stretch of constant jerk: s(tau) = s0 + v0 tau + a0 tau^2 / 2 + jerk tau^3 / 6.
template <class Scalar>
struct ProfilePhase {
  Scalar t0;        ///< start time, s
  Scalar duration;  ///< s
  Scalar s0, v0, a0, jerk;
  Scalar s_at(const Scalar& tau) const noexcept {
    return s0 + tau * (v0 + tau * (a0 * Scalar(0.5) + tau * jerk / Scalar(6)));
  }
  Scalar v_at(const Scalar& tau) const noexcept { return v0 + tau * (a0 + tau * jerk * Scalar(0.5)); }
  Scalar a_at(const Scalar& tau) const noexcept { return a0 + tau * jerk; }
};

/// The planned motion.
template <class Scalar>
struct FeedProfile {
  std::vector<ProfilePhase<Scalar>> phases;
  Scalar duration{0};              ///< machining time, s
  Scalar length{0};                ///< arc length, mm
  std::size_t critical_points{0};  ///< after the refinement rounds
  int rounds{0};                   ///< refinement rounds (step 4) the plan took
};

/// Bounds of a planned motion.
template <class Scalar>
struct MotionLimits {
  Scalar accel;       ///< A_max, mm/s^2 (> 0)
  Scalar jerk;        ///< J_max, mm/s^3 (> 0)
  Scalar start_feed;  ///< mm/s (>= 0; capped by the limit at the start)
  Scalar end_feed;    ///< mm/s (>= 0; capped by the limit at the end)
};

/// Raised when the start or end feed cannot be kept: above the feed limit where it applies,
/// or too far from the other end's feed for the curve's length under A_max and J_max.
class InfeasibleMotion : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Refinement rounds that add the worst sample of every run above the limit; after them a
/// round adds every sample of such a run (a staircase of S-curves from sample to sample,
/// slower but certain: a piece with no sample inside has nothing to exceed). Needed where
/// the limit falls steeply right after a critical point (towards a point where |C'| -> 0),
/// which an S-curve starting at zero acceleration cannot follow.
inline constexpr int kWorstSampleRounds = 16;

/// Most refinement rounds (the staircase rounds converge long before).
inline constexpr int kMaxPlanRounds = 200;

namespace detail {

/// Appends the S-curve from v0 to v1 starting at (t, s) with zero acceleration; returns the
/// time at its end and advances s.
template <class Scalar>
Scalar append_s_curve(std::vector<ProfilePhase<Scalar>>& out, Scalar t, Scalar& s, const Scalar& v0, const Scalar& v1,
                      const MotionLimits<Scalar>& m) {
  const SCurve<Scalar> c = s_curve(v0, v1, m.accel, m.jerk);
  if (!(c.duration > Scalar(0))) return t;
  const Scalar sign = v1 > v0 ? Scalar(1) : Scalar(-1);
  const Scalar j = c.peak_accel / c.ramp;  // J, or the jerk of the shorter triangle
  const Scalar durations[3] = {c.ramp, c.hold, c.ramp};
  const Scalar jerks[3] = {sign * j, Scalar(0), -sign * j};
  Scalar v = v0, a(0);
  for (int k = 0; k < 3; ++k) {
    if (!(durations[k] > Scalar(0))) continue;
    const ProfilePhase<Scalar> p{t, durations[k], s, v, a, jerks[k]};
    out.push_back(p);
    t += durations[k];
    s = p.s_at(durations[k]);
    v = p.v_at(durations[k]);
    a = k == 2 ? Scalar(0) : p.a_at(durations[k]);
  }
  return t;
}

/// The feed of the profile at arc length x: phases in order, the cursor moves forward only.
/// Newton on s(tau) = x from the phase's middle, safeguarded by bisection (s is monotone
/// within a phase); stops at the resolution of s or of tau.
template <class Scalar>
Scalar feed_at_arc(const std::vector<ProfilePhase<Scalar>>& phases, std::size_t& cursor, const Scalar& x) {
  using std::abs;
  using std::max;
  while (cursor + 1 < phases.size() && phases[cursor].s_at(phases[cursor].duration) < x) ++cursor;
  const ProfilePhase<Scalar>& p = phases[cursor];
  if (p.jerk == Scalar(0) && p.a0 == Scalar(0)) return p.v0;  // a cruise
  const Scalar s_resolution = Scalar(8) * std::numeric_limits<Scalar>::epsilon() * max(abs(x), Scalar(1e-300));
  Scalar lo(0), hi = p.duration, tau = p.duration * Scalar(0.5);
  for (int i = 0; i < 60; ++i) {
    const Scalar f = p.s_at(tau) - x;
    if (abs(f) <= s_resolution) break;
    (f < Scalar(0) ? lo : hi) = tau;
    const Scalar v = p.v_at(tau);
    Scalar next = v > Scalar(0) ? tau - f / v : Scalar(-1);
    if (!(next > lo && next < hi)) next = (lo + hi) * Scalar(0.5);
    if (!(abs(next - tau) > p.duration * Scalar(1e-15))) {
      tau = next;
      break;
    }
    tau = next;
  }
  return p.v_at(tau);
}

}  // namespace detail

/// Plans the jerk-limited profile over the samples (s_0 = 0 ... s_n = L, limits >= 0).
/// Throws std::invalid_argument on bad limits or samples.
template <class Scalar>
FeedProfile<Scalar> plan_feed_profile(const std::vector<FeedSample<Scalar>>& samples, const MotionLimits<Scalar>& m) {
  using std::isfinite;
  using std::max;
  using std::min;
  if (!(m.accel > Scalar(0)) || !isfinite(m.accel)) throw std::invalid_argument("accel must be a finite number > 0");
  if (!(m.jerk > Scalar(0)) || !isfinite(m.jerk)) throw std::invalid_argument("jerk must be a finite number > 0");
  if (!(m.start_feed >= Scalar(0)) || !isfinite(m.start_feed) || !(m.end_feed >= Scalar(0)) || !isfinite(m.end_feed))
    throw std::invalid_argument("start and end feeds must be finite numbers >= 0");
  // The same validation as the acceleration scans (ordered samples, finite limits >= 0).
  (void)scan_feed(samples, m.accel, m.start_feed, m.end_feed);
  const std::size_t n = samples.size();
  std::vector<Scalar> limit(n);
  for (std::size_t i = 0; i < n; ++i) limit[i] = samples[i].limit;
  auto infeasible = [](const char* which, const Scalar& feed, const char* why, const Scalar& most) {
    throw InfeasibleMotion(std::string(which) + " feed " + std::to_string(static_cast<double>(feed)) + " mm/s " + why +
                           " (at most " + std::to_string(static_cast<double>(most)) + " mm/s)");
  };
  // A relative slack of 1e-12 lets a start feed equal to V_max pass the rounding of the limit.
  if (m.start_feed > limit[0] * (1 + Scalar(1e-12)))
    infeasible("start", m.start_feed, "is above the feed limit at the start of the curve", limit[0]);
  if (m.end_feed > limit[n - 1] * (1 + Scalar(1e-12)))
    infeasible("end", m.end_feed, "is above the feed limit at the end of the curve", limit[n - 1]);
  limit[0] = m.start_feed;
  limit[n - 1] = m.end_feed;

  // The least feed a piece plans between its ends, as the other variants' floor
  // (kMinFeedFraction): a thousandth of the largest limit. Limits below it (near a point
  // where |C'| -> 0) are met only at the critical points, where the tool may stop.
  const Scalar crawl = *std::max_element(limit.begin(), limit.end()) * Scalar(1e-3);

  // 1. Critical points.
  std::vector<std::size_t> critical{0};
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const bool left = limit[i] < limit[i - 1], left_eq = limit[i] <= limit[i - 1];
    const bool right = limit[i] < limit[i + 1], right_eq = limit[i] <= limit[i + 1];
    if ((left && right_eq) || (left_eq && right)) critical.push_back(i);
  }
  critical.push_back(n - 1);

  // The largest limit between two samples (inclusive), for the cap of a piece's peak: a
  // sparse table would be faster, but a piece is scanned once per round anyway (step 4).
  auto largest_limit = [&](std::size_t a, std::size_t b) {
    Scalar top(0);
    for (std::size_t i = a; i <= b; ++i) top = max(top, limit[i]);
    return top;
  };

  FeedProfile<Scalar> plan;
  plan.length = samples[n - 1].s;
  std::vector<Scalar> v;
  struct CachedPiece {
    std::size_t b;
    Scalar va, vb;
    std::vector<ProfilePhase<Scalar>> phases;  ///< from t = 0
    Scalar duration;
    std::vector<std::size_t> worst;  ///< samples above the limit, the worst of each run
  };
  std::unordered_map<std::size_t, CachedPiece> cache;  // by the piece's first sample
  for (int round = 1;; ++round) {
    // 2. Scans over the critical points.
    const std::size_t c = critical.size();
    v.resize(c);
    for (std::size_t i = 0; i < c; ++i) v[i] = limit[critical[i]];
    auto distance = [&](std::size_t i) { return samples[critical[i + 1]].s - samples[critical[i]].s; };
    for (std::size_t i = c - 1; i-- > 0;)
      if (v[i] > v[i + 1]) v[i] = s_curve_reach(v[i + 1], distance(i), m.accel, m.jerk, v[i]);
    for (std::size_t i = 0; i + 1 < c; ++i)
      if (v[i + 1] > v[i]) v[i + 1] = s_curve_reach(v[i], distance(i), m.accel, m.jerk, v[i + 1]);
    if (v[0] < m.start_feed * (1 - Scalar(1e-12)))
      infeasible("start", m.start_feed, "cannot come down in time to the limits ahead under A_max and J_max", v[0]);
    if (v[c - 1] < m.end_feed * (1 - Scalar(1e-12)))
      infeasible("end", m.end_feed, "cannot be reached in time from the limits before it under A_max and J_max",
                 v[c - 1]);
    v[0] = m.start_feed;
    v[c - 1] = m.end_feed;
    // A minimum the scans pushed below its limit lies on a neighbour's slow-down or
    // speed-up: holding zero acceleration there would put a shoulder into that S-curve.
    // Drop such minima once (the first round); the check of step 4 puts back any that the
    // merged piece then exceeds.
    if (round == 1) {
      std::size_t kept = 1;
      for (std::size_t i = 1; i + 1 < c; ++i)
        if (!(v[i] < limit[critical[i]])) critical[kept] = critical[i], v[kept] = v[i], ++kept;
      critical[kept] = critical[c - 1], v[kept] = v[c - 1], ++kept;
      if (kept < c) {
        critical.resize(kept);
        --round;  // the same round, on the binding minima only
        continue;
      }
    }

    // 3. The pieces, and 4. their check against the limit. A piece whose ends and feeds
    // are those of the round before is taken from the cache (its phases start at t = 0).
    plan.phases.clear();
    Scalar t(0);
    std::vector<std::size_t> added;
    std::unordered_map<std::size_t, CachedPiece> next_cache;
    for (std::size_t i = 0; i + 1 < c; ++i) {
      const std::size_t a = critical[i], b = critical[i + 1];
      const Scalar d = distance(i), va = v[i], vb = v[i + 1];
      if (auto hit = cache.find(a);
          hit != cache.end() && hit->second.b == b && hit->second.va == va && hit->second.vb == vb) {
        CachedPiece& cp = hit->second;
        for (ProfilePhase<Scalar> ph : cp.phases) {
          ph.t0 += t;
          plan.phases.push_back(ph);
        }
        t += cp.duration;
        added.insert(added.end(), cp.worst.begin(), cp.worst.end());
        next_cache.emplace(a, std::move(cp));
        continue;
      }
      const Scalar low = max(va, vb);
      Scalar cap = max(largest_limit(a, b), low);
      if (cap < crawl) cap = max(crawl, low);
      auto fits = [&](const Scalar& peak) {
        return s_curve(va, peak, m.accel, m.jerk).distance + s_curve(peak, vb, m.accel, m.jerk).distance <= d;
      };
      Scalar peak = cap;
      if (!fits(cap)) {
        Scalar lo = low, hi = cap;
        for (int k = 0; k < 200 && hi - lo > (hi + lo) * Scalar(1e-15); ++k) {
          const Scalar mid = (lo + hi) * Scalar(0.5);
          (fits(mid) ? lo : hi) = mid;
        }
        peak = lo;
      }
      if (!(peak > Scalar(0))) peak = cap;
      CachedPiece cp{b, va, vb, {}, Scalar(0), {}};
      std::vector<ProfilePhase<Scalar>>& piece = cp.phases;
      Scalar s = samples[a].s, tp(0);
      tp = detail::append_s_curve(piece, tp, s, va, peak, m);
      const Scalar cruise = (d - (s - samples[a].s) - s_curve(peak, vb, m.accel, m.jerk).distance) / peak;
      if (cruise > Scalar(0)) {
        piece.push_back({tp, cruise, s, peak, Scalar(0), Scalar(0)});
        tp += cruise;
        s += peak * cruise;
      }
      tp = detail::append_s_curve(piece, tp, s, peak, vb, m);
      cp.duration = tp;
      if (!piece.empty()) {  // else a piece of no length (two samples at one feed)
        // 4. The samples strictly inside the piece where the excess over the limit peaks
        // (each run of samples above the limit gives its worst one).
        std::size_t cursor = 0, run_worst = 0;
        Scalar run_excess(0);
        for (std::size_t k = a + 1; k <= b; ++k) {
          Scalar excess(0);
          bool over = false;
          if (k < b) {
            const Scalar lim = max(limit[k], crawl);
            excess = detail::feed_at_arc(piece, cursor, samples[k].s) - lim;
            over = excess > Scalar(1e-9) * max(lim, Scalar(1));
          }
          if (over && round > kWorstSampleRounds) cp.worst.push_back(k);  // the whole run
          if (over && excess > run_excess) run_worst = k, run_excess = excess;
          if (!over && run_worst != 0) {
            if (round <= kWorstSampleRounds) cp.worst.push_back(run_worst);
            run_worst = 0;
            run_excess = Scalar(0);
          }
        }
      }
      added.insert(added.end(), cp.worst.begin(), cp.worst.end());
      for (ProfilePhase<Scalar> ph : piece) {
        ph.t0 += t;
        plan.phases.push_back(ph);
      }
      t += cp.duration;
      next_cache.emplace(a, std::move(cp));
    }
    cache.swap(next_cache);
    plan.duration = t;
    plan.rounds = round;
    plan.critical_points = c;
    if (added.empty()) break;
    if (round == kMaxPlanRounds)
      throw std::runtime_error("plan_feed_profile: no plan within the limit after " + std::to_string(round) +
                               " rounds (" + std::to_string(added.size()) + " pieces still above it)");
    critical.insert(critical.end(), added.begin(), added.end());
    std::sort(critical.begin(), critical.end());
  }
  return plan;
}

}  // namespace nurbs
