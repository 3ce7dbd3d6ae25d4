#include "nurbs_verify/path_distance.hpp"

#include <algorithm>
#include <cmath>

#include "nurbs_verify/interval.hpp"

namespace nurbs_verify {
namespace {

constexpr double kTurn = 6.283185307179586476925;

IntervalVec3 vec(const std::array<double, 3>& p) { return {Interval(p[0]), Interval(p[1]), Interval(p[2])}; }
Enclosure enclose(const Interval& i) { return {std::max(0.0, i.lower()), i.upper()}; }

/// a + t (b - a), enclosed: a point of the segment for t in [0, 1].
IntervalVec3 along(const std::array<double, 3>& a, const IntervalVec3& ab, double t) {
  const Interval s(t);
  return {Interval(a[0]) + s * ab.x, Interval(a[1]) + s * ab.y, Interval(a[2]) + s * ab.z};
}

/// The distance of an enclosed point q to the segment [a, b] and its projection's fraction.
MoveFoot segment_distance(const std::array<double, 3>& a, const std::array<double, 3>& b, const IntervalVec3& q) {
  const IntervalVec3 ab = relative_to(b, a), aq = q - vec(a);
  const Interval len2 = dot(ab, ab);
  if (!(len2.lower() > 0)) return {0, enclose(norm(aq))};  // a zero-length move: its point
  const Interval projection = dot(aq, ab);
  if (projection.upper() <= 0) return {0, enclose(norm(aq))};
  if (projection.lower() >= len2.upper()) return {1, enclose(norm(q - vec(b)))};
  const double t = std::clamp(median(projection) / median(len2), 0.0, 1.0);
  const Interval to_point = norm(q - along(a, ab, t));
  const Interval to_line = norm(cross(aq, ab)) / sqrt(len2);
  return {t, {std::clamp(to_line.lower(), 0.0, to_point.upper()), to_point.upper()}};
}

/// The angle of (x, y) from `start` the way `sweep` turns, in [0, 2 pi).
double turned(double x, double y, double start, double sweep) {
  double d = std::fmod((sweep >= 0 ? 1 : -1) * (std::atan2(y, x) - start), kTurn);
  return d < 0 ? d + kTurn : d;
}

}  // namespace

MoveFoot line_foot(const std::array<double, 3>& a, const std::array<double, 3>& b, const std::array<double, 3>& q) {
  IntervalRounding rounding;
  return segment_distance(a, b, vec(q));
}

MoveFoot arc_foot(const PlanarArc& arc, const std::array<double, 3>& q) {
  IntervalRounding rounding;
  const auto [ia, ib, in] = arc.axes;
  const double sweep = std::abs(arc.sweep_rad);
  const double angle = turned(q[ia] - arc.centre[ia], q[ib] - arc.centre[ib], arc.start_angle_rad, arc.sweep_rad);
  const auto circle = [&] {
    const Interval rho =
        sqrt(square(Interval(q[ia]) - Interval(arc.centre[ia])) + square(Interval(q[ib]) - Interval(arc.centre[ib])));
    return sqrt(square(rho - Interval(arc.radius_mm)) + square(Interval(q[in]) - Interval(arc.centre[in])));
  };
  if (sweep >= kTurn || (angle >= kArcEndAngleMarginRad && angle <= sweep - kArcEndAngleMarginRad))
    return {std::min(1.0, angle / sweep), enclose(circle())};
  const Interval from = norm(relative_to(q, arc.from)), to = norm(relative_to(q, arc.to));
  const bool nearer_start = from.upper() <= to.upper();
  const Interval& end = nearer_start ? from : to;
  if (angle > sweep + kArcEndAngleMarginRad && angle < kTurn - kArcEndAngleMarginRad)
    return {nearer_start ? 0.0 : 1.0, enclose(end)};
  // Within the margin of an end: the end bounds it above, the whole circle below.
  return {nearer_start ? 0.0 : 1.0, {std::clamp(circle().lower(), 0.0, end.upper()), end.upper()}};
}

LineStep line_step(const std::array<double, 3>& a, const std::array<double, 3>& b, double fa, double fb,
                   const std::array<double, 3>& A, const std::array<double, 3>& B) {
  IntervalRounding rounding;
  const IntervalVec3 ab = relative_to(b, a);
  LineStep out;
  out.arc_mm = enclose((Interval(fb) - Interval(fa)) * norm(ab));
  const MoveFoot at_a = segment_distance(A, B, along(a, ab, fa)), at_b = segment_distance(A, B, along(a, ab, fb));
  out.chord_mm = {std::max(at_a.distance.lo, at_b.distance.lo), std::max(at_a.distance.hi, at_b.distance.hi)};
  out.chord_at_fraction = at_a.distance.hi >= at_b.distance.hi ? fa : fb;
  return out;
}

ArcStep arc_step(const PlanarArc& arc, double fa, double fb, const std::array<double, 3>& A,
                 const std::array<double, 3>& B) {
  IntervalRounding rounding;
  const int ia = arc.axes[0], ib = arc.axes[1];
  const double sweep = std::abs(arc.sweep_rad);
  ArcStep out;
  out.arc_mm = enclose(Interval(arc.radius_mm) * Interval(sweep) * (Interval(fb) - Interval(fa)));
  // The circle's point at a fraction of the sweep, enclosed through the trigonometric error.
  const auto at = [&](double f) {
    const double angle = arc.start_angle_rad + f * arc.sweep_rad;
    const auto trig = [](double v) { return Interval(v - kArcTrigErrorRel, v + kArcTrigErrorRel); };
    IntervalVec3 p{Interval(arc.centre[0]), Interval(arc.centre[1]), Interval(arc.centre[2])};
    Interval* axis[3] = {&p.x, &p.y, &p.z};
    *axis[ia] += Interval(arc.radius_mm) * trig(std::cos(angle));
    *axis[ib] += Interval(arc.radius_mm) * trig(std::sin(angle));
    return p;
  };
  std::array<double, 8> candidates{fa, fb};
  std::size_t n = 2;
  const double na = -(B[ib] - A[ib]), nb = B[ia] - A[ia];  // the chord's normal in the plane
  const double directions[][2] = {{na, nb},
                                  {-na, -nb},
                                  {A[ia] - arc.centre[ia], A[ib] - arc.centre[ib]},
                                  {arc.centre[ia] - A[ia], arc.centre[ib] - A[ib]},
                                  {B[ia] - arc.centre[ia], B[ib] - arc.centre[ib]},
                                  {arc.centre[ia] - B[ia], arc.centre[ib] - B[ib]}};
  for (const auto& d : directions) {
    if (d[0] == 0 && d[1] == 0) continue;
    const double f = turned(d[0], d[1], arc.start_angle_rad, arc.sweep_rad) / sweep;
    if (f > fa && f < fb) candidates[n++] = f;
  }
  out.chord_mm = {0, 0};
  for (std::size_t k = 0; k < n; ++k) {
    const MoveFoot d = segment_distance(A, B, at(candidates[k]));
    if (d.distance.hi > out.chord_mm.hi) out.chord_at_fraction = candidates[k];
    out.chord_mm = {std::max(out.chord_mm.lo, d.distance.lo), std::max(out.chord_mm.hi, d.distance.hi)};
  }
  return out;
}

}  // namespace nurbs_verify
