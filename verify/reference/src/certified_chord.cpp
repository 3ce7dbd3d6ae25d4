#include "nurbs_verify/certified_chord.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <queue>
#include <type_traits>
#include <vector>

#include "nurbs_verify/certified_helix_piece.hpp"
#include "nurbs_verify/certified_series.hpp"
#include "wide_interval.hpp"

namespace nurbs_verify {
namespace {

/// Newton steps on g' that place a piece's likely maximum (the second makes its point's value
/// the maximum's to far below kCertifiedChordWidthMm on a step's parabola).
constexpr int kVertexNewtonSteps = 2;

/// The distance from the curve to the segment [A, B], enclosed over parameter boxes. With e = B - A,
/// v = C - A, n = v x e and t = v . e, the distance is sqrt(|n|^2 + x^2) / |e| where x is how far
/// t lies outside [0, |e|^2] (0 inside: the line distance). Over a box U about its midpoint m,
/// g = |n|^2 is bounded above by its second-order form g(m) + g'(m) s + g''(U) s^2 / 2, maximised
/// over s exactly (a concave parabola's vertex, or an end): the bound's slack shrinks as |U|^3,
/// and a box about a maximum is decided after a few halvings. t and n are enclosed by their
/// first-order forms (their natural extension, met with them, never narrowed a bound).
template <class I>
class SegmentDistance {
  using B = BoundOf<I>;
  using V = Vec3Of<I>;

 public:
  /// A and B about the origin O, as the curve is evaluated.
  SegmentDistance(const V& A, const V& B) : A_(A), e_(B - A), length_(norm(e_)), length2_(dot(e_, e_)) {}

  /// Where a piece's maximum is likely: the vertex of g's parabola (g = |n|^2) seen from its
  /// midpoint, then from that vertex (two Newton steps on g'), if it is a maximum inside.
  template <class Piece>
  std::optional<double> vertex(const Piece& piece) const {
    const double lo = piece.lo(), hi = piece.hi();
    double v = lo + (hi - lo) / 2;
    for (int step = 0; step < kVertexNewtonSteps; ++step) {
      const CertifiedPointOf<I> at = piece.evaluate(v, v, 2);
      const V n = cross(at.c - A_, e_), dn = cross(at.d1, e_), d2n = cross(at.d2, e_);
      const double g1 = nearest_double(median(dot(n, dn))),
                   g2 = nearest_double(median(dot(dn, dn) + dot(n, d2n)));  // halves of g', g''''
      const double next = v - g1 / g2;
      if (!(g2 < 0 && next > lo && next < hi)) return std::nullopt;
      v = next;
    }
    return v;
  }

