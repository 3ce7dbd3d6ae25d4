#include "nurbs_verify/certified_foot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "nurbs_verify/certified_model.hpp"

namespace nurbs_verify {
namespace {

struct Box {
  std::size_t span;  ///< index into the finder's spans
  double lo, hi;
  double lower;            ///< the distance is at least this over the box
  bool evaluated = false;  ///< lower from the box's own enclosure, not only its span's hull
  double probe = 0;        ///< a point of it whose distance was enclosed
  double probe_hi = std::numeric_limits<double>::infinity();
  bool operator<(const Box& o) const { return lower > o.lower; }  // a min-heap on the lower bound
};

/// The box about a hint, a fraction of its span's width either side.
constexpr double kHintBoxFraction = 1e-3;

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

Enclosure CertifiedFootFinder::distance_at(double u, const std::array<double, 3>& q) const {
  const IntervalRounding upward;
  const std::size_t s = curve_.span_of(u);
  const auto& o = curve_.control_point(s - curve_.degree());
  const IntervalVec3 Q{Interval(q[0]) - Interval(o[0]), Interval(q[1]) - Interval(o[1]),
                       Interval(q[2]) - Interval(o[2])};
  const Interval d = norm(curve_.evaluate(s, u, u, o).c - Q);
  return {d.lower(), d.upper()};
}

std::vector<CertifiedFoot> CertifiedFootFinder::closest_ties(const std::array<double, 3>& q, double tie_mm,
                                                             std::optional<double> hint) const {
  const IntervalRounding upward;
  std::size_t boxes = 0;
  double best = std::numeric_limits<double>::infinity();  // the smallest distance's upper end so far
  std::priority_queue<Box> open;
  std::optional<std::pair<std::size_t, double>> hinted;  // the hint's span and its hull's bound
  for (std::size_t i = 0; i < spans_.size(); ++i) {      // a span's lower bound: q to its hull's box
    Interval gap2(0.0);
    for (int c = 0; c < 3; ++c) {
      const Interval g = Interval(spans_[i].min[c]) - Interval(q[c]), h = Interval(q[c]) - Interval(spans_[i].max[c]);
      const double certain = std::max({0.0, g.lower(), h.lower()});  // how far q lies outside, at least
      gap2 += boost::numeric::square(Interval(certain));
    }
    const double lower = sqrt(gap2).lower();
    if (hint && *hint > spans_[i].lo && *hint < spans_[i].hi) {
      hinted = {i, lower};  // cut about the hint below, once evaluate is at hand
      continue;
    }
    open.push({i, spans_[i].lo, spans_[i].hi, lower});
  }
  // A box's own bounds: its lower bound (natural extension met with the second-order form of
  // h = |C - q|^2 about its midpoint) and a probe, the form's vertex, whose distance is enclosed.
  const auto evaluate = [&](Box& b) {
    const Span& sp = spans_[b.span];
    const auto& o = curve_.control_point(sp.span - curve_.degree());
    const IntervalVec3 Q{Interval(q[0]) - Interval(o[0]), Interval(q[1]) - Interval(o[1]),
                         Interval(q[2]) - Interval(o[2])};
    const CertifiedPoint box = curve_.evaluate(sp.span, b.lo, b.hi, o);
    const IntervalVec3 v = box.c - Q;
    double lower = norm(v).lower();
    const double m = b.lo + (b.hi - b.lo) / 2;
    b.probe = m;
    if (b.lo < b.hi) {
      const CertifiedPoint at_m = curve_.evaluate(sp.span, m, m, o);
      const IntervalVec3 vm = at_m.c - Q;
      const Interval h0 = dot(vm, vm), h1 = Interval(2.0) * dot(vm, at_m.d1);
      const Interval h2 = Interval(2.0) * (dot(box.d1, box.d1) + dot(v, box.d2));  // h'' = 2 (C'.C' + (C - q).C'')
      const Interval s = Interval(b.lo) - Interval(m), t = Interval(b.hi) - Interval(m);
      const Interval du(s.lower(), t.upper());
      const double h_lower = -second_order_upper(-h0, -h1, -h2, du);
      if (h_lower > 0) lower = std::max(lower, sqrt(Interval(h_lower)).lower());
      const double vertex = m - median(h1) / median(h2);
      if (median(h2) > 0 && vertex > b.lo && vertex < b.hi) b.probe = vertex;
      // h monotone over the box (h' = 2 (C - q).C' of one sign: a box beside the foot, the
      // distance growing away from it): its minimum is at an end, and that end is the probe.
      const Interval dh = meet(Interval(2.0) * dot(v, box.d1), h1 + h2 * du);
      if (dh.lower() > 0 || dh.upper() < 0) {
        b.probe = dh.lower() > 0 ? b.lo : b.hi;
        lower = std::max(lower, norm(curve_.evaluate(sp.span, b.probe, b.probe, o).c - Q).lower());
      }
    }
    const Interval d = norm(curve_.evaluate(sp.span, b.probe, b.probe, o).c - Q);
    b.probe_hi = d.upper();
    best = std::min(best, d.upper());
    b.lower = std::max(b.lower, std::min(lower, d.lower()));
    b.evaluated = true;
    ++boxes;
  };
  if (hinted) {  // a narrow box about the hint, evaluated at once: its distance prunes the rest
    const Span& sp = spans_[hinted->first];
    const double reach = (sp.hi - sp.lo) * kHintBoxFraction;
    const double lo = std::max(sp.lo, *hint - reach), hi = std::min(sp.hi, *hint + reach);
    for (const auto& [a, b] : {std::pair{sp.lo, lo}, std::pair{lo, hi}, std::pair{hi, sp.hi}}) {
      if (!(a < b)) continue;
      Box box{hinted->first, a, b, hinted->second};
      evaluate(box);
      open.push(box);
    }
  }
  std::vector<Box> settled;
  while (!open.empty() && boxes < kCertifiedFootMaxBoxes) {
    Box top = open.top();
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
      Box child{top.span, lo, hi, top.lower};
      evaluate(child);
      if (child.lower <= best + tie_mm) open.push(child);
    }
  }
  while (!open.empty() && open.top().lower <= best + tie_mm) {  // the budget's end: as far as they got
    settled.push_back(open.top());
    open.pop();
  }
  // Places: runs of settled boxes that touch (in u), each at its best probe.
  std::sort(settled.begin(), settled.end(), [](const Box& a, const Box& b) { return a.lo < b.lo; });
  std::vector<CertifiedFoot> places;
  for (std::size_t i = 0; i < settled.size();) {
    CertifiedFoot f{settled[i].probe, {settled[i].lower, settled[i].probe_hi}, boxes};
    double reach = settled[i].hi;
    std::size_t j = i + 1;
    for (; j < settled.size() && settled[j].lo <= reach; ++j) {
      reach = std::max(reach, settled[j].hi);
      f.distance.lo = std::min(f.distance.lo, settled[j].lower);
      if (settled[j].probe_hi < f.distance.hi) f.u = settled[j].probe, f.distance.hi = settled[j].probe_hi;
    }
    if (f.distance.lo <= best + tie_mm) places.push_back(f);  // it may hold a point within the tie
    i = j;
  }
  if (places.empty()) return {};
  // The closest first (its lower end the smallest of all: no place is closer than it).
  auto closest = std::min_element(places.begin(), places.end(), [](const CertifiedFoot& a, const CertifiedFoot& b) {
    return a.distance.hi < b.distance.hi;
  });
  double lowest = closest->distance.lo;
  for (const auto& f : places) lowest = std::min(lowest, f.distance.lo);
  closest->distance.lo = lowest;
  std::rotate(places.begin(), closest, closest + 1);
  return places;
}

}  // namespace nurbs_verify
