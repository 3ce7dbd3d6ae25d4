// The only translation unit that includes CGAL (its headers are slow to compile).
#include "nurbs_verify/chord_error.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

#include <boost/math/tools/roots.hpp>
#include <boost/math/tools/toms748_solve.hpp>

#include "cgal_real.hpp"

#include <CGAL/Simple_cartesian.h>
#include <CGAL/squared_distance_3.h>

namespace nurbs_verify {
namespace {

using Kernel = CGAL::Simple_cartesian<Real>;
using Point = Kernel::Point_3;
using Segment = Kernel::Segment_3;

Point to_point(const RealVec3& v) { return Point(v.x, v.y, v.z); }

class ChordProblem {
 public:
  ChordProblem(const ReferenceCurve& curve, const RealVec3& A, const RealVec3& B)
      : curve_(curve), A_(A), B_(B), segment_(to_point(A_), to_point(B_)) {
    ab_ = {B_.x - A_.x, B_.y - A_.y, B_.z - A_.z};
    ab2_ = ab_.x * ab_.x + ab_.y * ab_.y + ab_.z * ab_.z;
  }

  Real distance(const Real& u) const {
    const Real d2 = CGAL::squared_distance(to_point(curve_.point(u)), segment_);
    return sqrt(d2);
  }

  /// g(u) = <C(u) - Q(u), C'(u)>, half the derivative of the squared distance.
  Real slope(const Real& u) const {
    RealVec3 c, d;
    curve_.point_and_tangent(u, c, d);
    Real t(0);
    if (ab2_ > 0) {
      t = ((c.x - A_.x) * ab_.x + (c.y - A_.y) * ab_.y + (c.z - A_.z) * ab_.z) / ab2_;
      t = std::clamp(t, Real(0), Real(1));
    }
    const Real qx = A_.x + t * ab_.x, qy = A_.y + t * ab_.y, qz = A_.z + t * ab_.z;
    return (c.x - qx) * d.x + (c.y - qy) * d.y + (c.z - qz) * d.z;
  }

 private:
  const ReferenceCurve& curve_;
  RealVec3 A_, B_, ab_;
  Real ab2_;
  Segment segment_;
};

/// A sample of g along a smooth piece: exact where computed, "virtual" at a chord end, where
/// g is rounding noise and carries its known sign instead.
struct Node {
  Real u, g;
  bool exact;  ///< g computed (not the known sign at a chord end)
};

/// Nodes along the piece [lo, hi] of the step [a, b]: its two ends and kChordBracketSamples-1
/// interior samples. Where the segment ends on the curve at C(a), C(b) the distance is 0 there,
/// so g is + just after a and - just before b (`ends_on_curve`). An end at an interior knot is
/// sampled a hair inside the piece, so the knot's one-sided derivative of this piece is used.
std::vector<Node> piece_nodes(const ChordProblem& problem, const Real& lo, const Real& hi, const Real& a, const Real& b,
                              bool ends_on_curve) {
  std::vector<Node> nodes;
  const Real inset = (hi - lo) * Real("1e-20");
  if (lo == a && ends_on_curve)
    nodes.push_back({a, Real(1), false});
  else
    nodes.push_back({lo + inset, problem.slope(lo + inset), true});
  for (int k = 1; k < kChordBracketSamples; ++k) {
    const Real u = lo + (hi - lo) * k / kChordBracketSamples;
    nodes.push_back({u, problem.slope(u), true});
  }
  if (hi == b && ends_on_curve)
    nodes.push_back({b, Real(-1), false});
  else
    nodes.push_back({hi - inset, problem.slope(hi - inset), true});
  return nodes;
}

/// Replaces a chord end of the bracket [left, right] by a computed point of the same sign,
/// halving towards it (at most 100 times).
void make_bracket_exact(const ChordProblem& problem, Node& left, Node& right) {
  for (int halving = 0; !left.exact && halving < 100; ++halving) {
    const Real m = (left.u + right.u) / 2;
    const Real g = problem.slope(m);
    if (g > 0)
      left = {m, g, true};
    else
      right = {m, g, true};
  }
  for (int halving = 0; !right.exact && halving < 100; ++halving) {
    const Real m = (left.u + right.u) / 2;
    const Real g = problem.slope(m);
    if (g <= 0)
      right = {m, g, true};
    else
      left = {m, g, true};
  }
}

}  // namespace

namespace {

ChordError largest_distance(const ReferenceCurve& curve, const Real& a, const Real& b, const ChordProblem& problem,
                            bool ends_on_curve) {
  ChordError best{Real(0), a};
  auto consider = [&](const Real& u) {
    const Real d = problem.distance(u);
    if (d > best.distance) best = {d, u};
  };
  if (!ends_on_curve) consider(a), consider(b);

  // Smooth pieces between the knots inside (a, b); each knot is a candidate itself.
  std::vector<Real> cuts{a};
  for (const Real& k : curve.breakpoints())
    if (k > a && k < b) cuts.push_back(k);
  cuts.push_back(b);
  for (std::size_t i = 1; i + 1 < cuts.size(); ++i) consider(cuts[i]);

  // Near a maximum the distance is flat: a parameter error delta changes it by
  // O(delta^2), so locating the root to 1e-28 of the step gives the distance to ~1e-50.
  const Real tolerance("1e-28");
  auto polish = [&](Real x0, Real g0, Real x1, Real g1) {
    std::uintmax_t iterations = 200;
    const Real width = x1 - x0;
    const auto root = boost::math::tools::toms748_solve(
        [&](const Real& x) { return problem.slope(x); }, x0, x1, g0, g1,
        [&](const Real& l, const Real& r) { return abs(r - l) <= tolerance * width; }, iterations);
    consider((root.first + root.second) / 2);
  };

  for (std::size_t piece = 0; piece + 1 < cuts.size(); ++piece) {
    const Real lo = cuts[piece], hi = cuts[piece + 1];
    const std::vector<Node> nodes = piece_nodes(problem, lo, hi, a, b, ends_on_curve);
    for (std::size_t i = 0; i + 1 < nodes.size(); ++i) {
      Node left = nodes[i], right = nodes[i + 1];
      if (!(left.g > 0 && right.g <= 0)) continue;  // a maximum is a + to - change of g
      if (right.exact && right.g == 0) {
        consider(right.u);
        continue;
      }
      make_bracket_exact(problem, left, right);
      if (!left.exact || !right.exact) continue;  // a maximum closer than 2^-100 of the step to its end: distance ~0
      if (right.g == 0)
        consider(right.u);
      else
        polish(left.u, left.g, right.u, right.g);
    }
  }
  return best;
}

}  // namespace

ChordError chord_error(const ReferenceCurve& curve, const Real& a, const Real& b) {
  if (!(b > a)) return {Real(0), a};
  return largest_distance(curve, a, b, ChordProblem(curve, curve.point(a), curve.point(b)), true);
}

ChordError chord_error_to_segment(const ReferenceCurve& curve, const Real& a, const Real& b, const RealVec3& A,
                                  const RealVec3& B) {
  if (!(b > a)) return {ChordProblem(curve, A, B).distance(a), a};
  return largest_distance(curve, a, b, ChordProblem(curve, A, B), false);
}

}  // namespace nurbs_verify
