#include "nurbs_verify/certified_chord.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <vector>

namespace nurbs_verify {
namespace {

/// The intersection of two enclosures of one value (both hold it: so does their overlap).
Interval meet(const Interval& a, const Interval& b) {
  const double lo = std::max(a.lower(), b.lower()), hi = std::min(a.upper(), b.upper());
  return lo <= hi ? Interval(lo, hi) : a;  // disjoint only through a rounding slip: keep one
}

/// The distance from the curve to the segment [A, B], enclosed over parameter boxes. With e = B - A,
/// v = C - A, n = v x e and t = v . e, the distance is sqrt(|n|^2 + x^2) / |e| where x is how far
/// t lies outside [0, |e|^2] (0 inside: the line distance). n and t are enclosed over a box U by
/// the mean value form f(m) + f'(U) (U - m), intersected with their natural extension: n' = C' x e
/// is small where the curve runs along its chord, so the enclosure of n shrinks as |U|^2 there
/// and boxes around a maximum are decided after a few halvings, not |U| / chord error of them.
class SegmentDistance {
 public:
  SegmentDistance(const CertifiedCurve& curve, const IntervalVec3& A, const IntervalVec3& B)
      : curve_(curve), A_(A), e_(B - A), length_(norm(e_)), length2_(dot(e_, e_)) {}

  /// Encloses dist(C(u), [A, B]) for every u in [lo, hi] (one span).
  Interval over(std::size_t span, double lo, double hi) const {
    const CertifiedPoint box = curve_.evaluate(span, lo, hi);
    IntervalVec3 n = cross(box.c - A_, e_);
    Interval t = dot(box.c - A_, e_);
    if (lo < hi) {
      const double m = lo + (hi - lo) / 2;
      const IntervalVec3 c_m = curve_.evaluate(span, m, m).c;
      const Interval du = Interval(lo, hi) - Interval(m);
      const IntervalVec3 n_m = cross(c_m - A_, e_), dn = cross(box.d1, e_);
      n = {meet(n.x, n_m.x + dn.x * du), meet(n.y, n_m.y + dn.y * du), meet(n.z, n_m.z + dn.z * du)};
      t = meet(t, dot(c_m - A_, e_) + dot(box.d1, e_) * du);
    }
    if (!(length_.lower() > 0)) {  // a chord of no certain length: the distance to A, within |e|
      const Interval to_a = norm(box.c - A_);
      return Interval(std::max(0.0, (to_a - length_).lower()), (to_a + length_).upper());
    }
    const double outside = std::max({0.0, -t.lower(), (t - length2_).upper()});
    const Interval x = Interval(outside) / length_;  // how far past an end the projection may fall
    const Interval line = norm(n) / length_;
    return Interval(
        line.lower(),
        sqrt(boost::numeric::square(Interval(line.upper())) + boost::numeric::square(Interval(x.upper()))).upper());
  }

 private:
  const CertifiedCurve& curve_;
  IntervalVec3 A_, e_;
  Interval length_, length2_;
};

struct Box {
  std::size_t span;
  double lo, hi;
  Interval d;
  bool operator<(const Box& o) const { return d.upper() < o.d.upper(); }  // max-heap on the upper bound
};

}  // namespace

CertifiedChordError certified_chord_error_to_segment(const CertifiedCurve& curve, double a, double b,
                                                     const IntervalVec3& A, const IntervalVec3& B) {
  const IntervalRounding upward;
  const SegmentDistance distance(curve, A, B);
  CertifiedChordError out;
  std::priority_queue<Box> boxes;
  double unsplittable_hi = 0;  // boxes of one double: their enclosure is final
  const auto point_bound = [&](std::size_t span, double u) {
    const Interval d = distance.over(span, u, u);
    ++out.boxes;
    if (d.lower() > out.lo) out.lo = d.lower(), out.at_u = u;  // a point of the curve: the maximum is no less
  };
  const auto push = [&](std::size_t span, double lo, double hi) {
    ++out.boxes;
    boxes.push({span, lo, hi, distance.over(span, lo, hi)});
  };
  // The step's pieces, one knot span each (C' may jump at a knot: a maximum can sit there).
  std::vector<double> cuts{a};
  for (double k : curve.breakpoints_inside(a, b)) cuts.push_back(k);
  cuts.push_back(b);
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const std::size_t span = curve.span_of(cuts[i]);
    point_bound(span, cuts[i]);
    point_bound(span, cuts[i + 1]);
    if (cuts[i] < cuts[i + 1]) push(span, cuts[i], cuts[i + 1]);
  }
  while (!boxes.empty() && out.boxes < kCertifiedChordMaxBoxes) {
    const Box top = boxes.top();
    if (top.d.upper() - out.lo <= kCertifiedChordWidthMm) break;
    boxes.pop();
    const double m = top.lo + (top.hi - top.lo) / 2;
    if (!(m > top.lo && m < top.hi)) {  // no double between its ends: as narrow as it gets
      unsplittable_hi = std::max(unsplittable_hi, top.d.upper());
      continue;
    }
    point_bound(top.span, m);
    for (const auto& [lo, hi] : {std::pair{top.lo, m}, std::pair{m, top.hi}}) {
      ++out.boxes;
      const Box half{top.span, lo, hi, distance.over(top.span, lo, hi)};
      if (half.d.upper() > out.lo) boxes.push(half);  // else it holds no maximum
    }
  }
  out.hi = std::max({out.lo, unsplittable_hi, boxes.empty() ? 0.0 : boxes.top().d.upper()});
  return out;
}

CertifiedChordError certified_chord_error(const CertifiedCurve& curve, double a, double b) {
  const IntervalRounding upward;
  const auto end = [&](double u) { return curve.evaluate(curve.span_of(u), u, u).c; };
  return certified_chord_error_to_segment(curve, a, b, end(a), end(b));
}

}  // namespace nurbs_verify
