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
/// their Taylor form about its midpoint, f(m) + f'(m) (U - m) + f''(U) (U - m)^2 / 2 (f'(m) a
/// point's: narrow), intersected with their natural extension: the enclosure of n shrinks as
/// |U|^2 with the curve's C'' x e, and boxes around a maximum are decided after a few halvings.
class SegmentDistance {
 public:
  /// A and B about the origin O, as the curve is evaluated.
  SegmentDistance(const CertifiedCurve& curve, const std::array<double, 3>& origin, const IntervalVec3& A,
                  const IntervalVec3& B)
      : curve_(curve), origin_(origin), A_(A), e_(B - A), length_(norm(e_)), length2_(dot(e_, e_)) {}

  /// Encloses dist(C(u), [A, B]) for every u in [lo, hi] (one span).
  Interval over(std::size_t span, double lo, double hi) const {
    const CertifiedPoint box = curve_.evaluate(span, lo, hi, origin_);
    IntervalVec3 n = cross(box.c - A_, e_);
    Interval t = dot(box.c - A_, e_);
    if (lo < hi) {  // Taylor forms about the midpoint: f(m) + f'(m) du + f''(U) du^2 / 2
      const double m = lo + (hi - lo) / 2;
      const CertifiedPoint at_m = curve_.evaluate(span, m, m, origin_);
      const Interval du = Interval(lo, hi) - Interval(m), half_du2 = boost::numeric::square(du) / Interval(2.0);
      const IntervalVec3 n_m = cross(at_m.c - A_, e_), dn_m = cross(at_m.d1, e_), d2n = cross(box.d2, e_);
      n = {meet(n.x, n_m.x + dn_m.x * du + d2n.x * half_du2), meet(n.y, n_m.y + dn_m.y * du + d2n.y * half_du2),
           meet(n.z, n_m.z + dn_m.z * du + d2n.z * half_du2)};
      t = meet(t, dot(at_m.c - A_, e_) + dot(at_m.d1, e_) * du + dot(box.d2, e_) * half_du2);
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
  std::array<double, 3> origin_;
  IntervalVec3 A_, e_;
  Interval length_, length2_;
};

struct Box {
  std::size_t span;
  double lo, hi;
  Interval d;
  bool operator<(const Box& o) const { return d.upper() < o.d.upper(); }  // max-heap on the upper bound
};

/// The branch and bound, everything about the origin O (A and B too); rounding already upward.
CertifiedChordError chord_about(const CertifiedCurve& curve, double a, double b, const std::array<double, 3>& origin,
                                const IntervalVec3& A, const IntervalVec3& B) {
  const SegmentDistance distance(curve, origin, A, B);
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

/// A control point of the step's first span: near every point of the step.
const std::array<double, 3>& origin_of(const CertifiedCurve& curve, double a) {
  return curve.control_point(curve.span_of(a) - curve.degree());
}

}  // namespace

CertifiedChordError certified_chord_error_to_segment(const CertifiedCurve& curve, double a, double b,
                                                     const IntervalVec3& A, const IntervalVec3& B) {
  const IntervalRounding upward;
  const auto& o = origin_of(curve, a);
  const IntervalVec3 O{Interval(o[0]), Interval(o[1]), Interval(o[2])};
  return chord_about(curve, a, b, o, A - O, B - O);
}

CertifiedChordError certified_chord_error(const CertifiedCurve& curve, double a, double b) {
  const IntervalRounding upward;
  const auto& o = origin_of(curve, a);
  const auto end = [&](double u) { return curve.evaluate(curve.span_of(u), u, u, o).c; };
  return chord_about(curve, a, b, o, end(a), end(b));
}

}  // namespace nurbs_verify