  /// Encloses dist(C(u), [A, B]) for every u in [lo, hi] (a part of one piece), its forms
  /// taken about `centre` (in it; default its midpoint); `probe`, if given, gets where in it
  /// the maximum is likely (the parabola's vertex: a Newton step on g'). An upper end at most
  /// `enough` is not narrowed further (the box is dropped either way).
  template <class Piece>
  I over(const Piece& piece, double lo, double hi, double* probe = nullptr,
         const B& enough = B(-std::numeric_limits<double>::infinity()),
         std::optional<double> centre = std::nullopt) const {
    const bool point = !(lo < hi), degenerate = !(length_.lower() > 0);
    // A box needs C itself only for a chord of no certain length (about_start's bound of |C - A|).
    const CertifiedPointOf<I> box = piece.evaluate(lo, hi, point ? 0 : 2, point || degenerate);
    if (degenerate) return about_start(piece, lo, hi, box, probe, centre);
    I t(0.0), slope(0.0);  // slope: g' / 2 over the box
    V n;
    B g_upper(0);
    if (point) {
      const V v = box.c - A_;
      t = dot(v, e_);
      n = cross(v, e_);
      g_upper = dot(n, n).upper();
    } else {
      const double m = centre.value_or(lo + (hi - lo) / 2);
      const CertifiedPointOf<I> at_m = piece.evaluate(m, m, 1);
      const V n_m = cross(at_m.c - A_, e_), dn_m = cross(at_m.d1, e_);
      const V dn = cross(box.d1, e_), d2n = cross(box.d2, e_);
      const I s = I(lo, hi) - I(m);
      t = dot(at_m.c - A_, e_) + dot(box.d1, e_) * s;
      n = {n_m.x + dn.x * s, n_m.y + dn.y * s, n_m.z + dn.z * s};
      slope = dot(n, dn);
      // g = n.n, g' = 2 n.n', g'' = 2 (n'.n' + n.n'').
      const I g0 = dot(n_m, n_m), g1 = I(2.0) * dot(n_m, dn_m);
      const I g2 = I(2.0) * (dot(dn, dn) + dot(n, d2n));
      g_upper = std::min(second_order_upper(g0, g1, g2, s), frame_upper(n_m, dn_m, d2n, s));
      if (probe) {
        const double c1 = nearest_double(median(g1)), c2 = nearest_double(median(g2)), vertex = m - c1 / c2;
        *probe = c2 < 0 && vertex > lo && vertex < hi ? vertex : m;
      }
    }
    const I line_hi = sqrt(I(std::max(g_upper, B(0)))) / length_;
    const auto upper = [&] {
      const B outside = std::max({B(0), B(-t.lower()), B((t - length2_).upper())});
      const I x = I(outside) / length_;  // how far past an end the projection may fall
      return sqrt(boost::numeric::square(I(line_hi.upper())) + boost::numeric::square(I(x.upper()))).upper();
    };
    B hi_bound = upper();
    if (hi_bound > enough && !point && (t.lower() < 0 || t.upper() > length2_.lower()) && dot(box.d1, e_).lower() > 0) {
      // t increases over the box (C' . e > 0): it lies between its ends' values, which a box
      // touching an end of the step gets only from them (its enclosure spills past the end).
      const auto t_at = [&](double u) { return dot(piece.evaluate(u, u, 0).c - A_, e_); };
      if (t.lower() < 0) t = meet(t, I(t_at(lo).lower(), t.upper()));
      if (t.upper() > length2_.lower()) t = meet(t, I(t.lower(), t_at(hi).upper()));
      hi_bound = upper();
    }
    if (hi_bound > enough && !point && t.lower() >= 0 && t.upper() <= length2_.lower() &&
        !(slope.lower() <= 0 && slope.upper() >= 0)) {
      // g monotone over the box, its projections inside the segment: the distance is largest at
      // one end, whose point encloses the box (a stream's step, largest at its samples, is
      // decided in a few boxes: CertifiedChord.MonotoneBoxesAreBoundedByTheirEnd).
      const double end = slope.lower() > 0 ? hi : lo;
      const V at_end = cross(piece.evaluate(end, end, 0).c - A_, e_);
      hi_bound = std::min(hi_bound, (norm(at_end) / length_).upper());
      if (probe) *probe = end;
    }
    // A box's lower end is not needed (a point's gives the maximum's): only a point's is taken,
    // past an end of the segment too (CertifiedChord.RationalLinesAndStraightRunsDecide).
    B point_lo(0);
    if (point) {
      const B outside = std::max({B(0), B(-t.upper()), B((t - length2_).lower())});
      const I x = I(outside) / I(length_.upper());
      point_lo = sqrt(boost::numeric::square(norm(n) / I(length_.upper())) + boost::numeric::square(x)).lower();
    }
    return I(std::min(point_lo, hi_bound), hi_bound);
  }

  /// A chord of no certain length (a step that ends where it began): the distance to A, within
  /// |e|; `box` holds C over [lo, hi] (evaluated with its point); over a box, |C - A|^2 is also
  /// bounded by the second-order forms g's are bounded by, about `centre`, so a box about a
  /// maximum decides (CertifiedTier.SeededRandomCurvesStepsHoldTheFiftyDigitFigures).
  template <class Piece>
  I about_start(const Piece& piece, double lo, double hi, const CertifiedPointOf<I>& box, double* probe,
                std::optional<double> centre) const {
    const I to_box = norm(box.c - A_);
    B lower = to_box.lower(), upper = to_box.upper();
    if (lo < hi) {
      lower = B(0);  // a box's lower end is not needed
      const double m = centre.value_or(lo + (hi - lo) / 2);
      const CertifiedPointOf<I> at_m = piece.evaluate(m, m, 1);
      const V v_m = at_m.c - A_;
      const I s = I(lo, hi) - I(m);
      const V v{v_m.x + box.d1.x * s, v_m.y + box.d1.y * s, v_m.z + box.d1.z * s};
      const I g0 = dot(v_m, v_m), g1 = I(2.0) * dot(v_m, at_m.d1), g2 = I(2.0) * (dot(box.d1, box.d1) + dot(v, box.d2));
      const B g_upper = std::min(second_order_upper(g0, g1, g2, s), frame_upper(v_m, at_m.d1, box.d2, s));
      upper = std::min(upper, sqrt(I(std::max(g_upper, B(0)))).upper());
      if (probe) {
        const double c1 = nearest_double(median(g1)), c2 = nearest_double(median(g2)), vertex = m - c1 / c2;
        *probe = c2 < 0 && vertex > lo && vertex < hi ? vertex : m;
      }
    }
    return I(std::max(B(0), (I(lower) - length_).lower()), (I(upper) + length_).upper());
  }

