#pragma once
// Backward and forward acceleration scans over a feed limit sampled along the arc length,
// and the time-optimal bound they give: the look-ahead planner's scans (lookahead.hpp) and
// the bound nurbs-verify measures a planned run's time against. Planning runs before motion
// and may allocate; nothing here is called per period.
//
// The feed limit v_lim(s) (chord error from curvature, normal acceleration, V_max) is known
// at samples s_0 = 0 < s_1 < ... < s_n = L. With the tangential acceleration bounded by A,
// d(v^2)/ds = 2 a lies in [-2A, 2A], so
//   backward: v_i <= sqrt(v_{i+1}^2 + 2 A (s_{i+1} - s_i))   (every slow-down starts early enough)
//   forward:  v_i <= sqrt(v_{i-1}^2 + 2 A (s_i - s_{i-1}))   (every speed-up is reachable)
// and the largest feed that meets both and the limit at every sample is the pointwise
// minimum of the two scans (the classic phase-plane construction of time-optimal feed
// scheduling, e.g. Bobrow et al. 1985, Shin and McKay 1985, for a path with a scalar
// acceleration bound).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "nurbs/arc_correction.hpp"
#include "nurbs/local_geometry.hpp"
#include "nurbs/parameter_update.hpp"
#include "nurbs/span_polynomials.hpp"

