#pragma once
// G-code's straight and circular moves as exact NURBS (issue #37), so every variant and the
// reference run them as they run NURBS blocks: a line G1 is a degree-1 curve of its two ends; a
// planar arc G2/G3 is a rational quadratic of at most a quarter turn a piece, the circle exactly
// (P&T A7.1, eq. 7.33: the middle point where the end tangents meet, weight cos(dtheta / 2)).

#include <stdexcept>

#include "nurbs/vec3.hpp"
#include "nurbs_io/curve_file.hpp"

namespace nurbs_io {

/// The plane of an arc: G17 (X, Y; normal Z), G18 (Z, X; normal Y), G19 (Y, Z; normal X). An
/// arc is counterclockwise (G3) about the normal, from the plane's first axis to its second.
enum class ArcPlane { kXY, kZX, kYZ };

/// How far an arc's end may lie from the circle through its start about its centre, mm (the
/// programmed radius from start and from end must agree; beyond: a mistyped centre or end).
inline constexpr double kArcRadiusToleranceMm = 0.002;

/// Raised for a move that has no exact curve: its what() names the defect and the values.
class MoveError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The line from `from` to `to` (distinct points), mm.
CurveData line_move(const nurbs::Vec3<double>& from, const nurbs::Vec3<double>& to);

/// The arc from `from` to `to` about `centre` in `plane`, counterclockwise if `ccw` (G3), with
/// `extra_turns` full turns beyond the first (G-code's P word less one). Its end lies on the
/// circle of the start's radius at the end's angle (within kArcRadiusToleranceMm of `to`); an
/// end equal to its start is a full turn. Both ends must lie in one plane across its normal (a
/// helix is not rational: refused here).
CurveData arc_move(const nurbs::Vec3<double>& from, const nurbs::Vec3<double>& to, const nurbs::Vec3<double>& centre,
                   ArcPlane plane, bool ccw, int extra_turns = 0);

}  // namespace nurbs_io
