#pragma once
// G-code's straight and circular moves as exact NURBS (issue #37), so every variant and the
// reference run them as they run NURBS blocks: a line G1 is a degree-1 curve of its two ends; a
// planar arc G2/G3 is a rational quadratic of at most a quarter turn a piece, the circle exactly
// (P&T A7.1, eq. 7.33: the middle point where the end tangents meet, weight cos(dtheta / 2)).
// A helix (an arc whose ends differ along the plane's normal) is not rational: it is that
// arc with the normal coordinate carried by the same weights, in pieces small enough that the
// fit lies within kHelixFitToleranceMm of the helix, and the bound it meets is stated.

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>

#include "nurbs/vec3.hpp"
#include "nurbs_io/arc_geometry.hpp"
#include "nurbs_io/curve_file.hpp"

namespace nurbs_io {

/// How far an arc's end may lie from the circle through its start about its centre, mm (the
/// programmed radius from start and from end must agree; beyond: a mistyped centre or end).
inline constexpr double kArcRadiusToleranceMm = 0.002;

/// Largest distance a helix's NURBS fit may lie from the helix, mm (far below any contour error
/// a controller is measured to; the bound a fit meets is in HelixFit::distance_bound_mm).
inline constexpr double kHelixFitToleranceMm = 1e-6;
/// On a rational quadratic piece of sweep d <= pi/2 (weight cos(d / 2)), the fraction of the
/// piece its weights carry a linear axis differs from the fraction of its angle by at most this
/// times d^2 (the lag is 0.02109 at d = pi/2, 0.008547 d^2, and its ratio to d^2 falls with d to
/// 0.00802; test ExactMoves.TheHelixLagBoundHoldsOnEveryPieceAngle samples it).
inline constexpr double kHelixLagPerSquareRadian = 0.0086;
/// Most pieces a helix's fit may have (a thread of 100 turns of 1 mm pitch needs about 7,000).
inline constexpr int kMaxHelixPieces = 1 << 17;

/// Raised for a move that has no exact curve: its what() names the defect and the values.
class MoveError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The arc or helix from `from` to `to` about `centre` in `plane`, counterclockwise if `ccw`
/// (G3), with `extra_turns` full turns beyond the first (G-code's P word less one). Its end is
/// on the circle of the start's radius at the end's angle, within `radius_tolerance_mm` of `to`
/// across the normal (the closed form ends there; the NURBS at `to`); an end at its start's angle
/// is a full turn. Throws MoveError.
ArcGeometry arc_geometry(const nurbs::Vec3<double>& from, const nurbs::Vec3<double>& to,
                         const nurbs::Vec3<double>& centre, ArcPlane plane, bool ccw, int extra_turns = 0,
                         double radius_tolerance_mm = kArcRadiusToleranceMm);

/// The line from `from` to `to` (distinct points), mm.
CurveData line_move(const nurbs::Vec3<double>& from, const nurbs::Vec3<double>& to);

/// A planar arc (rise 0) as its exact rational quadratic; a helix is refused here.
CurveData arc_move(const ArcGeometry& arc);
/// As arc_move(arc_geometry(...)).
CurveData arc_move(const nurbs::Vec3<double>& from, const nurbs::Vec3<double>& to, const nurbs::Vec3<double>& centre,
                   ArcPlane plane, bool ccw, int extra_turns = 0);

/// A helix's NURBS fit and the bound on its distance to the helix, mm, both ways (every point
/// of either lies within it of the other).
struct HelixFit {
  CurveData data;
  double distance_bound_mm = 0;
};
/// The fit of an arc or helix: the arc's pieces (subdivided until the bound is at most
/// kHelixFitToleranceMm) with the normal coordinate linear in each piece's weights.
HelixFit helix_move(const ArcGeometry& arc);

/// A move of `path` as a segment of its path: the curve built and checked (throws
/// nurbs::CurveError), with its program line, F, the path control in force and a helix's bound.
LoadedCurve move_segment(const std::string& path, CurveData data, MoveKind kind, std::size_t line,
                         std::optional<double> feed_mm_s, PathControl control, double fit_distance_mm = 0);

}  // namespace nurbs_io