namespace nurbs {

template <class Scalar>
struct FeedSample {
  Scalar s;      ///< arc length from the start of the curve, mm (strictly increasing)
  Scalar limit;  ///< feed limit there, mm/s (> 0, or 0 where the tool must stop)
  Scalar u{0};   ///< curve parameter there (sample_feed_limit fills it; 0 where unknown)
};

/// What limits the feed at a point of the curve.
template <class Scalar>
struct FeedLimits {
  Scalar max_feed;         ///< V_max, mm/s
  Scalar chord_tolerance;  ///< e_max, mm (0: no chord limit)
  Scalar period;           ///< T, s (with the chord limit)
  Scalar normal_accel;     ///< A_n,max, mm/s^2 (0: no normal-acceleration limit)
};

/// The feed limit at curvature radius rho (mm): min(V_max, sqrt(8 e_max rho) / T (eq. 14
/// solved for V), sqrt(A_n,max rho)).
template <class Scalar>
Scalar feed_limit_at(const Scalar& rho, const FeedLimits<Scalar>& l) {
  using std::min;
  using std::sqrt;
  Scalar v = l.max_feed;
  if (l.chord_tolerance > Scalar(0)) v = min(v, chord_error_feed(rho, l.chord_tolerance, l.period));
  if (l.normal_accel > Scalar(0)) v = min(v, sqrt(l.normal_accel * rho));
  return v;
}

/// Fewest samples of a knot span in sample_feed_limit.
inline constexpr int kMinSamplesPerSpan = 4;

/// Relative gap between a sample step's 5-point Gauss-Legendre arc and the sum over its halves
/// above which the step is halved: a heavy weight or a near-stationary stretch concentrates
/// |C'| where five nodes miss it (Lookahead.AHeavyWeightOnAStationaryRunIsPlannedOnItsArc).
inline constexpr double kSampleArcAgreement = 1e-6;
/// A step whose nodes' |C'| differ by less than this factor is smooth enough for its five nodes:
/// its halves are not asked (their cost, twice the step's, is paid where |C'| varies).
inline constexpr double kSampleSpeedSpread = 2;
/// Most halvings of one knot span's sample steps: per step, and once more for a span whose
/// 5-point arc fell short of max_ds steps (the work stays bounded).
inline constexpr int kMaxSampleHalvingsPerStep = 64;
inline constexpr long kMaxSampleHalvingsPerSpan = 1L << 16;
/// A sample step this many times max_ds long is halved: a span whose 5-point arc fell short
/// still gets samples about max_ds apart (a span's speed varying within it leaves others longer).
inline constexpr double kSampleStepsOverSpacing = 8;

namespace detail {

/// A sample step's 5-point Gauss-Legendre arc and the slowest and fastest |C'| at its nodes.
template <class Scalar>
struct StepArc {
  Scalar arc, slowest, fastest;
};

template <class Scalar>
StepArc<Scalar> step_arc(const SpanPolynomials<Scalar>& poly, const std::vector<Scalar>& U, std::size_t last,
                         std::size_t span, const Scalar& lo, const Scalar& hi) {
  using std::max;
  using std::min;
  Scalar slowest = std::numeric_limits<Scalar>::infinity(), fastest(0);
  const Scalar arc = arc_length_gauss_legendre(poly, U, last, span, lo, hi, [&](const Scalar& speed) {
    slowest = min(slowest, speed);
    fastest = max(fastest, speed);
  });
  return {arc, slowest, fastest};
}

/// A sample step, and what halving it would change: `gain` orders the halvings (largest first).
template <class Scalar>
struct PendingStep {
  Scalar lo, hi;
  StepArc<Scalar> whole, left, right;
  Scalar gain;
  bool operator<(const PendingStep& other) const { return gain < other.gain; }
};

/// Cuts [a, b] of one knot span into `steps` equal parameter steps, then halves, while `budget`
/// lasts, the step whose halving changes its arc most: one whose nodes' |C'| spread over
/// kSampleSpeedSpread and whose halves' arcs disagree with it beyond kSampleArcAgreement, or one
/// longer than kSampleStepsOverSpacing max_ds. Largest change first, so that a stretch of
/// negligible arc whose speed varies by orders cannot spend the budget the curve's arc needs
/// (Lookahead.ASpeedVaryingWhereTheCurveBarelyMovesLeavesTheBudgetToItsArc). Calls
/// emit(u_end, ds) for each step left, in order.
template <class Scalar, class Emit>
void emit_resolved_steps(const SpanPolynomials<Scalar>& poly, const std::vector<Scalar>& U, std::size_t last,
                         std::size_t span, const Scalar& a, const Scalar& b, std::size_t steps, const Scalar& max_ds,
                         long budget, Emit&& emit) {
  using std::abs;
  std::vector<PendingStep<Scalar>> done, queue;  // queue: a heap on gain
  auto consider = [&](const Scalar& lo, const Scalar& hi, const StepArc<Scalar>& whole) {
    const Scalar mid = (lo + hi) * Scalar(0.5);
    const bool uneven = !(whole.fastest <= Scalar(kSampleSpeedSpread) * whole.slowest);
    const bool long_step = whole.arc > Scalar(kSampleStepsOverSpacing) * max_ds;
    if (mid > lo && mid < hi && (uneven || long_step)) {
      const StepArc<Scalar> left = step_arc(poly, U, last, span, lo, mid),
                            right = step_arc(poly, U, last, span, mid, hi);
      const Scalar halves = left.arc + right.arc, change = abs(halves - whole.arc);
      if (long_step || change > Scalar(kSampleArcAgreement) * halves) {
        queue.push_back({lo, hi, whole, left, right, long_step ? whole.arc : change});
        std::push_heap(queue.begin(), queue.end());
        return;
      }
    }
    done.push_back({lo, hi, whole, whole, whole, Scalar(0)});
  };
  Scalar lo = a;
  for (std::size_t k = 1; k <= steps; ++k) {
    const Scalar hi = k == steps ? b : a + (b - a) * Scalar(k) / Scalar(steps);
    consider(lo, hi, step_arc(poly, U, last, span, lo, hi));
    lo = hi;
  }
  for (; !queue.empty() && budget > 0; --budget) {
    std::pop_heap(queue.begin(), queue.end());
    const PendingStep<Scalar> step = queue.back();
    queue.pop_back();
    const Scalar mid = (step.lo + step.hi) * Scalar(0.5);
    consider(step.lo, mid, step.left);
    consider(mid, step.hi, step.right);
  }
  done.insert(done.end(), queue.begin(), queue.end());
  std::sort(done.begin(), done.end(), [](const auto& x, const auto& y) { return x.lo < y.lo; });
  for (const auto& step : done) emit(step.hi, step.whole.arc);
}

}  // namespace detail

/// The feed limit sampled along the curve: every knot span cut into equal parameter steps,
/// enough that no step is longer than `max_ds` (mm) of arc, each sample at its arc length
/// (5-point Gauss-Legendre per step) with the limit of its curvature (eq. 15:
/// rho = |C'|^3 / |C' x C''|; a point where |C'| = 0 gets limit 0, the tool stops there).
template <class Scalar>
std::vector<FeedSample<Scalar>> sample_feed_limit(const NurbsCurve<Scalar>& curve, const FeedLimits<Scalar>& limits,
                                                  const Scalar& max_ds) {
  using std::ceil;
  if (!(max_ds > Scalar(0))) throw std::invalid_argument("sample_feed_limit: the sample spacing must be > 0");
  const SpanPolynomials<Scalar> poly(curve);
  const auto& U = curve.knots();
  const std::size_t p = static_cast<std::size_t>(curve.degree()), last = curve.n();
  auto limit_at = [&](const Scalar& u, std::size_t span) {
    const LocalGeometry<Scalar> g = local_geometry(poly.derivatives(u, span));
    if (!(g.speed > Scalar(0))) return Scalar(0);
    return feed_limit_at(curvature_radius(g), limits);
  };
  std::vector<FeedSample<Scalar>> out{{Scalar(0), limit_at(curve.u_begin(), p), curve.u_begin()}};
  Scalar s(0);
  for (std::size_t span = p; span <= last; ++span) {
    const Scalar a = U[span], b = U[span + 1];
    // A span of no length, or one where the curve stands still (whatever rounding makes of
    // |C'| there): no arc, no sample.
    if (!(b > a) || is_stationary_span(curve, span)) continue;
    const Scalar span_arc = arc_length_gauss_legendre(poly, U, last, span, a, b);
    // At least kMinSamplesPerSpan: a span shorter than max_ds still shows what its
    // curvature does between its ends.
    const auto steps = static_cast<std::size_t>(std::max(Scalar(kMinSamplesPerSpan), ceil(span_arc / max_ds)));
    const long budget = static_cast<long>(steps) * kMaxSampleHalvingsPerStep + kMaxSampleHalvingsPerSpan;
    detail::emit_resolved_steps(poly, U, last, span, a, b, steps, max_ds, budget,
                                [&](const Scalar& hi, const Scalar& ds) {
                                  // A stationary stretch (no arc), or one shorter than the
                                  // resolution of s: no sample.
                                  if (!(s + ds > s)) return;
                                  s += ds;
                                  out.push_back({s, limit_at(hi, span), hi});
                                });
  }
  return out;
}

/// The limits made to hold over a whole period's step, not only at its start: sample i gets
/// the largest v such that no sample within v T of arc on either side has a limit below v
/// (a period at feed v covers v T, so the chord of its step deviates by at most
/// (v T)^2 kappa_max / 8 <= e_max over the arc it covers: the bound chord-exact uses, eq. 14
/// with kappa taken over the step rather than at its start). The window shrinks with the
/// feed, so the tool can still come close to a point where it must stop (limit 0): at
/// distance d from it the feed is d / T, one period away.
///
/// Sample j allows v at sample i exactly when v <= limit_j or v <= d_ij / T (it lies outside
/// the window), so v_i = min over j of max(limit_j, d_ij / T): a lower envelope of
/// flat-bottomed cones, computed from each side with a stack. Looking left from i, a sample
/// with a higher limit than a later one never wins again (the later is nearer and lower), so
/// the stack holds limits rising towards i and distances falling: max(limit, d / T) along it
/// falls then rises, and a binary search finds its least. O(n log n), where walking the
/// window costs the samples within one period's arc for each sample (samples bunch up where
/// the parametrisation is slow, which made that quadratic).
template <class Scalar>
std::vector<FeedSample<Scalar>> widen_feed_limit(const std::vector<FeedSample<Scalar>>& samples, const Scalar& period) {
  const std::size_t n = samples.size();
  std::vector<FeedSample<Scalar>> out = samples;
  std::vector<std::size_t> stack;
  stack.reserve(n);
  // One side: `order(k)` the k-th sample walking away from the other side, `distance(i, j)`
  // the arc from j (already passed) to i.
  auto sweep = [&](auto order, auto distance) {
    stack.clear();
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = order(k);
      const Scalar limit = samples[i].limit;
      if (!stack.empty()) {
        // First stack entry whose limit reaches its distance term; before it the distance wins.
        std::size_t lo = 0, hi = stack.size();
        while (lo < hi) {
          const std::size_t mid = (lo + hi) / 2;
          const std::size_t j = stack[mid];
          if (samples[j].limit >= distance(i, j) / period)
            hi = mid;
          else
            lo = mid + 1;
        }
        Scalar best = out[i].limit;
        if (lo < stack.size()) best = std::min(best, samples[stack[lo]].limit);
        if (lo > 0) best = std::min(best, distance(i, stack[lo - 1]) / period);
        out[i].limit = best;
      }
      while (!stack.empty() && samples[stack.back()].limit >= limit) stack.pop_back();
      stack.push_back(i);
    }
  };
  sweep([](std::size_t k) { return k; }, [&](std::size_t i, std::size_t j) { return samples[i].s - samples[j].s; });
  sweep([&](std::size_t k) { return n - 1 - k; },
        [&](std::size_t i, std::size_t j) { return samples[j].s - samples[i].s; });
  return out;
}

