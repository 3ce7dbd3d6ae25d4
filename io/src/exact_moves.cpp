#include "nurbs_io/exact_moves.hpp"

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

/// The plane's axes as indices into (x, y, z): first, second, normal.
std::array<int, 3> axes_of(ArcPlane plane) {
  switch (plane) {
    case ArcPlane::kZX: return {2, 0, 1};
    case ArcPlane::kYZ: return {1, 2, 0};
    case ArcPlane::kXY: break;
  }
  return {0, 1, 2};
}

double get(const nurbs::Vec3<double>& v, int i) { return i == 0 ? v.x : i == 1 ? v.y : v.z; }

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

CurveData arc_move(const nurbs::Vec3<double>& from, const nurbs::Vec3<double>& to, const nurbs::Vec3<double>& centre,
                   ArcPlane plane, bool ccw, int extra_turns) {
  const std::array<int, 3> axes = axes_of(plane);  // not a structured binding: lambdas capture these (C++17)
  const int a = axes[0], b = axes[1], n = axes[2];
  if (get(from, n) != get(to, n))
    throw MoveError("the ends differ across the arc's plane (" + mm(get(to, n) - get(from, n)) +
                    "): a helix, not a planar arc");
  if (extra_turns < 0) throw MoveError("a negative number of extra turns");
  const double ca = get(centre, a), cb = get(centre, b);
  const double sa = get(from, a) - ca, sb = get(from, b) - cb, ea = get(to, a) - ca, eb = get(to, b) - cb;
  const double r = std::hypot(sa, sb), r_end = std::hypot(ea, eb);
  if (!(r > 0)) throw MoveError("the arc's start is its centre (radius 0)");
  if (!(std::abs(r_end - r) <= kArcRadiusToleranceMm))
    throw MoveError("radius to the end " + mm(r_end) + " differs from radius to the start " + mm(r) + " by more than " +
                    mm(kArcRadiusToleranceMm));
  // The swept angle, in (0, 2 pi] one way round, plus the extra turns.
  const double start = std::atan2(sb, sa), end = std::atan2(eb, ea);
  double sweep = ccw ? end - start : start - end;
  const double turn = 2 * kPi;
  while (sweep <= 0) sweep += turn;
  while (sweep > turn) sweep -= turn;
  sweep += turn * extra_turns;
  const int pieces = static_cast<int>(std::ceil(sweep / (kPi / 2) - 1e-12));  // at most 90 degrees
  const double step = (ccw ? 1 : -1) * sweep / pieces, w = std::cos(step / 2);
  const auto at = [&](double angle, double radius) {  // a point of the plane about the centre
    std::array<double, 3> p{from.x, from.y, from.z};
    p[static_cast<std::size_t>(a)] = ca + radius * std::cos(angle);
    p[static_cast<std::size_t>(b)] = cb + radius * std::sin(angle);
    return nurbs::Vec3<double>(p[0], p[1], p[2]);
  };
  CurveData d;
  d.units = "mm";
  d.degree = 2;
  d.control_points.push_back(from);
  d.weights.push_back(1);
  d.knots = {0, 0, 0};
  for (int i = 1; i <= pieces; ++i) {
    const double end_angle = start + step * i;
    d.control_points.push_back(at(end_angle - step / 2, r / w));  // where the end tangents meet (eq. 7.33)
    d.weights.push_back(w);
    d.control_points.push_back(at(end_angle, r));
    d.weights.push_back(1);
    const double k = static_cast<double>(i) / pieces;
    if (i < pieces) d.knots.insert(d.knots.end(), {k, k});
  }
  d.knots.insert(d.knots.end(), {1, 1, 1});
  return d;
}

}  // namespace nurbs_io
