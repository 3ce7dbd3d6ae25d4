#include "nurbs_verify/certified_foot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <type_traits>

#include "nurbs_verify/certified_model.hpp"
#include "wide_interval.hpp"
// After wide_interval.hpp: its rounding of the wide bounds is the one foot_places.hpp calls.
#include "foot_places.hpp"

namespace nurbs_verify {
namespace {

/// Newton steps on h' a box takes towards its probe (from its parent's probe, a hint or its
/// midpoint): quadratic convergence, so a box beside a converged probe takes one.
constexpr int kFootNewtonSteps = 4;

template <class I>
struct Box {
  using B = BoundOf<I>;
  std::size_t span;  ///< index into the finder's spans
  double lo, hi;
  B lower;                 ///< the distance is at least this over the box
  bool evaluated = false;  ///< lower from the box's own enclosure, not only its span's hull
  double probe = 0;        ///< a point of it whose distance was enclosed
  double start = std::numeric_limits<double>::quiet_NaN();  ///< where Newton starts, if inside
  B probe_hi = B(std::numeric_limits<double>::infinity());
  bool operator<(const Box& o) const { return lower > o.lower; }  // a min-heap on the lower bound
};

/// A lower bound of Q's distance to the box [min, max] (enclosures of its corners, all about one
/// origin), outward rounded.
template <class I>
BoundOf<I> distance_to_box(const Vec3Of<I>& Q, const Vec3Of<I>& min, const Vec3Of<I>& max) {
  using B = BoundOf<I>;
  I gap2(0.0);
  const std::array<const I*, 3> q{&Q.x, &Q.y, &Q.z}, lo{&min.x, &min.y, &min.z}, hi{&max.x, &max.y, &max.z};
  for (int c = 0; c < 3; ++c) {
    const I below = *lo[c] - *q[c], above = *q[c] - *hi[c];
    gap2 += boost::numeric::square(I(std::max({B(0), B(below.lower()), B(above.lower())})));
  }
  return sqrt(gap2).lower();
}

/// The same for doubles: q and the box's corners exact.
template <class I>
BoundOf<I> distance_to_box(const std::array<double, 3>& q, const std::array<double, 3>& min,
                           const std::array<double, 3>& max) {
  const auto exact = [](const std::array<double, 3>& p) { return Vec3Of<I>{I(p[0]), I(p[1]), I(p[2])}; };
  return distance_to_box(exact(q), exact(min), exact(max));
}

}  // namespace

CertifiedFootFinder::CertifiedFootFinder(const CertifiedCurve& curve) : curve_(curve) {
  const std::size_t p = curve.degree();
  for (double u = curve.u_begin(); u < curve.u_end();) {
    const std::size_t s = curve.span_of(u);
    Span span{s, curve.knot(s), std::min(curve.knot(s + 1), curve.u_end()), {}, {}};
    span.min = span.max = curve.control_point(s - p);
    for (std::size_t i = s - p; i <= s; ++i)
      for (int c = 0; c < 3; ++c) {
        span.min[c] = std::min(span.min[c], curve.control_point(i)[c]);
        span.max[c] = std::max(span.max[c], curve.control_point(i)[c]);
      }
    spans_.push_back(span);
    u = span.hi;
  }
}

/// The most boxes a position's search evaluates in each arithmetic.
template <class I>
constexpr std::size_t kMaxBoxes = std::is_same_v<I, Interval> ? kCertifiedFootMaxBoxes : kWideFootMaxBoxes;

Enclosure CertifiedFootFinder::distance_at(double u, const std::array<double, 3>& q) const {
  const IntervalRounding upward;
  const std::size_t s = curve_.span_of(u);
  const auto& o = curve_.control_point(s - curve_.degree());
  const IntervalVec3 Q = relative_to(q, o);
  const Interval d = norm(curve_.evaluate(s, u, u, o).c - Q);
  return {d.lower(), d.upper()};
}

std::vector<CertifiedFoot> CertifiedFootFinder::closest_ties(const std::array<double, 3>& q, double tie_mm, double hint,
                                                             IntervalPrecision precision) const {
  return precision == IntervalPrecision::kWide ? search<WideInterval>(q, tie_mm, hint)
                                               : search<Interval>(q, tie_mm, hint);
}

template <class I>
std::vector<CertifiedFoot> CertifiedFootFinder::search(const std::array<double, 3>& q, double tie_mm,
                                                       double hint) const {
  using B = BoundOf<I>;
  using V = Vec3Of<I>;
  const IntervalRounding upward;
  std::size_t boxes = 0;
  B best(std::numeric_limits<double>::infinity());  // the smallest distance's upper end so far
  std::priority_queue<Box<I>> open;
  for (std::size_t i = 0; i < spans_.size(); ++i) {  // a span's lower bound: q to its hull's box
    Box<I> span{i, spans_[i].lo, spans_[i].hi, distance_to_box<I>(q, spans_[i].min, spans_[i].max)};
    span.start = hint;
    open.push(span);
  }
  // A box's own bounds: its lower bound (natural extension met with the second-order forms of
  // h = |C - q|^2 about its probe and its ends) and its probe, where Newton on h' from the box's
  // start settles (the foot, in the box that holds it), whose distance is enclosed.
  const auto evaluate = [&](Box<I>& b) {
    const Span& sp = spans_[b.span];
    const auto& o = curve_.control_point(sp.span - curve_.degree());
    const V Q = relative_to<I>(q, o);
    ++boxes;
    if (b.lo < b.hi &&
        best < std::numeric_limits<double>::infinity()) {  // far from the best point: its Bezier hull drops it
      const auto [min, max] = curve_.piece_box<I>(sp.span, b.lo, b.hi, o);
      const B hull = distance_to_box(Q, min, max);
      if (hull > best + tie_mm) {
        b.lower = std::max(b.lower, hull);
        b.probe_hi = B(std::numeric_limits<double>::infinity());
        b.evaluated = true;
        return;
      }
    }
    const CertifiedPointOf<I> box = curve_.evaluate<I>(sp.span, b.lo, b.hi, o);
    const V v = box.c - Q;
    B lower = norm(v).lower();
    b.probe = b.lo;
    I d_probe = norm(v);  // a point box: its one point is its probe
    if (b.lo < b.hi) {
      const I h2 = I(2.0) * (dot(box.d1, box.d1) + dot(v, box.d2));  // h'' = 2 (C'.C' + (C - q).C'')
      double u = b.start > b.lo && b.start < b.hi ? b.start : b.lo + (b.hi - b.lo) / 2;
      CertifiedPointOf<I> at_probe = curve_.evaluate<I>(sp.span, u, u, o);
      for (int step = 0; step < kFootNewtonSteps; ++step) {  // Newton on h' (halves of h', h'')
        const V vu = at_probe.c - Q;
        const double slope = nearest_double(median(dot(vu, at_probe.d1))),
                     bend = nearest_double(median(dot(at_probe.d1, at_probe.d1) + dot(vu, at_probe.d2)));
        const double next = u - slope / bend;
        if (!(bend > 0 && next > b.lo && next < b.hi) || next == u) break;
        u = next;
        at_probe = curve_.evaluate<I>(sp.span, u, u, o);
      }
      b.probe = u;
      // The forms about the probe and about each end, minimised exactly: about the probe (h'
      // nearly 0 there, the foot's box) the bound is within h'^2 / (2 h'') of the minimum; about
      // an end, a box beside the foot (h convex over it, growing away from the foot) has its
      // minimum at that end, which the form there finds exactly.
      d_probe = norm(at_probe.c - Q);
      for (const double e : {u, b.lo, b.hi}) {
        const CertifiedPointOf<I> at_e = e == u ? at_probe : curve_.evaluate<I>(sp.span, e, e, o);
        const V ve = at_e.c - Q;
        const I from_e((I(b.lo) - I(e)).lower(), (I(b.hi) - I(e)).upper());
        const B e_lower = -second_order_upper(I(-dot(ve, ve)), I(-(I(2.0) * dot(ve, at_e.d1))), I(-h2), from_e);
        if (e_lower > 0) lower = std::max(lower, B(sqrt(I(e_lower)).lower()));
        // An end as close as the probe is the probe: a foot on a knot or the domain's end is
        // found there exactly, not a rounding away from it.
        if (const I d_e = norm(ve); e != u && d_e.upper() <= d_probe.upper()) b.probe = e, d_probe = d_e;
      }
    }
    b.probe_hi = d_probe.upper();
    best = std::min(best, d_probe.upper());
    b.lower = std::max(b.lower, std::min(lower, B(d_probe.lower())));
    b.evaluated = true;
  };
  std::vector<Box<I>> settled;
  while (!open.empty() && boxes < kMaxBoxes<I>) {
    Box<I> top = open.top();
    if (top.lower > best + tie_mm) break;  // neither the minimum nor a tie is left
    open.pop();
    if (!top.evaluated) {
      evaluate(top);
      open.push(top);
      continue;
    }
    const double m = top.lo + (top.hi - top.lo) / 2;
    if (top.lower >= top.probe_hi - kCertifiedFootWidthMm || !(m > top.lo && m < top.hi)) {
      settled.push_back(top);  // its minimum is decided: it is a place, or a part of one
      continue;
    }

    // A narrow box about the probe (its form's slack falls as its width cubed), the rest beside it.
    const double p = top.probe, reach = (top.hi - top.lo) / 32;
    std::vector<std::pair<double, double>> parts;
    if (p - reach > top.lo && p + reach < top.hi)
      parts = {{top.lo, p - reach}, {p - reach, p + reach}, {p + reach, top.hi}};
    else
      parts = {{top.lo, m}, {m, top.hi}};
    for (const auto& [lo, hi] : parts) {
      Box<I> child{top.span, lo, hi, top.lower};
      child.start = top.probe;  // Newton goes on from where the parent's stopped, if inside
      evaluate(child);
      if (child.lower <= best + tie_mm) open.push(child);
    }
  }
  while (!open.empty() && open.top().lower <= best + tie_mm) {  // the budget's end: as far as they got
    settled.push_back(open.top());
    open.pop();
  }
  return places_of(std::move(settled), best, tie_mm, boxes);
}

}  // namespace nurbs_verify
