#include "nurbs_verify/certified_chord.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <queue>
#include <vector>

#include "nurbs_verify/certified_series.hpp"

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
class SegmentDistance {
 public:
  /// A and B about the origin O, as the curve is evaluated.
  SegmentDistance(const IntervalVec3& A, const IntervalVec3& B)
      : A_(A), e_(B - A), length_(norm(e_)), length2_(dot(e_, e_)) {}

  /// Where a piece's maximum is likely: the vertex of g's parabola (g = |n|^2) seen from its
  /// midpoint, then from that vertex (two Newton steps on g'), if it is a maximum inside.
  std::optional<double> vertex(const TaylorPiece& piece) const {
    const double lo = piece.lo(), hi = piece.hi();
    double v = lo + (hi - lo) / 2;
    for (int step = 0; step < kVertexNewtonSteps; ++step) {
      const CertifiedPoint at = piece.evaluate(v, v, 2);
      const IntervalVec3 n = cross(at.c - A_, e_), dn = cross(at.d1, e_), d2n = cross(at.d2, e_);
      const double g1 = median(dot(n, dn)), g2 = median(dot(dn, dn) + dot(n, d2n));  // halves of g', g''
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
  Interval over(const TaylorPiece& piece, double lo, double hi, double* probe = nullptr,
                double enough = -std::numeric_limits<double>::infinity(),
                std::optional<double> centre = std::nullopt) const {
    const bool point = !(lo < hi), degenerate = !(length_.lower() > 0);
    // A box needs C only for a chord of no certain length: its first-order forms are narrower.
    const CertifiedPoint box = piece.evaluate(lo, hi, point ? 0 : 2, point || degenerate);
    Interval t(0.0);
    IntervalVec3 n;
    double g_upper = 0;
    if (point) {
      const IntervalVec3 v = box.c - A_;
      t = dot(v, e_);
      n = cross(v, e_);
      g_upper = dot(n, n).upper();
    } else {
      const double m = centre.value_or(lo + (hi - lo) / 2);
      const CertifiedPoint at_m = piece.evaluate(m, m, 1);
      const IntervalVec3 n_m = cross(at_m.c - A_, e_), dn_m = cross(at_m.d1, e_);
      const IntervalVec3 dn = cross(box.d1, e_), d2n = cross(box.d2, e_);
      const Interval s = Interval(lo, hi) - Interval(m);
      t = dot(at_m.c - A_, e_) + dot(box.d1, e_) * s;
      n = {n_m.x + dn.x * s, n_m.y + dn.y * s, n_m.z + dn.z * s};
      // g = n.n, g' = 2 n.n', g'' = 2 (n'.n' + n.n'').
      const Interval g0 = dot(n_m, n_m), g1 = Interval(2.0) * dot(n_m, dn_m);
      const Interval g2 = Interval(2.0) * (dot(dn, dn) + dot(n, d2n));
      g_upper = std::min(second_order_upper(g0, g1, g2, s), frame_upper(n_m, dn_m, d2n, s));
      if (probe) {
        const double vertex = m - median(g1) / median(g2);
        *probe = median(g2) < 0 && vertex > lo && vertex < hi ? vertex : m;
      }
    }
    if (degenerate) {  // a chord of no certain length: the distance to A, within |e|
      const Interval to_a = norm(box.c - A_);
      return Interval(std::max(0.0, (to_a - length_).lower()), (to_a + length_).upper());
    }
    const Interval line_hi = sqrt(Interval(std::max(g_upper, 0.0))) / length_;
    const auto upper = [&] {
      const double outside = std::max({0.0, -t.lower(), (t - length2_).upper()});
      const Interval x = Interval(outside) / length_;  // how far past an end the projection may fall
      return sqrt(boost::numeric::square(Interval(line_hi.upper())) + boost::numeric::square(Interval(x.upper())))
          .upper();
    };
    double hi_bound = upper();
    if (hi_bound > enough && !point && (t.lower() < 0 || t.upper() > length2_.lower()) && dot(box.d1, e_).lower() > 0) {
      // t increases over the box (C' . e > 0): it lies between its ends' values, which a box
      // touching an end of the step gets only from them (its enclosure spills past the end).
      const auto t_at = [&](double u) { return dot(piece.evaluate(u, u, 0).c - A_, e_); };
      if (t.lower() < 0) t = meet(t, Interval(t_at(lo).lower(), t.upper()));
      if (t.upper() > length2_.lower()) t = meet(t, Interval(t.lower(), t_at(hi).upper()));
      hi_bound = upper();
    }
    // A box's lower end is not needed (a point's gives the maximum's): only a point's is taken.
    const double line_lo = point ? (norm(n) / length_).lower() : 0.0;
    return Interval(std::min(line_lo, hi_bound), hi_bound);
  }

 private:
  /// An upper bound of |n|^2 over the box, component by component in a frame whose first axis
  /// is n(m): H, the Householder reflection that takes n(m) there (orthogonal for any vector
  /// w, so |H n| = |n| exactly), applied to n's Taylor coefficients, not to its enclosure (no
  /// dependency). Each component's second-order form, maximised exactly, has a slack of |U|^3
  /// (the components' second derivatives vary with the third), and the components across n(m),
  /// nearly 0 about m (0 for a plane curve), enter squared: this decides a box about a maximum
  /// long before g's own form, whose g'' holds |n'|^2, a square that varies as |U|^2.
  static double frame_upper(const IntervalVec3& n_m, const IntervalVec3& dn_m, const IntervalVec3& d2n,
                            const Interval& s) {
    const double nx = median(n_m.x), ny = median(n_m.y), nz = median(n_m.z);
    const double length = std::sqrt(nx * nx + ny * ny + nz * nz);
    if (!(length > 0)) return std::numeric_limits<double>::infinity();
    const std::array<Interval, 3> w{Interval(nx) + Interval(nx >= 0 ? length : -length), Interval(ny), Interval(nz)};
    const Interval w2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    // H = I - 2 w w^T / |w|^2 as a matrix, applied row by row: each row a sum of v's
    // components once each (v - 2 (w.v) w / |w|^2 has v twice: an enclosure of v as wide as
    // a box's d2n reappeared across n(m), where a plane curve has nothing).
    std::array<std::array<Interval, 3>, 3> H;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) H[i][j] = Interval(i == j ? 1.0 : 0.0) - Interval(2.0) * w[i] * w[j] / w2;
    const auto reflect = [&](const IntervalVec3& v) {
      std::array<Interval, 3> out;
      for (int i = 0; i < 3; ++i) out[i] = H[i][0] * v.x + H[i][1] * v.y + H[i][2] * v.z;
      return out;
    };
    const auto f = reflect(n_m), df = reflect(dn_m), d2f = reflect(d2n);
    Interval sum(0.0);
    for (int c = 0; c < 3; ++c) {
      const double up = second_order_upper(f[c], df[c], d2f[c], s);
      const double down = second_order_upper(-f[c], -df[c], -d2f[c], s);  // -(the component's lower bound)
      sum += boost::numeric::square(Interval(std::max({up, down, 0.0})));
    }
    return sum.upper();
  }

  IntervalVec3 A_, e_;
  Interval length_, length2_;
};

/// A box about the likely maximum is cut 2 / kProbeBoxFraction of its parent's width.
constexpr double kProbeBoxFraction = 32;

struct Box {
  std::size_t piece;
  double lo, hi;
  Interval d;
  double probe;  ///< where a point of it is measured for the lower bound
  bool operator<(const Box& o) const { return d.upper() < o.d.upper(); }  // max-heap on the upper bound
};

/// The branch and bound over a step's pieces, everything about their origin O (A and B too);
/// rounding already upward.
CertifiedChordError chord_about(const std::vector<TaylorPiece>& pieces, const IntervalVec3& A, const IntervalVec3& B,
                                bool ends_on_curve) {
  const SegmentDistance distance(A, B);
  CertifiedChordError out;
  std::priority_queue<Box> boxes;
  double unsplittable_hi = 0;  // boxes of one double: their enclosure is final
  const auto point_bound = [&](std::size_t piece, double u) {
    const Interval d = distance.over(pieces[piece], u, u);
    ++out.boxes;
    if (d.lower() > out.lo) out.lo = d.lower(), out.at_u = u;  // a point of the curve: the maximum is no less
  };
  for (std::size_t i = 0; i < pieces.size(); ++i) {  // the ends: knots (C' may jump) or a segment's ends
    if (i > 0 || !ends_on_curve) point_bound(i, pieces[i].lo());
    if (i + 1 < pieces.size() || !ends_on_curve) point_bound(i, pieces[i].hi());  // on the chord: 0
    const double lo = pieces[i].lo(), hi = pieces[i].hi(), m = lo + (hi - lo) / 2;
    if (!(lo < hi)) continue;
    const std::optional<double> vertex = m > lo && m < hi ? distance.vertex(pieces[i]) : std::nullopt;
    if (vertex) {  // a maximum inside: the whole piece's forms about it (one box decides a
                   // concave distance, the usual step), cut about it if they do not
      point_bound(i, *vertex);
      ++out.boxes;
      boxes.push({i, lo, hi, distance.over(pieces[i], lo, hi, nullptr, out.lo, *vertex), *vertex});
      continue;
    }
    ++out.boxes;
    Box box{i, lo, hi, {}, 0};
    box.d = distance.over(pieces[i], lo, hi, &box.probe);
    boxes.push(box);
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
    point_bound(top.piece, top.probe);
    // Cut a narrow box about the likely maximum (its bound's slack shrinks as its width cubed:
    // 1/4096 of its parent's), the two on either side lie lower by far and are dropped; else halve.
    const double p = top.probe, reach = (top.hi - top.lo) / kProbeBoxFraction;
    std::array<double, 4> cut{top.lo, m, top.hi, top.hi};
    std::size_t cuts = 3;
    if (p - reach > top.lo && p + reach < top.hi) cut = {top.lo, p - reach, p + reach, top.hi}, cuts = 4;
    for (std::size_t i = 0; i + 1 < cuts; ++i) {
      ++out.boxes;
      Box child{top.piece, cut[i], cut[i + 1], {}, 0};
      child.d = distance.over(pieces[top.piece], child.lo, child.hi, &child.probe, out.lo);
      if (child.d.upper() > out.lo) boxes.push(child);  // else it holds no maximum
    }
  }
  out.hi = std::max({out.lo, unsplittable_hi, boxes.empty() ? 0.0 : boxes.top().d.upper()});
  return out;
}

}  // namespace

