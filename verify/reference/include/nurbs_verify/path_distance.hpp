#pragma once
// A position's distance to a line or a circular arc of a program, certified in closed form
// (issue #47): the foot and the distance enclosed in intervals of doubles with outward rounding,
// the recorded stream's contour error where a move has a closed form. A few dozen operations a
// distance, against a NURBS search's thousands (certified_foot.hpp); the same figure.

#include <array>

#include "nurbs_verify/certified_step.hpp"

namespace nurbs_verify {

/// The nearest point of a move to a position: where (a fraction of the move, 0 at its start, 1 at
/// its end) and how far, enclosed (mm).
struct MoveFoot {
  double fraction = 0;
  Enclosure distance;
};

/// The segment from a to b (mm) and q's distance to it: above by |q - p| for a point p of the
/// segment (the projection's, clamped), below by q's distance to the line through a and b
/// (|aq x ab| / |ab|) or, where the projection falls surely before a (after b), by |q - a| (|q - b|).
MoveFoot line_foot(const std::array<double, 3>& a, const std::array<double, 3>& b, const std::array<double, 3>& q);

/// A planar circular arc: its centre, radius and normal coordinate (its plane's), its start
/// angle and signed sweep (> 0 counterclockwise about the plane's normal), its plane's axes as
/// indices of (x, y, z): first, second, normal.
struct PlanarArc {
  std::array<double, 3> centre{};
  std::array<int, 3> axes{0, 1, 2};
  double radius_mm = 0, start_angle_rad = 0, sweep_rad = 0;
  std::array<double, 3> from{}, to{};  ///< its ends (on the circle)
};

/// Angle from a sweep's end within which a position's foot is bounded by that end, rad: a
/// thousand times the rounding of a double's atan2 and of the start angle it is taken from.
inline constexpr double kArcEndAngleMarginRad = 1e-12;

/// q's distance to the arc: sqrt((rho - R)^2 + dn^2) where q's angle about the centre lies
/// within the sweep (rho its distance from the axis, dn from the plane), the nearer end's
/// distance where it lies outside; near an end, above by that end, below by the whole circle.
MoveFoot arc_foot(const PlanarArc& arc, const std::array<double, 3>& q);

/// The step from sample A to sample B whose feet lie on one line at fractions fa <= fb: its arc
/// along the line, |fb - fa| |ab|, and its chord error, the line piece's largest distance from
/// [A, B], reached at an end of the piece (the distance to a segment is convex along a line).
struct LineStep {
  Enclosure arc_mm, chord_mm;
  double chord_at_fraction = 0;
};
LineStep line_step(const std::array<double, 3>& a, const std::array<double, 3>& b, double fa, double fb,
                   const std::array<double, 3>& A, const std::array<double, 3>& B);

/// The step from sample A to sample B whose feet lie on one circular arc at fractions fa <= fb,
/// both samples in the arc's plane: its arc, R |sweep| (fb - fa), and its chord error, the arc
/// piece's largest distance from [A, B], reached at an end of the piece or where that distance
/// is stationary along the circle (the radius along the chord's normal, or through A or B). The
/// circle's points there are enclosed (a double's cosine and sine within kArcTrigErrorRel).
struct ArcStep {
  Enclosure arc_mm, chord_mm;
  double chord_at_fraction = 0;
};
/// A double's cosine or sine lies within this of the true value (glibc's are within 1 ulp).
inline constexpr double kArcTrigErrorRel = 4.5e-16;
ArcStep arc_step(const PlanarArc& arc, double fa, double fb, const std::array<double, 3>& A,
                 const std::array<double, 3>& B);

}  // namespace nurbs_verify
