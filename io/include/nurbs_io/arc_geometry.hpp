#pragma once
// A circular or helical move's closed form (G2/G3 or rs274's ARC_FEED): what the reader checks
// and builds its NURBS from (exact_moves.hpp), and what the whole-program figures measure
// distances to.

#include <array>

#include "nurbs/vec3.hpp"

namespace nurbs_io {

/// The plane of an arc: G17 (X, Y; normal Z), G18 (Z, X; normal Y), G19 (Y, Z; normal X). An
/// arc is counterclockwise (G3) about the normal, from the plane's first axis to its second.
enum class ArcPlane { kXY, kZX, kYZ };

/// The plane's axes as indices of (x, y, z): its first, its second and its normal.
std::array<int, 3> plane_axes(ArcPlane plane);

/// A circular or helical move as G-code gives it, checked: the closed form the reference and the
/// tests evaluate (angle and rise linear in the fraction of the move).
struct ArcGeometry {
  nurbs::Vec3<double> from, centre;
  nurbs::Vec3<double> to;  ///< the programmed end: the last piece ends there (off the circle by at most the tolerance)
  ArcPlane plane = ArcPlane::kXY;
  double radius_mm = 0;
  double sweep_rad = 0;  ///< signed: > 0 counterclockwise about the plane's normal (G3)
  double rise_mm = 0;    ///< along the plane's normal, end less start (0: a planar arc)
  /// The move's point at `fraction` of its angle, 0 at `from`, 1 at its end.
  nurbs::Vec3<double> point_at(double fraction) const;
};

}  // namespace nurbs_io
