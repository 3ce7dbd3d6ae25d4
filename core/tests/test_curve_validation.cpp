// Every validation rule of a NurbsCurve, each with the field and index it must name.
#include <gtest/gtest.h>

#include <limits>

#include "nurbs/nurbs_curve.hpp"

namespace {

using nurbs::CurveError;
using nurbs::NurbsCurve;
using P = nurbs::Vec3<double>;

struct Bad {
  int degree = 2;
  std::vector<double> knots{0, 0, 0, 0.5, 1, 1, 1};
  std::vector<P> points{P(0, 0, 0), P(1, 1, 0), P(2, 0, 0), P(3, 1, 0)};
  std::vector<double> weights{};
};

CurveError error_of(const Bad& b) {
  try {
    NurbsCurve<double> c(b.degree, b.knots, b.points, b.weights);
  } catch (const CurveError& e) {
    return e;
  }
  ADD_FAILURE() << "curve was accepted";
  return CurveError("none", std::nullopt, "", "");
}

void expect_error(const Bad& b, const std::string& field, std::optional<std::size_t> index, const std::string& text) {
  const CurveError e = error_of(b);
  EXPECT_EQ(e.field(), field);
  EXPECT_EQ(e.index(), index);
  EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
}

TEST(CurveValidation, AcceptsAValidCurveAndDefaultsWeightsToOne) {
  Bad ok;
  NurbsCurve<double> c(ok.degree, ok.knots, ok.points);
  EXPECT_EQ(c.weights(), std::vector<double>(4, 1.0));
  EXPECT_EQ(c.u_begin(), 0.0);
  EXPECT_EQ(c.u_end(), 1.0);
}

TEST(CurveValidation, DegreeBelowOne) {
  Bad b;
  b.degree = 0;
  expect_error(b, "degree", std::nullopt, "between 1 and");
}

TEST(CurveValidation, DegreeAboveMaximum) {
  Bad b;
  b.degree = nurbs::kMaxDegree + 1;
  expect_error(b, "degree", std::nullopt, "value 10");
}

TEST(CurveValidation, TooFewControlPoints) {
  Bad b;
  b.points.resize(2);
  b.knots = {0, 0, 0, 1, 1};
  expect_error(b, "control_points", std::nullopt, "at least 3");
}

TEST(CurveValidation, NonFiniteCoordinate) {
  Bad b;
  b.points[2].y = std::numeric_limits<double>::quiet_NaN();
  expect_error(b, "control_points", 2u, "finite");
  b.points[2].y = std::numeric_limits<double>::infinity();
  expect_error(b, "control_points", 2u, "inf");
}

TEST(CurveValidation, WeightCountMismatch) {
  Bad b;
  b.weights = {1, 1, 1};
  expect_error(b, "weights", std::nullopt, "one weight per control point");
}

TEST(CurveValidation, WeightZeroNegativeOrNaN) {
  Bad b;
  b.weights = {1, 1, 0, 1};
  expect_error(b, "weights", 2u, "value 0");
  b.weights = {1, -0.5, 1, 1};
  expect_error(b, "weights", 1u, "value -0.5");
  b.weights = {1, 1, 1, std::numeric_limits<double>::quiet_NaN()};
  expect_error(b, "weights", 3u, "> 0");
}

TEST(CurveValidation, KnotCount) {
  Bad b;
  b.knots = {0, 0, 0, 1, 1, 1};
  expect_error(b, "knots", std::nullopt, "= 7 knots");
}

TEST(CurveValidation, NonFiniteKnot) {
  Bad b;
  b.knots[3] = std::numeric_limits<double>::quiet_NaN();
  expect_error(b, "knots", 3u, "finite");
}

TEST(CurveValidation, DecreasingKnots) {
  Bad b;
  b.points.push_back(P(4, 0, 0));
  b.knots = {0, 0, 0, 0.7, 0.5, 1, 1, 1};
  expect_error(b, "knots", 4u, "previous knot is 0.7");
}

TEST(CurveValidation, StartNotClamped) {
  Bad b;
  b.knots = {0, 0, 0.1, 0.5, 1, 1, 1};
  expect_error(b, "knots", 2u, "clamped start");
}

TEST(CurveValidation, EndNotClamped) {
  Bad b;
  b.knots = {0, 0, 0, 0.5, 0.9, 1, 1};
  expect_error(b, "knots", 4u, "clamped end");
}

TEST(CurveValidation, EndMultiplicityAboveDegreePlusOne) {
  Bad b;
  b.knots = {0, 0, 0, 1, 1, 1, 1};
  expect_error(b, "knots", 3u, "end knot is repeated");
  b.knots = {0, 0, 0, 0, 1, 1, 1};
  expect_error(b, "knots", 3u, "start knot is repeated");
}

TEST(CurveValidation, InteriorMultiplicityAboveDegree) {
  Bad b;
  b.points = {P(0, 0, 0), P(1, 1, 0), P(2, 0, 0), P(3, 1, 0), P(4, 0, 0), P(5, 1, 0)};
  b.knots = {0, 0, 0, 0.5, 0.5, 0.5, 1, 1, 1};
  expect_error(b, "knots", 3u, "multiplicity 3 exceeds the degree 2");
}

TEST(CurveValidation, EmptyDomain) {
  Bad b;
  b.knots = {1, 1, 1, 1, 1, 1, 1};
  expect_error(b, "knots", 2u, "empty parameter domain");
}

TEST(CurveValidation, CastToFloatRevalidates) {
  // Knots 1e-9 apart are distinct in double but merge in float, leaving a triple
  // interior knot on a quadratic.
  Bad b;
  b.points = {P(0, 0, 0), P(1, 1, 0), P(2, 0, 0), P(3, 1, 0), P(4, 0, 0), P(5, 1, 0)};
  b.knots = {0, 0, 0, 0.5, 0.5 + 1e-9, 0.5 + 2e-9, 1, 1, 1};
  NurbsCurve<double> c(b.degree, b.knots, b.points);
  EXPECT_THROW(c.cast<float>(), CurveError);
}

TEST(CurveValidation, CastToFloatRefusesAValueBeyondItsRangeAsTheFileWroteIt) {
  NurbsCurve<double> c(1, {0, 0, 1, 1}, {P(0, 0, 0), P(1e200, 0, 0)});
  try {
    (void)c.cast<float>();
    FAIL() << "no error";
  } catch (const CurveError& e) {
    EXPECT_NE(std::string(e.what()).find("index 1, value 1e+200: beyond the range of the chosen scalar type"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(NurbsCurve<double>(1, {0, 0, 1, 1}, {P(0, 0, 0), P(1e30, 0, 0)}).cast<float>());
}

}  // namespace
