#include "nurbs_io/exact_moves.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

namespace nurbs_io {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string mm(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g mm", v);
  return buf;
}

double get(const nurbs::Vec3<double>& v, int i) { return i == 0 ? v.x : i == 1 ? v.y : v.z; }

/// The point with the plane's coordinates (pa, pb) and normal coordinate pn.
nurbs::Vec3<double> place(const nurbs::Vec3<double>& like, const std::array<int, 3>& axes, double pa, double pb,
                          double pn) {
  std::array<double, 3> p{like.x, like.y, like.z};
  p[static_cast<std::size_t>(axes[0])] = pa;
  p[static_cast<std::size_t>(axes[1])] = pb;
  p[static_cast<std::size_t>(axes[2])] = pn;
  return {p[0], p[1], p[2]};
}

}  // namespace

CurveData line_move(const nurbs::Vec3<double>& from, const nurbs::Vec3<double>& to) {
  if (from.x == to.x && from.y == to.y && from.z == to.z) throw MoveError("a line of no length");
  CurveData d;
  d.units = "mm";
  d.degree = 1;
  d.knots = {0, 0, 1, 1};
  d.control_points = {from, to};
  d.weights = {1, 1};
  return d;
}

std::array<int, 3> plane_axes(ArcPlane plane) {
  switch (plane) {
    case ArcPlane::kZX: return {2, 0, 1};
    case ArcPlane::kYZ: return {1, 2, 0};
    case ArcPlane::kXY: break;
  }
  return {0, 1, 2};
}

nurbs::Vec3<double> ArcGeometry::point_at(double fraction) const {
  const std::array<int, 3> axes = plane_axes(plane);
  const double ca = get(centre, axes[0]), cb = get(centre, axes[1]);
  const double start = std::atan2(get(from, axes[1]) - cb, get(from, axes[0]) - ca);
  return place(from, axes, ca + radius_mm * std::cos(start + sweep_rad * fraction),
               cb + radius_mm * std::sin(start + sweep_rad * fraction), get(from, axes[2]) + rise_mm * fraction);
}

ArcGeometry arc_geometry(const nurbs::Vec3<double>& from, const nurbs::Vec3<double>& to,
                         const nurbs::Vec3<double>& centre, ArcPlane plane, bool ccw, int extra_turns,
                         double radius_tolerance_mm) {
  const std::array<int, 3> axes = plane_axes(plane);
  const int a = axes[0], b = axes[1], n = axes[2];
  if (extra_turns < 0) throw MoveError("a negative number of extra turns");
  const double ca = get(centre, a), cb = get(centre, b);
  const double sa = get(from, a) - ca, sb = get(from, b) - cb, ea = get(to, a) - ca, eb = get(to, b) - cb;
  const double r = std::hypot(sa, sb), r_end = std::hypot(ea, eb);
  if (!(r > 0)) throw MoveError("the arc's start is its centre (radius 0)");
  if (!(r_end > 0)) throw MoveError("the arc's end is its centre (radius 0)");
  if (!(std::abs(r_end - r) <= radius_tolerance_mm))
    throw MoveError("radius to the end " + mm(r_end) + " differs from radius to the start " + mm(r) + " by more than " +
                    mm(radius_tolerance_mm));
  // The swept angle, in (0, 2 pi] one way round, plus the extra turns.
  const double start = std::atan2(sb, sa), end = std::atan2(eb, ea);
  double sweep = ccw ? end - start : start - end;
  const double turn = 2 * kPi;
  while (sweep <= 0) sweep += turn;
  while (sweep > turn) sweep -= turn;
  sweep += turn * extra_turns;
  ArcGeometry arc;
  arc.from = from;
  arc.to = to;
  arc.centre = centre;
  arc.plane = plane;
  arc.radius_mm = r;
  arc.sweep_rad = ccw ? sweep : -sweep;
  arc.rise_mm = get(to, n) - get(from, n);
  return arc;
}

