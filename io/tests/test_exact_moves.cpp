// Lines and arcs as exact NURBS (exact_moves.hpp): every point of an arc on its circle to
// rounding, its direction, plane and pieces as G-code means them, and the moves that have no
// exact curve refused with what is wrong.
#include <gtest/gtest.h>

#include <cmath>

#include "nurbs/evaluate.hpp"
#include "nurbs/nurbs_curve.hpp"
#include "nurbs_io/exact_moves.hpp"

namespace {

using nurbs::Vec3;
using nurbs_io::ArcPlane;

nurbs::NurbsCurve<double> curve_of(const nurbs_io::CurveData& d) {
  return {d.degree, d.knots, d.control_points, d.weights};
}

// The largest |distance from the centre - R| over many parameters, in the plane's two axes.
double worst_radius_error(const nurbs::NurbsCurve<double>& c, double R, double ca, double cb, int a, int b) {
  double worst = 0;
  for (int i = 0; i <= 4000; ++i) {
    const Vec3<double> p = nurbs::point(c, c.u_begin() + (c.u_end() - c.u_begin()) * i / 4000.0);
    const double pa = a == 0 ? p.x : a == 1 ? p.y : p.z, pb = b == 0 ? p.x : b == 1 ? p.y : p.z;
    worst = std::max(worst, std::abs(std::hypot(pa - ca, pb - cb) - R));
  }
  return worst;
}

TEST(ExactMoves, AFullCircleIsFourQuarterPiecesOnItsCircle) {
  const Vec3<double> start(35, 20, 5), centre(25, 20, 5);  // R = 10
  const auto d = nurbs_io::arc_move(start, start, centre, ArcPlane::kXY, false);
  EXPECT_EQ(d.degree, 2);
  EXPECT_EQ(d.control_points.size(), 9u);  // four quarter pieces
  const auto c = curve_of(d);
  EXPECT_LT(worst_radius_error(c, 10, 25, 20, 0, 1), 1e-12);
  const Vec3<double> end = nurbs::point(c, c.u_end());
  EXPECT_NEAR(end.x, 35, 1e-12);
  EXPECT_NEAR(end.y, 20, 1e-12);
  EXPECT_NEAR(nurbs::point(c, 0.37).z, 5.0, 1e-14);  // the plane's normal coordinate stays, to rounding
}

TEST(ExactMoves, G3IsCounterclockwiseAndG2ClockwiseAboutTheNormal) {
  const Vec3<double> from(10, 0, 0), to(0, 10, 0), centre(0, 0, 0);
  const auto ccw = curve_of(nurbs_io::arc_move(from, to, centre, ArcPlane::kXY, true));  // a quarter
  const Vec3<double> mid = nurbs::point(ccw, 0.5);  // symmetric weights: the middle angle, 45 degrees
  EXPECT_NEAR(mid.x, 10 * std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(mid.y, 10 * std::sqrt(0.5), 1e-12);
  const auto d = nurbs_io::arc_move(from, to, centre, ArcPlane::kXY, false);  // three quarters the other way
  EXPECT_EQ(d.control_points.size(), 7u);
  const auto cw = curve_of(d);
  const Vec3<double> half = nurbs::point(cw, 0.5);  // -135 degrees
  EXPECT_NEAR(half.x, -10 * std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(half.y, -10 * std::sqrt(0.5), 1e-12);
  EXPECT_LT(worst_radius_error(cw, 10, 0, 0, 0, 1), 1e-12);
}

TEST(ExactMoves, G18ArcsLieInTheZXPlaneAndExtraTurnsAddPieces) {
  // G18: Z first, X second, normal Y; counterclockwise from Z to X.
  const Vec3<double> from(0, 7, 4), centre(0, 7, 0), to(4, 7, 0);
  const auto c = curve_of(nurbs_io::arc_move(from, to, centre, ArcPlane::kZX, true));
  const Vec3<double> mid = nurbs::point(c, 0.5);
  EXPECT_NEAR(mid.z, 4 * std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(mid.x, 4 * std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(mid.y, 7.0, 1e-14);
  EXPECT_LT(worst_radius_error(c, 4, 0, 0, 2, 0), 1e-12);
  const auto twice = nurbs_io::arc_move(from, from, centre, ArcPlane::kZX, true, 1);  // P2: two turns
  EXPECT_EQ(twice.control_points.size(), 17u);
}

TEST(ExactMoves, MovesWithoutAnExactCurveAreRefusedWithTheirValues) {
  const Vec3<double> o(0, 0, 0);
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const nurbs_io::MoveError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([&] {
              nurbs_io::arc_move({10, 0, 0}, {0, 10.01, 0}, o, ArcPlane::kXY, true);
            }).find("radius to the end 10.01 mm differs from radius to the start 10 mm"),
            std::string::npos);
  EXPECT_NE(message([&] {
              nurbs_io::arc_move({10, 0, 0}, {0, 10, 3}, o, ArcPlane::kXY, true);
            }).find("a helix"),
            std::string::npos);
  EXPECT_NE(message([&] {
              nurbs_io::arc_move(o, {0, 0, 0}, o, ArcPlane::kXY, true);
            }).find("radius 0"),
            std::string::npos);
  EXPECT_NE(message([&] { nurbs_io::line_move({1, 2, 3}, {1, 2, 3}); }).find("no length"), std::string::npos);
  // Within the tolerance the arc ends at the programmed end, as a controller does, its last
  // piece that close to the circle of the start's radius.
  const auto c = curve_of(nurbs_io::arc_move({10, 0, 0}, {0, 10.001, 0}, o, ArcPlane::kXY, true));
  EXPECT_EQ(nurbs::point(c, c.u_end()).y, 10.001);
  EXPECT_LT(worst_radius_error(c, 10, 0, 0, 0, 1), 0.001 + 1e-12);
  EXPECT_GT(worst_radius_error(c, 10, 0, 0, 0, 1), 0.0009);
}

TEST(ExactMoves, ALineIsItsTwoEnds) {
  const auto c = curve_of(nurbs_io::line_move({0, 0, 0}, {3, 4, 12}));
  const Vec3<double> p = nurbs::point(c, 0.25);
  EXPECT_DOUBLE_EQ(p.x, 0.75);
  EXPECT_DOUBLE_EQ(p.y, 1.0);
  EXPECT_DOUBLE_EQ(p.z, 3.0);
}

// The lag of a linear axis carried by a quarter-or-less piece's weights, sampled densely at
// piece angles up to 90 degrees, stays under the bound the helix fit states.
TEST(ExactMoves, TheHelixLagBoundHoldsOnEveryPieceAngle) {
  for (int k = 1; k <= 90; ++k) {
    const double d = k * 3.14159265358979323846 / 180, a = d / 2, w = std::cos(a);
    double worst = 0;
    for (int i = 0; i <= 20000; ++i) {
      const double u = i / 20000.0, t = 2 * u - 1;
      const double s = (u * (1 - u) * w + u * u) / ((1 - u) * (1 - u) + 2 * u * (1 - u) * w + u * u);
      const double angle = std::atan2(2 * t * std::sin(a), std::cos(a) * (1 + t * t) + 1 - t * t) + a;
      worst = std::max(worst, std::abs(s - angle / d));
    }
    EXPECT_LE(worst, nurbs_io::kHelixLagPerSquareRadian * d * d) << k << " degrees";
    EXPECT_GE(worst, 0.9 * nurbs_io::kHelixLagPerSquareRadian * d * d) << k << " degrees: the bound is not tight";
  }
}

// A helix of three turns, R 8, rise 6 mm: every point of its fit lies within the stated bound of
// the closed form at the point's own angle, and the fit ends where the helix does.
TEST(ExactMoves, AHelixFitLiesWithinItsBoundOfTheClosedForm) {
  const Vec3<double> from(18, 0, 0), centre(10, 0, 0), to(18, 0, -6);
  const auto arc = nurbs_io::arc_geometry(from, to, centre, ArcPlane::kXY, true, 2);
  EXPECT_NEAR(arc.sweep_rad, 6 * 3.14159265358979323846, 1e-12);
  EXPECT_THROW(nurbs_io::arc_move(arc), nurbs_io::MoveError);
  const auto fit = nurbs_io::helix_move(arc);
  EXPECT_LE(fit.distance_bound_mm, nurbs_io::kHelixFitToleranceMm);
  const auto c = curve_of(fit.data);
  double worst = 0;
  double turns = 0, last_angle = 0;
  for (int i = 0; i <= 60000; ++i) {
    const Vec3<double> p = nurbs::point(c, c.u_begin() + (c.u_end() - c.u_begin()) * i / 60000.0);
    double angle = std::atan2(p.y, p.x - 10);
    if (i > 0 && angle < last_angle - 3) turns += 1;  // unwrap
    last_angle = angle;
    const double fraction = (angle + 2 * 3.14159265358979323846 * turns) / arc.sweep_rad;
    const Vec3<double> h = arc.point_at(fraction);
    worst =
        std::max(worst, std::sqrt((p.x - h.x) * (p.x - h.x) + (p.y - h.y) * (p.y - h.y) + (p.z - h.z) * (p.z - h.z)));
  }
  EXPECT_LE(worst, fit.distance_bound_mm);
  EXPECT_GE(worst, 0.5 * fit.distance_bound_mm);  // the bound is near what the fit does
  const Vec3<double> end = nurbs::point(c, c.u_end());
  EXPECT_NEAR(end.z, -6, 1e-12);
  EXPECT_NEAR(end.x, 18, 1e-12);
}

}  // namespace
