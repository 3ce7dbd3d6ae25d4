#include "nurbs_verify/certified_arc_bracket.hpp"

#include <algorithm>

#include "nurbs_verify/interval.hpp"

namespace nurbs_verify {

CertifiedArcBracket::CertifiedArcBracket(const CertifiedCurve& curve, std::size_t max_pieces)
    : curve_(curve), max_pieces_(std::max<std::size_t>(max_pieces, 1)) {
  pieces_.reserve(max_pieces_ + 2);
}

CertifiedArcBracket::Piece CertifiedArcBracket::piece(std::size_t span, double lo, double hi,
                                                      const std::array<double, 3>& origin) const {
  const auto b = curve_.bezier_hull<Interval>(span, lo, hi, origin);
  const std::size_t p = curve_.degree();
  Interval polygon(0.0);
  for (std::size_t i = 1; i <= p; ++i) polygon += norm(b[i] - b[i - 1]);
  const double chord = norm(b[p] - b[0]).lower();
  return {span, lo, hi, chord > 0 ? chord : 0.0, polygon.upper()};
}

Enclosure CertifiedArcBracket::against(double a, double b, double limit, double refine_above, double resolution) const {
  const IntervalRounding upward;
  const std::array<double, 3> origin = curve_.point_near(a);
  std::vector<Piece>& pieces = pieces_;
  pieces.clear();
  for (double lo = a; lo < b;) {  // the range's parts on each non-empty knot span
    const std::size_t s = curve_.span_of(lo);
    const double hi = std::min(b, curve_.knot(s + 1));
    if (!(hi > lo)) break;
    pieces.push_back(piece(s, lo, hi, origin));
    lo = hi;
  }
  // The loop decides on running sums; the answer is summed again, rounded outward.
  double lower = 0, upper = 0;
  for (const Piece& q : pieces) lower += q.chord, upper += q.polygon;
  const auto narrower = [](const Piece& x, const Piece& y) { return x.gap() < y.gap(); };
  std::make_heap(pieces.begin(), pieces.end(), narrower);
  const bool refined = upper > refine_above;
  const auto open = [&] {
    if (upper > limit) return !(lower > limit);
    return refined && upper - lower > resolution * upper;
  };
  const std::size_t most = std::max(max_pieces_, pieces.size());
  while (open() && pieces.size() < most) {
    std::pop_heap(pieces.begin(), pieces.end(), narrower);
    const Piece widest = pieces.back();
    pieces.pop_back();
    const double mid = 0.5 * (widest.lo + widest.hi);
    if (!(mid > widest.lo && mid < widest.hi)) {  // two adjacent doubles: no narrower bracket
      pieces.push_back(widest);
      std::push_heap(pieces.begin(), pieces.end(), narrower);
      break;
    }
    lower -= widest.chord, upper -= widest.polygon;
    for (const Piece& half : {piece(widest.span, widest.lo, mid, origin), piece(widest.span, mid, widest.hi, origin)}) {
      lower += half.chord, upper += half.polygon;
      pieces.push_back(half);
      std::push_heap(pieces.begin(), pieces.end(), narrower);
    }
  }
  Interval chords(0.0), polygons(0.0);
  for (const Piece& q : pieces) chords += Interval(q.chord), polygons += Interval(q.polygon);
  return {chords.lower(), polygons.upper()};
}

}  // namespace nurbs_verify