  /// An upper bound of the distance over [lo, hi] by the hull of its Bezier points: the distance
  /// to a segment is convex, so on their hull it is at most its largest value on them. Its slack
  /// is the points' offset from the curve across the chord: none on a straight run, whose forms
  /// decide only in boxes their third derivative makes tiny (CertifiedChord.RationalLinesAndStraightRunsDecide).
  template <class Piece>
  B hull_upper(const Piece& piece, double lo, double hi) const {
    const auto points = piece.hull(lo, hi);
    B upper(0);
    for (std::size_t i = 0; i < piece.hull_size(); ++i) {
      const V v = points[i] - A_;
      const I t = dot(v, e_);
      const B outside = std::max({B(0), B(-t.lower()), B((t - length2_).upper())});
      const I line = norm(cross(v, e_)) / length_, x = I(outside) / length_;
      const B d = sqrt(boost::numeric::square(I(line.upper())) + boost::numeric::square(I(x.upper()))).upper();
      if (!(d >= upper)) {
        if (d < upper) continue;
        return B(std::numeric_limits<double>::infinity());  // a NaN (a weight's enclosure held 0): no bound
      }
      upper = d;
    }
    return upper;
  }

 private:
  /// An upper bound of |n|^2 over the box, component by component in a frame whose first axis
  /// is n(m): H, the Householder reflection that takes n(m) there (orthogonal for any vector
  /// w, so |H n| = |n| exactly), applied to n's Taylor coefficients, not to its enclosure (no
  /// dependency). Each component's second-order form, maximised exactly, has a slack of |U|^3
  /// (the components' second derivatives vary with the third), and the components across n(m),
  /// nearly 0 about m (0 for a plane curve), enter squared: this decides a box about a maximum
  /// long before g's own form, whose g'' holds |n'|^2, a square that varies as |U|^2.
  static B frame_upper(const V& n_m, const V& dn_m, const V& d2n, const I& s) {
    // Any w gives an orthogonal H: w from n(m)'s midpoint, as a double.
    const double nx = nearest_double(median(n_m.x)), ny = nearest_double(median(n_m.y)),
                 nz = nearest_double(median(n_m.z));
    const double length = std::sqrt(nx * nx + ny * ny + nz * nz);
    if (!(length > 0)) return B(std::numeric_limits<double>::infinity());
    const std::array<I, 3> w{I(nx) + I(nx >= 0 ? length : -length), I(ny), I(nz)};
    const I w2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    // H = I - 2 w w^T / |w|^2 as a matrix, applied row by row: each row a sum of v's
    // components once each (v - 2 (w.v) w / |w|^2 has v twice: an enclosure of v as wide as
    // a box's d2n reappeared across n(m), where a plane curve has nothing).
    std::array<std::array<I, 3>, 3> H;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) H[i][j] = I(i == j ? 1.0 : 0.0) - I(2.0) * w[i] * w[j] / w2;
    const auto reflect = [&](const V& v) {
      std::array<I, 3> out;
      for (int i = 0; i < 3; ++i) out[i] = H[i][0] * v.x + H[i][1] * v.y + H[i][2] * v.z;
      return out;
    };
    const auto f = reflect(n_m), df = reflect(dn_m), d2f = reflect(d2n);
    I sum(0.0);
    for (int c = 0; c < 3; ++c) {
      const B up = second_order_upper(f[c], df[c], d2f[c], s);
      const B down = second_order_upper(I(-f[c]), I(-df[c]), I(-d2f[c]), s);  // -(the component's lower bound)
      sum += boost::numeric::square(I(std::max({up, down, B(0)})));
    }
    return sum.upper();
  }

