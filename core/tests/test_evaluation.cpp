// Core evaluation on its own: basis properties, analytic shapes, derivatives by
// perturbation, and the same code in float, double and 50-digit multiprecision.
// (Core against the independent reference is in verify/tests.)
#include <gtest/gtest.h>

#include <boost/multiprecision/cpp_bin_float.hpp>

#include "fixture_curves.hpp"
#include "nurbs/evaluate.hpp"

namespace {

using Mp = boost::multiprecision::cpp_bin_float_50;

template <class S>
class EvaluationTyped : public ::testing::Test {};
using Scalars = ::testing::Types<float, double, Mp>;
TYPED_TEST_SUITE(EvaluationTyped, Scalars);

/// Tolerance on a quantity of magnitude ~1 for each scalar.
template <class S>
double tol() {
  return 64.0 * static_cast<double>(std::numeric_limits<S>::epsilon());
}

TYPED_TEST(EvaluationTyped, BasisFunctionsSumToOneAndDerivativesToZero) {
  using S = TypeParam;
  const auto c = fixtures::random_curve<S>(7);
  for (int i = 0; i <= 50; ++i) {
    const S u = S(i) / S(50);
    const std::size_t span = nurbs::find_span(c.knots(), c.degree(), u);
    nurbs::BasisDerivatives<2, S> N;
    nurbs::basis_derivatives<2>(c.knots(), c.degree(), span, u, N);
    S sum0(0), sum1(0), sum2(0);
    for (int j = 0; j <= c.degree(); ++j) {
      EXPECT_GE(static_cast<double>(N[0][j]), -tol<S>());
      sum0 += N[0][j];
      sum1 += N[1][j];
      sum2 += N[2][j];
    }
    // Errors are formed in S, so the multiprecision case is checked at its own precision.
    EXPECT_LE(std::abs(static_cast<double>(sum0 - S(1))), tol<S>()) << "u = " << static_cast<double>(u);
    EXPECT_LE(std::abs(static_cast<double>(sum1)), 100 * tol<S>());
    EXPECT_LE(std::abs(static_cast<double>(sum2)), 10000 * tol<S>());
  }
}

TYPED_TEST(EvaluationTyped, QuarterCircleHasRadiusTenAndTangentOrthogonalToRadius) {
  using S = TypeParam;
  const auto c = fixtures::quarter_circle<S>();
  for (int i = 0; i <= 40; ++i) {
    const S u = S(i) / S(40);
    const auto d = nurbs::derivatives<2>(c, u);
    EXPECT_LE(std::abs(static_cast<double>(nurbs::norm(d[0]) - S(10))), 10 * tol<S>()) << "u = " << i / 40.0;
    EXPECT_LE(std::abs(static_cast<double>(nurbs::dot(d[0], d[1]) / nurbs::norm(d[1]))), 20 * tol<S>());
  }
  // Exact end points: C(0) = (10, 0), C(1) = (0, 10).
  EXPECT_EQ(static_cast<double>(nurbs::point(c, S(0)).x), 10.0);
  EXPECT_LE(std::abs(static_cast<double>(nurbs::point(c, S(1)).y - S(10))), 10 * tol<S>());
}

TYPED_TEST(EvaluationTyped, LineIsLinearInTheParameter) {
  using S = TypeParam;
  const auto c = fixtures::line<S>();
  const auto d = nurbs::derivatives<3>(c, S(0.25));
  EXPECT_NEAR(static_cast<double>(d[0].z), 30.0, 30 * tol<S>());
  EXPECT_NEAR(static_cast<double>(d[1].y), 40.0, 40 * tol<S>());
  EXPECT_EQ(static_cast<double>(d[2].x), 0.0);  // orders above the degree vanish
  EXPECT_EQ(static_cast<double>(d[3].z), 0.0);
}

TEST(Evaluation, DerivativesAgreeWithTaylorPerturbation) {
  // C(u+h) = C + h C' + h^2/2 C'' + O(h^3): the residual must fall 8x per halving of h,
  // and C''' closes the next order (residual with it falls 16x).
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const auto c = fixtures::random_curve<double>(seed);
    const auto& U = c.knots();
    for (std::size_t s = static_cast<std::size_t>(c.degree()); s <= c.n(); s += 2) {
      // Mid-span, with h small enough that u + h stays in the span: the Taylor series of
      // a knot span's rational piece, not of its neighbour.
      const double u = (U[s] + U[s + 1]) / 2;
      const double h = std::min(2e-3, (U[s + 1] - U[s]) / 8);
      const auto d = nurbs::derivatives<3>(c, u);
      auto residual = [&](double h, bool third) {
        const auto p = nurbs::point(c, u + h);
        auto r = p - d[0] - d[1] * h - d[2] * (h * h / 2);
        if (third) r -= d[3] * (h * h * h / 6);
        return nurbs::norm(r);
      };
      const double ratio2 = residual(h, false) / residual(h / 2, false);
      const double ratio3 = residual(h, true) / residual(h / 2, true);
      EXPECT_NEAR(ratio2, 8.0, 0.8) << "seed " << seed << " u " << u;
      EXPECT_NEAR(ratio3, 16.0, 2.5) << "seed " << seed << " u " << u;
    }
  }
}

TEST(Evaluation, FloatDoubleAndMultiprecisionAgree) {
  const auto cd = fixtures::random_curve<double>(3);
  const auto cm = cd.cast<Mp>();
  const auto cf = cd.cast<float>();
  for (int i = 0; i <= 100; ++i) {
    const double u = i / 100.0;
    const auto pd = nurbs::derivatives<2>(cd, u);
    const auto pm = nurbs::derivatives<2>(cm, Mp(u));
    const auto pf = nurbs::derivatives<2>(cf, static_cast<float>(u));
    // Coordinates are below 25 mm: double to 1e-12 mm, float to 2e-5 mm (20 nm; the data
    // themselves round to float).
    EXPECT_NEAR(pd[0].x, static_cast<double>(pm[0].x), 1e-12);
    EXPECT_NEAR(pd[0].y, static_cast<double>(pm[0].y), 1e-12);
    EXPECT_NEAR(static_cast<double>(pf[0].z), static_cast<double>(pm[0].z), 2e-5);
    EXPECT_NEAR(pd[1].x / static_cast<double>(pm[1].x), 1.0, 1e-9);
  }
}

TEST(Evaluation, FindSpanWithHintMatchesBinarySearch) {
  const auto c = fixtures::repeated_knots<double>();
  std::size_t hint = c.degree();
  for (int i = 0; i <= 1000; ++i) {
    const double u = i / 1000.0;
    const std::size_t plain = nurbs::find_span(c.knots(), c.degree(), u);
    hint = nurbs::find_span(c.knots(), c.degree(), u, hint);
    ASSERT_EQ(hint, plain) << "u = " << u;
    EXPECT_LE(c.knots()[plain], u);
    if (u < 1.0) {
      EXPECT_LT(u, c.knots()[plain + 1]);
    }
  }
  EXPECT_EQ(nurbs::find_span(c.knots(), c.degree(), std::numeric_limits<double>::quiet_NaN()),
            static_cast<std::size_t>(c.degree()));
}

}  // namespace
