// The arc bound of a period (arc_bound.hpp): never below the arc, and tight on short steps.
#include <gtest/gtest.h>

#include <cmath>

#include "fixture_curves.hpp"
#include "nurbs/arc_bound.hpp"
#include "nurbs/knot_span.hpp"

namespace {

using nurbs::EdgeNorm;

/// The arc of the quarter circle of radius 10 mm between two parameters, in closed form.
double circle_arc(const nurbs::NurbsCurve<double>& c, double a, double b) {
  const auto pa = nurbs::point(c, a), pb = nurbs::point(c, b);
  return 10.0 * (std::atan2(pb.y, pb.x) - std::atan2(pa.y, pa.x));
}

double bound(const nurbs::NurbsCurve<double>& c, const nurbs::SpanPolynomials<double>& poly, EdgeNorm norm, double a,
             double b) {
  const std::size_t span = nurbs::find_span(c.knots(), c.degree(), a);
  return norm == EdgeNorm::kL1 ? nurbs::arc_upper_bound<EdgeNorm::kL1>(poly, c.knots(), c.n(), span, a, b)
                               : nurbs::arc_upper_bound<EdgeNorm::kEuclidean>(poly, c.knots(), c.n(), span, a, b);
}

TEST(ArcBound, TheWholeQuarterCircleIsItsControlPolygon) {
  const auto c = fixtures::quarter_circle<double>();
  const nurbs::SpanPolynomials<double> poly(c);
  EXPECT_NEAR(bound(c, poly, EdgeNorm::kEuclidean, 0, 1), 20.0, 1e-12);  // (10,0) -> (10,10) -> (0,10)
  EXPECT_NEAR(bound(c, poly, EdgeNorm::kL1, 0, 1), 20.0, 1e-12);         // each edge on an axis
}

TEST(ArcBound, NeverBelowTheArcAndTightOnShortSteps) {
  const auto c = fixtures::quarter_circle<double>();
  const nurbs::SpanPolynomials<double> poly(c);
  for (double h : {0.5, 0.1, 0.01, 1e-3}) {
    for (double a = 0; a + h <= 1; a += 0.0937) {
      const double arc = circle_arc(c, a, a + h);
      const double l2 = bound(c, poly, EdgeNorm::kEuclidean, a, a + h);
      const double l1 = bound(c, poly, EdgeNorm::kL1, a, a + h);
      EXPECT_GE(l2, arc * (1 - 1e-13)) << a << " + " << h;
      EXPECT_GE(l1, l2 * (1 - 1e-13)) << a << " + " << h;
      EXPECT_LE(l1, l2 * std::sqrt(3.0) * (1 + 1e-13)) << a << " + " << h;
      // A Bezier polygon of a circular arc of angle phi is 2 tan(phi / 2) / phi of the arc.
      if (h <= 0.01) {
        EXPECT_LT(l2, arc * (1 + 1e-4)) << a << " + " << h;
      }
    }
  }
}

TEST(ArcBound, SumsThePiecesOfEverySpanAStepCrosses) {
  // A cubic over four spans, one of them empty (a knot of multiplicity 2), non-rational.
  const std::vector<double> U{0, 0, 0, 0, 0.3, 0.5, 0.5, 0.8, 1, 1, 1, 1};
  std::vector<nurbs::Vec3<double>> P;
  for (int i = 0; i < 8; ++i) P.emplace_back(i * 3.0, (i % 2) * 5.0, (i % 3) * 1.0);
  const nurbs::NurbsCurve<double> c(3, U, P);
  const nurbs::SpanPolynomials<double> poly(c);
  const double whole = bound(c, poly, EdgeNorm::kEuclidean, 0.1, 0.9);
  const double parts = bound(c, poly, EdgeNorm::kEuclidean, 0.1, 0.3) + bound(c, poly, EdgeNorm::kEuclidean, 0.3, 0.5) +
                       bound(c, poly, EdgeNorm::kEuclidean, 0.5, 0.8) + bound(c, poly, EdgeNorm::kEuclidean, 0.8, 0.9);
  EXPECT_NEAR(whole, parts, 1e-12 * whole);
  // Fine chords from below, the bound from above.
  double chords = 0;
  for (int k = 0; k < 4000; ++k)
    chords += nurbs::norm(nurbs::point(c, 0.1 + 0.8 * (k + 1) / 4000) - nurbs::point(c, 0.1 + 0.8 * k / 4000));
  EXPECT_GE(whole, chords);
  EXPECT_LT(whole, chords * 1.5);
}

}  // namespace