  V A_, e_;
  I length_, length2_;
};

/// Boxes after which the gap between the bounds must have halved, or the search stops: doubles'
/// rounding floors it there, and the wide arithmetic takes over.
constexpr std::size_t kChordProgressBoxes = 64;

/// A box about the likely maximum is cut 2 / kProbeBoxFraction of its parent's width.
constexpr double kProbeBoxFraction = 32;

template <class I>
struct Box {
  std::size_t piece;
  double lo, hi;
  I d;
  double probe;  ///< where a point of it is measured for the lower bound
  bool operator<(const Box& o) const { return d.upper() < o.d.upper(); }  // max-heap on the upper bound
};

/// The most boxes a step's branch and bound evaluates in each arithmetic.
template <class I>
constexpr std::size_t kMaxBoxes = std::is_same_v<I, Interval> ? kCertifiedChordMaxBoxes : kWideChordMaxBoxes;

/// The branch and bound over a step's pieces, everything about their origin O (A and B too);
/// rounding already upward.
template <class I, class Piece>
CertifiedChordError chord_about(const std::vector<Piece>& pieces, const Vec3Of<I>& A, const Vec3Of<I>& B,
                                bool ends_on_curve) {
  using Bound = BoundOf<I>;
  const SegmentDistance<I> distance(A, B);
  CertifiedChordError out;
  Bound best(0);  // the best lower bound: a point's distance
  std::priority_queue<Box<I>> boxes;
  Bound unsplittable_hi(0);  // boxes of one double: their enclosure is final
  Bound ends_hi(0);          // the highest upper end at the pieces' ends
  const auto point_bound = [&](std::size_t piece, double u) {
    const I d = distance.over(pieces[piece], u, u);
    ++out.boxes;
    if (d.lower() > best) best = d.lower(), out.at_u = u;  // a point of the curve: the maximum is no less
    return d.upper();
  };
  const auto by_hull = [&](Box<I>& box) {  // where the forms left a box open, its hull may not
    if (!(box.d.upper() - best > kCertifiedChordWidthMm)) return;
    const Bound hull = distance.hull_upper(pieces[box.piece], box.lo, box.hi);
    if (hull < box.d.upper()) box.d = I(std::min(box.d.lower(), hull), hull);
  };
  // A degree-1 piece is the straight segment between its ends, and the distance to a segment is
  // convex along a segment: its ends hold its maximum (CertifiedChord.RationalLinesAndStraightRunsDecide).
  const bool straight = !pieces.empty() && pieces.front().straight();
  for (std::size_t i = 0; i < pieces.size(); ++i) {  // the ends: knots (C' may jump) or a segment's ends
    if (i > 0 || !ends_on_curve || straight) ends_hi = std::max(ends_hi, point_bound(i, pieces[i].lo()));
    if (i + 1 < pieces.size() || !ends_on_curve || straight)  // on the chord: 0 but for rounding
      ends_hi = std::max(ends_hi, point_bound(i, pieces[i].hi()));
    const double lo = pieces[i].lo(), hi = pieces[i].hi(), m = lo + (hi - lo) / 2;
    if (!(lo < hi) || straight) continue;
    const std::optional<double> vertex = m > lo && m < hi ? distance.vertex(pieces[i]) : std::nullopt;
    if (vertex) {  // a maximum inside: the whole piece's forms about it (one box decides a
                   // concave distance, the usual step), cut about it if they do not
      point_bound(i, *vertex);
      ++out.boxes;
      Box<I> box{i, lo, hi, distance.over(pieces[i], lo, hi, nullptr, best, *vertex), *vertex};
      by_hull(box);
      boxes.push(box);
      continue;
    }
    ++out.boxes;
    Box<I> box{i, lo, hi, {}, 0};
    box.d = distance.over(pieces[i], lo, hi, &box.probe);
    by_hull(box);
    boxes.push(box);
  }
  std::size_t next_check = out.boxes + kChordProgressBoxes;
  Bound gap_at_check(std::numeric_limits<double>::infinity());
  while (!boxes.empty() && out.boxes < kMaxBoxes<I>) {
    const Box<I> top = boxes.top();
    const Bound gap = top.d.upper() - best;
    if (gap <= kCertifiedChordWidthMm) break;
    if (out.boxes >= next_check) {  // the gap no longer halves: rounding is its width, not the boxes
      if (!(gap < gap_at_check / 2)) break;
      gap_at_check = gap, next_check = out.boxes + kChordProgressBoxes;
    }
    boxes.pop();
    const double m = top.lo + (top.hi - top.lo) / 2;
    if (!(m > top.lo && m < top.hi)) {  // no double between its ends: as narrow as it gets
      unsplittable_hi = std::max(unsplittable_hi, top.d.upper());
      continue;
    }
    point_bound(top.piece, top.probe);
    // Cut a narrow box about the likely maximum (its bound's slack shrinks as its width cubed:
    // 1/4096 of its parent's), the two on either side lie lower by far and are dropped; else halve.
    const double p = top.probe, reach = (top.hi - top.lo) / kProbeBoxFraction;
    std::array<double, 4> cut{top.lo, m, top.hi, top.hi};
    std::size_t cuts = 3;
    if (p - reach > top.lo && p + reach < top.hi) cut = {top.lo, p - reach, p + reach, top.hi}, cuts = 4;
    for (std::size_t i = 0; i + 1 < cuts; ++i) {
      ++out.boxes;
      Box<I> child{top.piece, cut[i], cut[i + 1], {}, 0};
      child.d = distance.over(pieces[top.piece], child.lo, child.hi, &child.probe, best);
      by_hull(child);
      if (child.d.upper() > best) boxes.push(child);  // else it holds no maximum
    }
  }
  out.lo = round_down(best);
  out.hi = round_up(std::max(
      {best, straight ? ends_hi : Bound(0), unsplittable_hi, boxes.empty() ? Bound(0) : Bound(boxes.top().d.upper())}));
  return out;
}

}  // namespace