/// The feeds at the samples after the backward and forward scans with acceleration bound
/// `accel` (mm/s^2), starting at `v_start` and ending at `v_end` (mm/s, each capped by the
/// limit at its end). Throws std::invalid_argument on unordered samples, a negative or
/// non-finite limit, or accel <= 0.
template <class Scalar>
std::vector<Scalar> scan_feed(const std::vector<FeedSample<Scalar>>& samples, const Scalar& accel,
                              const Scalar& v_start, const Scalar& v_end) {
  using std::isfinite;
  using std::min;
  using std::sqrt;
  if (samples.size() < 2) throw std::invalid_argument("scan_feed: needs at least two samples");
  if (!(accel > Scalar(0)) || !isfinite(accel)) throw std::invalid_argument("scan_feed: acceleration must be > 0");
  if (!(v_start >= Scalar(0)) || !(v_end >= Scalar(0)) || !isfinite(v_start) || !isfinite(v_end))
    throw std::invalid_argument("scan_feed: start and end feeds must be finite and >= 0");
  const std::size_t n = samples.size();
  std::vector<Scalar> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Scalar lim = samples[i].limit;
    if (!(lim >= Scalar(0)) || !isfinite(lim))
      throw std::invalid_argument("scan_feed: sample " + std::to_string(i) + ": limit must be finite and >= 0");
    if (i > 0 && !(samples[i].s > samples[i - 1].s))
      throw std::invalid_argument("scan_feed: sample " + std::to_string(i) + ": arc length does not increase");
    v[i] = lim;
  }
  v[0] = min(v[0], v_start);
  v[n - 1] = min(v[n - 1], v_end);
  for (std::size_t i = n - 1; i-- > 0;)
    v[i] = min(v[i], sqrt(v[i + 1] * v[i + 1] + Scalar(2) * accel * (samples[i + 1].s - samples[i].s)));
  for (std::size_t i = 1; i < n; ++i)
    v[i] = min(v[i], sqrt(v[i - 1] * v[i - 1] + Scalar(2) * accel * (samples[i].s - samples[i - 1].s)));
  return v;
}

