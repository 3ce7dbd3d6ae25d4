// Core evaluation against the independent 50-digit reference, at every knot and at
// seeded random parameters, in double and float. Tolerances are named and published in
// the README ("Numerical guarantees").
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../../core/tests/fixture_curves.hpp"
#include "nurbs/evaluate.hpp"
#include "nurbs/span_polynomials.hpp"
#include "test_support.hpp"

namespace {

using nurbs_verify::Real;

/// Position error bound in units of the double epsilon times the curve's size (largest
/// control-point coordinate), and the float bound in the same units of float epsilon.
constexpr double kDoublePositionEps = 4;
constexpr double kFloatPositionEps = 4;
/// The span polynomials (power basis, Horner) used by the interpolators' periods.
constexpr double kPolynomialPositionEps = 8;
/// Derivative error bound relative to |C'| (and |C''|), in epsilons.
constexpr double kDoubleDerivativeEps = 512;

double size_of(const nurbs::NurbsCurve<double>& c) {
  double s = 0;
  for (const auto& p : c.control_points()) s = std::max({s, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  return s;
}

double dist(const nurbs_verify::RealVec3& r, double x, double y, double z) {
  const Real dx = r.x - x, dy = r.y - y, dz = r.z - z;
  return sqrt(dx * dx + dy * dy + dz * dz).convert_to<double>();
}

double norm(const nurbs_verify::RealVec3& r) { return sqrt(r.x * r.x + r.y * r.y + r.z * r.z).convert_to<double>(); }

/// Parameters to probe: every knot, its neighbours one ulp away, and 500 seeded randoms.
std::vector<double> probes(const nurbs::NurbsCurve<double>& c) {
  std::vector<double> u;
  for (double k : c.knots()) {
    u.push_back(k);
    if (k > c.u_begin()) u.push_back(std::nextafter(k, -1e300));
    if (k < c.u_end()) u.push_back(std::nextafter(k, 1e300));
  }
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> dist_u(c.u_begin(), c.u_end());
  for (int i = 0; i < 500; ++i) u.push_back(dist_u(rng));
  return u;
}

void check_curve(const std::string& name, const nurbs::NurbsCurve<double>& curve) {
  const auto ref = test_support::reference_of(curve);
  const auto curve_f = curve.cast<float>();
  const double scale = size_of(curve);
  const nurbs::SpanPolynomials<double> polynomials(curve);
  double worst_poly = 0, worst_poly_d = 0;
  double worst_double = 0, worst_float = 0, worst_d1 = 0, worst_d2 = 0;
  for (double u : probes(curve)) {
    const auto r = ref.derivatives(Real(u));
    const auto d = nurbs::derivatives<2>(curve, u);
    const double e0 = dist(r.c, d[0].x, d[0].y, d[0].z);
    const double e1 = dist(r.d1, d[1].x, d[1].y, d[1].z) / norm(r.d1);
    const double e2 = dist(r.d2, d[2].x, d[2].y, d[2].z) / std::max(norm(r.d2), norm(r.d1));
    worst_double = std::max(worst_double, e0);
    // The interpolators' own evaluator (span polynomials, Horner).
    const auto q = polynomials.derivatives(u, nurbs::find_span(curve.knots(), curve.degree(), u));
    const double q0 = dist(r.c, q[0].x, q[0].y, q[0].z);
    const double q1 = dist(r.d1, q[1].x, q[1].y, q[1].z) / norm(r.d1);
    const double q2 = dist(r.d2, q[2].x, q[2].y, q[2].z) / std::max(norm(r.d2), norm(r.d1));
    worst_poly = std::max(worst_poly, q0);
    worst_poly_d = std::max({worst_poly_d, q1, q2});
    EXPECT_LE(q0, kPolynomialPositionEps * DBL_EPSILON * scale) << name << " span polynomial C(u) at u = " << u;
    EXPECT_LE(q1, kDoubleDerivativeEps * DBL_EPSILON) << name << " span polynomial C'(u) at u = " << u;
    EXPECT_LE(q2, kDoubleDerivativeEps * DBL_EPSILON) << name << " span polynomial C''(u) at u = " << u;
    worst_d1 = std::max(worst_d1, e1);
    worst_d2 = std::max(worst_d2, e2);
    EXPECT_LE(e0, kDoublePositionEps * DBL_EPSILON * scale) << name << " double C(u) at u = " << u;
    EXPECT_LE(e1, kDoubleDerivativeEps * DBL_EPSILON) << name << " double C'(u) at u = " << u;
    EXPECT_LE(e2, kDoubleDerivativeEps * DBL_EPSILON) << name << " double C''(u) at u = " << u;
    // float: the curve data are rounded to float too, so float runs are checked against the
    // reference of the float-rounded data at the float-rounded parameter.
    const float uf = static_cast<float>(u);
    const auto pf = nurbs::point(curve_f, uf);
    const auto ref_f = test_support::reference_of(curve_f.cast<double>());
    const double ef = dist(ref_f.point(Real(static_cast<double>(uf))), pf.x, pf.y, pf.z);
    worst_float = std::max(worst_float, ef);
    EXPECT_LE(ef, kFloatPositionEps * FLT_EPSILON * scale) << name << " float C(u) at u = " << u;
  }
  std::printf(
      "%-16s worst |C - ref|: double %.3g nm (%.2f eps*size), float %.3g nm (%.2f eps*size); "
      "C' %.1f eps, C'' %.1f eps; span polynomials %.2f eps*size, derivatives %.1f eps\n",
      name.c_str(), worst_double * 1e6, worst_double / (DBL_EPSILON * scale), worst_float * 1e6,
      worst_float / (FLT_EPSILON * scale), worst_d1 / DBL_EPSILON, worst_d2 / DBL_EPSILON,
      worst_poly / (DBL_EPSILON * scale), worst_poly_d / DBL_EPSILON);
}

TEST(ReferenceVsCore, BundledCurves) {
  for (const char* name : {"paper-table1", "butterfly", "circle-r10", "line-3d"}) {
    const auto c = test_support::bundled(name);
    check_curve(name, c.curve);
  }
}

TEST(ReferenceVsCore, FixtureCurves) {
  check_curve("repeated_knots", fixtures::repeated_knots<double>());
  check_curve("near_cusp", fixtures::near_cusp<double>());
  for (unsigned seed = 1; seed <= 8; ++seed)
    check_curve("random_" + std::to_string(seed), fixtures::random_curve<double>(seed));
}

// nurbs-stress seed 7 case 263165: a run of seven equal points holding a weight of 9.7e8 beside
// ones of 0.035, whose spans are stationary: C = P exactly, as the reference has it.
TEST(ReferenceVsCore, AStationarySpanBesideAHeavyWeightIsItsPointExactly) {
  const std::vector<double> knots{-7.475192324106024, -7.475192324106024, -7.475192324106024, -7.475185011556806,
                                  -7.475185011556806, -7.326102648328155, -7.326102648328155, -7.325867750421039,
                                  -7.325858771848297, -7.316330169527478, -7.316330169527478, -7.316330169527478};
  const nurbs::Vec3<double> p0{-24.007063057585412, 13.070738055056756, 0};
  const nurbs::Vec3<double> p1{-33.11518226196065, 36.89512903306561, 0};
  const nurbs::Vec3<double> still{-46.9390939265119, 54.23867416930512, 0};
  const std::vector<nurbs::Vec3<double>> points{p0, p1, still, still, still, still, still, still, still};
  const std::vector<double> weights{60.262720076042825, 0.0013132553272900188, 0.03539354085305747,
                                    1.3396768477636791, 966201247.8222407,     0.034976044021168454,
                                    275.4840538143043,  98.08078181550123,     0.0202801041744767};
  const nurbs::NurbsCurve<double> curve(2, knots, points, weights);
  const auto ref = test_support::reference_of(curve);
  const nurbs::SpanPolynomials<double> polynomials(curve);
  // The stationary spans run from the double knot at u = -7.475185011556806 to the end; the
  // first probe sits near its small-weight end.
  std::vector<double> u{-7.4751850111034512, std::nextafter(knots[3], 0.0), knots[5], knots[7], knots[8]};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> dist_u(knots[3], knots[9]);
  for (int i = 0; i < 100; ++i) u.push_back(dist_u(rng));
  for (double x : u) {
    const auto q = polynomials.derivatives(x, nurbs::find_span(curve.knots(), curve.degree(), x));
    EXPECT_LE(dist(ref.derivatives(Real(x)).c, q[0].x, q[0].y, q[0].z),
              kPolynomialPositionEps * DBL_EPSILON * size_of(curve))
        << "u = " << x;
    EXPECT_EQ(q[0].x, still.x) << "u = " << x;
    EXPECT_EQ(q[1].x, 0.0) << "u = " << x;
  }
}

TEST(ReferenceVsCore, ReferenceCatchesAPlantedCoreBug) {
  // The cross-check is only worth something if a small slip in the data path shows: move
  // one control point by 1 nm and the comparison must exceed its bound.
  const auto good = test_support::bundled("paper-table1").curve;
  auto pts = good.control_points();
  pts[3].x += 1e-6;
  const nurbs::NurbsCurve<double> bad(good.degree(), good.knots(), pts, good.weights());
  const auto ref = test_support::reference_of(good);
  double worst = 0;
  for (double u : probes(good)) {
    const auto p = nurbs::point(bad, u);
    worst = std::max(worst, dist(ref.point(Real(u)), p.x, p.y, p.z));
  }
  EXPECT_GT(worst, kDoublePositionEps * DBL_EPSILON * size_of(good) * 100);
}

}  // namespace
