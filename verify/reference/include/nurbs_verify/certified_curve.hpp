#pragma once
// The certified tier's evaluator: enclosures of C and C' over an interval of the parameter.
// What it proves: for every u in U (U inside one knot span), C(u) - O, C'(u) and C''(u) lie in
// the returned boxes. It holds the file's raw numbers (doubles, exact) and derives, for the span
// evaluated, the homogeneous points about a nearby origin O and the first and second derivative
// nets (P&T eq. 3.8, A3.3) in interval arithmetic; de Boor's triangle (P&T eq. 3.11) run on
// intervals encloses the value for every u of U, because each operation of it encloses its
// results (interval.hpp). It shares no code with core/ nor with
// the 50-digit ReferenceCurve, which stays the cross-check (certified_chord.hpp).

#include <array>
#include <cstddef>
#include <vector>

#include "nurbs_verify/certified_series.hpp"
#include "nurbs_verify/interval.hpp"

namespace nurbs_verify {

/// The highest degree evaluated (the curve files' is 9).
inline constexpr std::size_t kCertifiedMaxDegree = 11;

/// C, C' and C'' enclosed over a parameter interval, mm, mm/u and mm/u^2.
template <class I>
struct CertifiedPointOf {
  Vec3Of<I> c, d1, d2;
};
using CertifiedPoint = CertifiedPointOf<Interval>;

class CertifiedCurve {
 public:
  /// From a curve file's numbers (valid: the loader checked them; weights > 0). Throws
  /// std::invalid_argument for a degree over kCertifiedMaxDegree.
  CertifiedCurve(int degree, const std::vector<double>& knots, const std::vector<std::array<double, 3>>& points,
                 const std::vector<double>& weights);

  /// Encloses C - O, C' and C'' over [lo, hi], which lies in the span [knot(s), knot(s + 1)];
  /// O the origin, a nearby point (point_near(lo) is the best). The caller holds an
  /// IntervalRounding. I: Interval or WideInterval (wide_interval.hpp), the arithmetic.
  template <class I = Interval>
  CertifiedPointOf<I> evaluate(std::size_t span, double lo, double hi, const std::array<double, 3>& origin) const;
  /// The Taylor series of C - O about every x of X = [lo, hi] (in span s), its first `terms`
  /// coefficients: C^(k)(x) / k! from the homogeneous derivatives of every order (P&T A3.3, eq.
  /// 3.11), C = A / w by series division. The caller holds an IntervalRounding.
  template <class I = Interval>
  SeriesVec3Of<I> series(std::size_t span, double lo, double hi, const std::array<double, 3>& origin,
                         std::size_t terms) const;
  /// A box that holds C - O over [lo, hi] (in span s): that of the piece's Bezier points,
  /// blossoms of the span's homogeneous points at lo and hi (P&T eq. 5.13, de Boor's triangle
  /// with lo or hi at each level), projected: a rational Bezier piece with positive weights lies
  /// in their convex hull. Far tighter than evaluate() over a wide interval. The caller holds an
  /// IntervalRounding.
  template <class I = Interval>
  std::array<Vec3Of<I>, 2> piece_box(std::size_t span, double lo, double hi, const std::array<double, 3>& origin) const;
  /// The piece's Bezier points (degree() + 1 of them), projected, about O: the piece lies in their
  /// convex hull (positive weights), so a convex function of C is at most its largest value on
  /// them. The caller holds an IntervalRounding.
  template <class I = Interval>
  std::array<Vec3Of<I>, kCertifiedMaxDegree + 1> bezier_hull(std::size_t span, double lo, double hi,
                                                             const std::array<double, 3>& origin) const;
  const std::array<double, 3>& control_point(std::size_t i) const { return points_[i]; }
  /// A double point near C(u), the origin a step from u is best evaluated about: the homogeneous
  /// points w (P - O) then carry only what moves the curve from there, so their rounding (and a
  /// heavy weight's, whose point the curve lingers at) is of the step's size, not of the span's.
  /// The caller holds an IntervalRounding.
  std::array<double, 3> point_near(double u) const;
  std::size_t degree() const { return degree_; }
  /// The span s with knot(s) <= u < knot(s + 1) (the last non-empty one at u_end).
  std::size_t span_of(double u) const;
  /// Breakpoints strictly inside (a, b), in order.
  std::vector<double> breakpoints_inside(double a, double b) const;
  double knot(std::size_t i) const { return knots_[i]; }
  double u_begin() const { return knots_[degree_]; }
  double u_end() const { return knots_[knots_.size() - 1 - degree_]; }

 private:
  template <class I>
  using Homogeneous = std::array<I, 4>;  // (w x, w y, w z, w)
  template <class I>
  using Window = std::array<Homogeneous<I>, kCertifiedMaxDegree + 1>;  // a span's points, the first q + 1 used
  template <class I>
  Window<I> derivative_window(const Window<I>& previous, std::size_t size, std::size_t k, std::size_t first) const;
  template <class I>
  Window<I> span_net(std::size_t span, const std::array<double, 3>& origin) const;
  template <class I>
  void triangle_level(Window<I>& window, std::size_t degree, std::size_t knot_offset, std::size_t span,
                      std::size_t level, const I& u) const;
  template <class I>
  Window<I> bezier_points(const Window<I>& net, std::size_t span, double lo, double hi) const;
  template <class I>
  Homogeneous<I> de_boor(Window<I> window, std::size_t degree, std::size_t knot_offset, std::size_t span,
                         const I& u) const;

  std::size_t degree_;
  std::vector<double> knots_;
  std::vector<std::array<double, 3>> points_;
  std::vector<double> weights_;
};

}  // namespace nurbs_verify