/// A lower bound on the time of any motion along the samples that keeps |a| <= accel and
/// the feed at or below the limit at each sample, starting and ending at the given feeds
/// (s). Between two samples only their feeds constrain the motion, so the fastest crossing
/// accelerates at +A and then brakes at -A (a "tent" in the phase plane): its time is taken
/// for every interval. Every motion the real limit allows (it also holds between the
/// samples) meets these weaker constraints, so none is faster: the bound holds for any
/// sampling, and tightens as the sampling gets finer. No jerk limit enters: a jerk-limited
/// profile cannot beat it either.
template <class Scalar>
Scalar time_optimal_bound(const std::vector<FeedSample<Scalar>>& samples, const Scalar& accel, const Scalar& v_start,
                          const Scalar& v_end) {
  using std::sqrt;
  const std::vector<Scalar> v = scan_feed(samples, accel, v_start, v_end);
  Scalar t(0);
  for (std::size_t i = 0; i + 1 < v.size(); ++i) {
    const Scalar ds = samples[i + 1].s - samples[i].s;
    const Scalar a = v[i], b = v[i + 1];
    // Peak of the tent: a^2 + 2 A x = b^2 + 2 A (ds - x). The scans keep |b^2 - a^2| <=
    // 2 A ds, so 0 <= x <= ds (clamped against rounding).
    Scalar peak2 = (a * a + b * b) * Scalar(0.5) + accel * ds;
    if (peak2 < a * a) peak2 = a * a;
    if (peak2 < b * b) peak2 = b * b;
    const Scalar peak = sqrt(peak2);
    t += ((peak - a) + (peak - b)) / accel;
  }
  return t;
}

}  // namespace nurbs