template <class I>
CertifiedChordError certified_chord_error(const std::vector<TaylorPieceOf<I>>& pieces, const Vec3Of<I>& A,
                                          const Vec3Of<I>& B) {
  const IntervalRounding upward;
  return chord_about(pieces, A, B, true);
}

template <class I>
CertifiedChordError certified_chord_error(const std::vector<TaylorPieceOf<I>>& pieces) {
  const IntervalRounding upward;
  return chord_about(pieces, pieces.front().evaluate_at(pieces.front().lo()).c,
                     pieces.back().evaluate_at(pieces.back().hi()).c, true);
}

template <class I>
CertifiedChordError certified_chord_error_to_segment(const std::vector<TaylorPieceOf<I>>& pieces, const Vec3Of<I>& A,
                                                     const Vec3Of<I>& B) {
  const IntervalRounding upward;
  return chord_about(pieces, A, B, false);
}

CertifiedChordError certified_helix_chord_error(const HelixPiece& piece, const IntervalVec3& A, const IntervalVec3& B,
                                                bool ends_on_curve) {
  const IntervalRounding upward;
  return chord_about(std::vector<HelixPiece>{piece}, A, B, ends_on_curve);
}

CertifiedChordError certified_chord_error(const CertifiedCurve& curve, double a, double b,
                                          IntervalPrecision precision) {
  const IntervalRounding upward;
  if (precision == IntervalPrecision::kWide) return certified_chord_error(taylor_pieces<WideInterval>(curve, a, b));
  return certified_chord_error(taylor_pieces(curve, a, b));
}

// The two arithmetics the tier runs in (IntervalPrecision).
#define NURBS_VERIFY_INSTANTIATE(I)                                                                          \
  template CertifiedChordError certified_chord_error(const std::vector<TaylorPieceOf<I>>&, const Vec3Of<I>&, \
                                                     const Vec3Of<I>&);                                      \
  template CertifiedChordError certified_chord_error(const std::vector<TaylorPieceOf<I>>&);                  \
  template CertifiedChordError certified_chord_error_to_segment(const std::vector<TaylorPieceOf<I>>&,        \
                                                                const Vec3Of<I>&, const Vec3Of<I>&);
NURBS_VERIFY_INSTANTIATE(Interval)
NURBS_VERIFY_INSTANTIATE(WideInterval)
#undef NURBS_VERIFY_INSTANTIATE

}  // namespace nurbs_verify