namespace {

/// The arc's pieces, `pieces` of them (each at most a quarter turn), the normal coordinate
/// linear in each piece's weights: exact for a planar arc (P&T A7.1), a fit for a helix.
CurveData arc_pieces(const ArcGeometry& arc, int pieces) {
  const std::array<int, 3> axes = plane_axes(arc.plane);
  const double ca = get(arc.centre, axes[0]), cb = get(arc.centre, axes[1]), base = get(arc.from, axes[2]);
  const double start = std::atan2(get(arc.from, axes[1]) - cb, get(arc.from, axes[0]) - ca);
  const double step = arc.sweep_rad / pieces, w = std::cos(step / 2), r = arc.radius_mm;
  const auto at = [&](double angle, double radius, double normal) {
    return place(arc.from, axes, ca + radius * std::cos(angle), cb + radius * std::sin(angle), normal);
  };
  CurveData d;
  d.units = "mm";
  d.degree = 2;
  d.control_points.push_back(arc.from);
  d.weights.push_back(1);
  d.knots = {0, 0, 0};
  for (int i = 1; i <= pieces; ++i) {
    const double end_angle = start + step * i;
    const double rise_mid = arc.rise_mm * (i - 0.5) / pieces, rise_end = arc.rise_mm * i / pieces;
    d.control_points.push_back(
        at(end_angle - step / 2, r / w, base + rise_mid));  // where the end tangents meet (eq. 7.33)
    d.weights.push_back(w);
    // The last piece ends at the programmed end, as a controller does (an exact circle when it is on it).
    d.control_points.push_back(i == pieces ? arc.to : at(end_angle, r, base + rise_end));
    d.weights.push_back(1);
    const double k = static_cast<double>(i) / pieces;
    if (i < pieces) d.knots.insert(d.knots.end(), {k, k});
  }
  d.knots.insert(d.knots.end(), {1, 1, 1});
  return d;
}

int quarter_pieces(const ArcGeometry& arc) {
  return std::max(1, static_cast<int>(std::ceil(std::abs(arc.sweep_rad) / (kPi / 2) - 1e-12)));
}

}  // namespace

CurveData arc_move(const ArcGeometry& arc) {
  if (arc.rise_mm != 0)
    throw MoveError("the ends differ across the arc's plane (" + mm(arc.rise_mm) + "): a helix, not a planar arc");
  return arc_pieces(arc, quarter_pieces(arc));
}

CurveData arc_move(const nurbs::Vec3<double>& from, const nurbs::Vec3<double>& to, const nurbs::Vec3<double>& centre,
                   ArcPlane plane, bool ccw, int extra_turns) {
  return arc_move(arc_geometry(from, to, centre, plane, ccw, extra_turns));
}

HelixFit helix_move(const ArcGeometry& arc) {
  // A piece of sweep d and rise h lies within |h| * kHelixLagPerSquareRadian * d^2 of the helix:
  // its plane coordinates are on the circle, its normal one off by h times the lag.
  const double sweep = std::abs(arc.sweep_rad), rise = std::abs(arc.rise_mm);
  const auto bound = [&](double n) { return rise / n * kHelixLagPerSquareRadian * (sweep / n) * (sweep / n); };
  double n = quarter_pieces(arc);
  if (bound(n) > kHelixFitToleranceMm)
    n = std::max(n, std::ceil(std::cbrt(rise * kHelixLagPerSquareRadian * sweep * sweep / kHelixFitToleranceMm)));
  if (!(n <= kMaxHelixPieces)) {  // n may be beyond any integer type (seed canon/helix-rise-1e32.txt): a double
    char pieces[40];
    std::snprintf(pieces, sizeof pieces, "%.3g", n);
    throw MoveError("a helix of " + mm(rise) + " rise over " + std::to_string(sweep / (2 * kPi)) + " turns needs " +
                    pieces + " pieces (at most " + std::to_string(kMaxHelixPieces) + ")");
  }
  HelixFit fit;
  fit.data = arc_pieces(arc, static_cast<int>(n));
  fit.distance_bound_mm = bound(n);
  return fit;
}

LoadedCurve move_segment(const std::string& path, CurveData data, MoveKind kind, std::size_t line,
                         std::optional<double> feed_mm_s, PathControl control, double fit_distance_mm) {
  data.planar = true;
  for (const auto& p : data.control_points) data.planar = data.planar && p.z == 0.0;
  nurbs::NurbsCurve<double> curve(data.degree, data.knots, data.control_points, data.weights);
  LoadedCurve seg{path, std::move(data), std::move(curve), line, line, feed_mm_s};
  seg.move = kind;
  seg.path_control = control;
  seg.fit_distance_mm = fit_distance_mm;
  return seg;
}

}  // namespace nurbs_io
