#pragma once
// The closest point of the curve to a position, certified: an enclosure of min_u |C(u) - q| and
// a parameter where it is reached within that enclosure, by branch and bound over the whole
// domain. What it proves: the true minimum distance lies in [lo, hi]. Below: a knot span's
// curve lies in the box of its control points, a parameter box's in that of its Bezier points
// (the convex hull property, weights > 0), and a box's distance by its natural extension and by
// the second-order forms of |C - q|^2 about its probe (where Newton on its derivative settles)
// and its ends, minimised exactly; above: distances enclosed at points of the curve. A span or
// box whose lower bound is over the best point's distance (plus the tie distance) holds neither
// the minimum nor a tie, and is dropped. Work is bounded by kCertifiedFootMaxBoxes a position,
// after which the enclosure is what was reached.

#include <array>
#include <cstddef>
#include <limits>
#include <vector>

#include "nurbs_verify/certified_curve.hpp"
#include "nurbs_verify/certified_step.hpp"

namespace nurbs_verify {

/// The width a foot's distance is narrowed to, mm (issue #36: a contour error within 1e-12 mm).
inline constexpr double kCertifiedFootWidthMm = 5e-13;
/// Boxes one position's search may evaluate: the bound on its work.
inline constexpr std::size_t kCertifiedFootMaxBoxes = 4096;
/// The same in the wide arithmetic (about 30 times a box's cost), tried where doubles did not decide.
inline constexpr std::size_t kWideFootMaxBoxes = 128;

struct CertifiedFoot {
  double u = 0;           ///< a parameter whose distance to q lies in `distance`
  Enclosure distance;     ///< the distance of this place's closest point, mm
  std::size_t boxes = 0;  ///< parameter boxes evaluated for the whole search (the first foot's)
};

class CertifiedFootFinder {
 public:
  explicit CertifiedFootFinder(const CertifiedCurve& curve);

  /// The closest point first, then one point per other place where the curve passes q within
  /// tie_mm of the closest distance (the start and the end of a closed curve), in order of u.
  /// `hint`, a parameter near the foot (a stream's previous one), only speeds the search;
  /// `precision`, the arithmetic.
  std::vector<CertifiedFoot> closest_ties(const std::array<double, 3>& q, double tie_mm,
                                          double hint = std::numeric_limits<double>::quiet_NaN(),
                                          IntervalPrecision precision = IntervalPrecision::kDouble) const;

  /// |C(u) - q| enclosed: an upper bound of q's distance to the curve, from one point.
  Enclosure distance_at(double u, const std::array<double, 3>& q) const;

 private:
  struct Span {
    std::size_t span;
    double lo, hi;
    std::array<double, 3> min, max;  ///< the box of its control points
  };
  template <class I>
  std::vector<CertifiedFoot> search(const std::array<double, 3>& q, double tie_mm, double hint) const;
  const CertifiedCurve& curve_;
  std::vector<Span> spans_;
};

}  // namespace nurbs_verify