CertifiedChordError certified_chord_error(const std::vector<TaylorPiece>& pieces, const IntervalVec3& A,
                                          const IntervalVec3& B) {
  const IntervalRounding upward;
  return chord_about(pieces, A, B, true);
}

CertifiedChordError certified_chord_error(const std::vector<TaylorPiece>& pieces) {
  const IntervalRounding upward;
  return chord_about(pieces, pieces.front().evaluate_at(pieces.front().lo()).c,
                     pieces.back().evaluate_at(pieces.back().hi()).c, true);
}

CertifiedChordError certified_chord_error_to_segment(const std::vector<TaylorPiece>& pieces, const IntervalVec3& A,
                                                     const IntervalVec3& B) {
  const IntervalRounding upward;
  return chord_about(pieces, A, B, false);
}

CertifiedChordError certified_chord_error_to_segment(const CertifiedCurve& curve, double a, double b,
                                                     const IntervalVec3& A, const IntervalVec3& B) {
  const IntervalRounding upward;
  const auto& o = step_origin(curve, a);
  const IntervalVec3 O{Interval(o[0]), Interval(o[1]), Interval(o[2])};
  return chord_about(taylor_pieces(curve, a, b), A - O, B - O, false);
}

CertifiedChordError certified_chord_error(const CertifiedCurve& curve, double a, double b) {
  const IntervalRounding upward;
  return certified_chord_error(taylor_pieces(curve, a, b));
}

}  // namespace nurbs_verify
