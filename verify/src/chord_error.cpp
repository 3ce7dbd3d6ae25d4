// The only translation unit that includes CGAL (its headers are slow to compile).
#include "nurbs_verify/chord_error.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

#include <boost/math/tools/roots.hpp>
#include <boost/math/tools/toms748_solve.hpp>

#include "nurbs_verify/cgal_real.hpp"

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
  ChordProblem(const ReferenceCurve& curve, const Real& a, const Real& b)
      : curve_(curve), A_(curve.point(a)), B_(curve.point(b)),
        segment_(to_point(A_), to_point(B_)) {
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

}  // namespace

ChordError chord_error(const ReferenceCurve& curve, const Real& a, const Real& b) {
  ChordError best{Real(0), a};
  if (!(b > a)) return best;
  const ChordProblem problem(curve, a, b);
  auto consider = [&](const Real& u) {
    const Real d = problem.distance(u);
    if (d > best.distance) best = {d, u};
  };

  // Smooth pieces between the knots inside (a, b); each knot is a candidate itself.
  std::vector<Real> cuts{a};
  for (const Real& k : curve.breakpoints())
    if (k > a && k < b) cuts.push_back(k);
  cuts.push_back(b);
  for (std::size_t i = 1; i + 1 < cuts.size(); ++i) consider(cuts[i]);

  const Real tolerance = Real(8) * std::numeric_limits<Real>::epsilon();
  for (std::size_t piece = 0; piece + 1 < cuts.size(); ++piece) {
    const Real lo = cuts[piece], hi = cuts[piece + 1];
    // Sample g strictly inside the piece (at the ends C' is one-sided) and bracket every
    // + to - sign change: a local maximum of the distance.
    Real prev_u = lo, prev_g(0);
    bool have_prev = false;
    for (int s = 0; s <= kChordBracketSamples; ++s) {
      Real u = lo + (hi - lo) * s / kChordBracketSamples;
      if (s == 0) u = lo + (hi - lo) * Real("1e-30");
      if (s == kChordBracketSamples) u = hi - (hi - lo) * Real("1e-30");
      const Real g = problem.slope(u);
      consider(u);
      if (have_prev && prev_g > 0 && g <= 0) {
        if (g == 0) {
          consider(u);
        } else {
          std::uintmax_t iterations = 200;
          const auto root = boost::math::tools::toms748_solve(
              [&](const Real& x) { return problem.slope(x); }, prev_u, u, prev_g, g,
              [&](const Real& x0, const Real& x1) { return abs(x1 - x0) <= tolerance * abs(x0); },
              iterations);
          consider((root.first + root.second) / 2);
        }
      }
      prev_u = u;
      prev_g = g;
      have_prev = true;
    }
  }
  return best;
}

}  // namespace nurbs_verify
