// The reference against closed-form truth: circle steps, corner and S-shaped chords,
// and the Taylor order of the core's updates measured with the reference's arc length.
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/math/constants/constants.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>

#include "nurbs/evaluate.hpp"
#include "nurbs/parameter_update.hpp"
#include "nurbs_io/toolpath.hpp"
#include "nurbs_verify/arc_length.hpp"
#include "nurbs_verify/chord_error.hpp"
#include "nurbs_verify/run_output.hpp"
#include "test_support.hpp"

namespace {

using nurbs_verify::Real;

nurbs_verify::ReferenceCurve planar(int degree, const std::vector<double>& knots,
                                    const std::vector<std::array<double, 3>>& pts) {
  return nurbs_verify::ReferenceCurve(degree, knots, pts, std::vector<double>(pts.size(), 1.0));
}

TEST(ReferenceTruth, CircleStepsMatchTheClosedForm) {
  // Every step of a run on circle-r10: chord error R - sqrt(R^2 - (c/2)^2) and arc
  // 2 R asin(c / 2R), c the chord, both within 1e-12 mm.
  const auto loaded = test_support::bundled("circle-r10");
  const auto ref = nurbs_verify::make_reference(loaded.data);
  const Real R(10);
  for (auto variant : nurbs::kAllVariants) {
    for (double feed : {30.0, 200.0}) {
      nurbs_verify::RunConfig cfg;
      cfg.source = nurbs_verify::CoreSource{variant};
      cfg.feed_mm_s = feed;
      cfg.period_s = 1e-3;
      cfg.chord_tol_mm = 1e-3;
      const auto run = nurbs_verify::verify_run(loaded, ref, cfg, 2);
      double worst_chord = 0, worst_arc = 0;
      for (std::size_t k = 0; k < run.periods.size(); ++k) {
        const auto a = ref.point(Real(run.periods[k].u_start));
        const auto b = ref.point(Real(run.periods[k].u_end));
        const Real c = sqrt((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y) + (b.z - a.z) * (b.z - a.z));
        const double chord = (R - sqrt(R * R - c * c / 4)).convert_to<double>();
        const double arc = (2 * R * asin(c / (2 * R))).convert_to<double>();
        worst_chord = std::max(worst_chord, std::abs(run.measures[k].chord_mm - chord));
        worst_arc = std::max(worst_arc, std::abs(run.measures[k].arc_mm - arc));
      }
      EXPECT_LE(worst_chord, 1e-12) << nurbs::variant_name(variant) << " at " << feed;
      EXPECT_LE(worst_arc, 1e-12) << nurbs::variant_name(variant) << " at " << feed;
      EXPECT_NEAR(run.metrics.arc_length_mm, 20 * M_PI, 1e-12);
    }
  }
}

TEST(ReferenceTruth, ChordAcrossACornerKnotFindsTheVertex) {
  // Degree-1 polyline (0,0) (1,1) (2,0): the step [0.25, 0.75] has its chord at y = 0.5
  // and the corner (1, 1) at the knot u = 0.5 -> distance exactly 0.5.
  const auto ref = planar(1, {0, 0, 0.5, 1, 1}, {{{0, 0, 0}}, {{1, 1, 0}}, {{2, 0, 0}}});
  const auto e = nurbs_verify::chord_error(ref, Real("0.25"), Real("0.75"));
  EXPECT_LT(abs(e.distance - Real("0.5")), Real("1e-45"));
  EXPECT_EQ(e.at_u, Real("0.5"));
  // Asymmetric step [0.1, 0.7]: chord (0.2,0.2)-(1.4,0.6); distance of (1,1) to its line.
  const auto e2 = nurbs_verify::chord_error(ref, Real("0.1"), Real("0.7"));
  const Real dx("1.2"), dy("0.4");
  const Real expected = abs(dx * (Real(1) - Real("0.2")) - dy * (Real(1) - Real("0.2"))) / sqrt(dx * dx + dy * dy);
  EXPECT_LT(abs(e2.distance - expected), Real("1e-45"));
}

TEST(ReferenceTruth, ChordOfAnSCurveTakesTheLargerOfTwoMaxima) {
  // Cubic Bezier (0,0) (1,1) (2,-2) (3,0): x = 3u, y = 3u(1-u)(1-3u). The chord is the
  // x axis; the two local maxima of |y| are at the roots of 9u^2 - 8u + 1 = 0.
  const auto ref = planar(3, {0, 0, 0, 0, 1, 1, 1, 1}, {{{0, 0, 0}}, {{1, 1, 0}}, {{2, -2, 0}}, {{3, 0, 0}}});
  const Real u2 = (8 + sqrt(Real(28))) / 18;
  const Real expected = abs(3 * u2 * (1 - u2) * (1 - 3 * u2));
  const auto e = nurbs_verify::chord_error(ref, Real(0), Real(1));
  EXPECT_LT(abs(e.distance - expected), Real("1e-40")) << e.distance;
  EXPECT_LT(abs(e.at_u - u2), Real("1e-20"));
}

TEST(ReferenceTruth, ArcLengthOfAParabola) {
  // y = x^2 on [0, 1] as a quadratic Bezier (0,0) (0.5,0) (1,1):
  // L = sqrt(5)/2 + asinh(2)/4.
  const auto ref = planar(2, {0, 0, 0, 1, 1, 1}, {{{0, 0, 0}}, {{0.5, 0, 0}}, {{1, 1, 0}}});
  const Real exact = sqrt(Real(5)) / 2 + asinh(Real(2)) / 4;
  const auto L = nurbs_verify::arc_length(ref, Real(0), Real(1));
  EXPECT_LT(abs(L.length - exact), Real("1e-40"));
  EXPECT_LT(L.error_estimate, Real("1e-38"));
}

// A degree-1 curve is a polyline: its length is the sum of its chords, exactly, weights or not
// (a rational degree-1 span runs its segment monotonically), and a polyline of 10^4 points is
// measured in two evaluations a span (it took the 64-piece quadrature of every span).
TEST(ReferenceTruth, APolylinesLengthIsItsChordsExactly) {
  const std::size_t n = 10000;
  std::vector<std::array<double, 3>> pts;
  std::vector<double> knots{0, 0}, weights;
  for (std::size_t i = 0; i < n; ++i) {
    pts.push_back({std::cos(0.001 * static_cast<double>(i)) * static_cast<double>(i % 7), 0.3 * static_cast<double>(i),
                   i % 3 == 0 ? 1.0 : 0.0});
    weights.push_back(i % 2 ? 2.0 : 1.0);
    if (i + 2 < n + 1 && i > 0) knots.push_back(static_cast<double>(i));
  }
  knots.push_back(static_cast<double>(n - 1));
  knots.push_back(static_cast<double>(n - 1));
  const nurbs_verify::ReferenceCurve ref(1, knots, pts, weights);
  Real chords = 0;
  for (std::size_t i = 1; i < n; ++i) {
    const Real dx = Real(pts[i][0]) - Real(pts[i - 1][0]), dy = Real(pts[i][1]) - Real(pts[i - 1][1]),
               dz = Real(pts[i][2]) - Real(pts[i - 1][2]);
    chords += sqrt(dx * dx + dy * dy + dz * dz);
  }
  const auto whole = nurbs_verify::curve_length(ref);
  EXPECT_LT(abs(whole.length - chords), chords * Real("1e-45"));
  EXPECT_EQ(whole.error_estimate, 0);
  // Within one span of weights 1 and 2 the arc is still the chord between the two points.
  const auto part = nurbs_verify::arc_length(ref, Real("0.25"), Real("0.75"));
  const auto p = ref.point(Real("0.25")), q = ref.point(Real("0.75"));
  const Real d = sqrt((q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y) + (q.z - p.z) * (q.z - p.z));
  EXPECT_LT(abs(part.length - d), Real("1e-45"));
}

// Control points that all coincide (weights 1, 2, 1, 1): |C'| is rounding noise, and the
// length is zero at once, in the 64 pieces a span without a single refinement (it took over
// five minutes refining noise to every piece's budget).
TEST(ReferenceTruth, ACurveOfCoincidentPointsHasNoLengthAtOnce) {
  const nurbs_verify::ReferenceCurve point(3, {0, 0, 0, 0, 1, 1, 1, 1},
                                           std::vector<std::array<double, 3>>(4, {5, 5, 0}), {1, 2, 1, 1});
  const auto whole = nurbs_verify::curve_length(point);
  EXPECT_LT(whole.length, Real("1e-40"));
  EXPECT_EQ(whole.pieces, nurbs_verify::kLengthPiecesPerSpan);
}

/// Median over sample points of the ratio of per-step parameter errors at T and T/2.
double order_ratio(bool second_order) {
  const auto loaded = test_support::bundled("paper-table1");
  const auto ref = nurbs_verify::make_reference(loaded.data);
  const double V = 100, T = 1e-3;
  std::vector<double> ratios;
  for (int i = 1; i < 40; ++i) {
    const double u = i / 40.0 + 0.003;  // off the knots
    const auto d = nurbs::derivatives<2>(loaded.curve, u);
    auto error = [&](double period) {
      const double du = second_order ? nurbs::taylor2_increment(d, V, period) : nurbs::taylor1_increment(d, V, period);
      const Real exact = nurbs_verify::parameter_at_arc_length(ref, Real(u), Real(V * period));
      return abs(Real(u) + Real(du) - exact).convert_to<double>();
    };
    ratios.push_back(error(T) / error(T / 2));
  }
  std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
  return ratios[ratios.size() / 2];
}

TEST(ReferenceTruth, ArcLengthDoesNotDependOnTheScaleOfTheKnots) {
  // The paper's curve, and the same curve with its knots scaled by 2^-70 (exact in binary):
  // the same arc over the same stretch, to the reference's tolerance, in as many pieces.
  const std::vector<std::array<double, 3>> pts{{10, 0, 0}, {20, 22, 0}, {12, 8, 0}, {10, 20, 0},
                                               {8, 8, 0},  {0, 22, 0},  {10, 0, 0}};
  const std::vector<double> knots{0, 0, 0, 0, 0.25, 0.5, 0.75, 1, 1, 1, 1};
  std::vector<double> tiny = knots;
  for (auto& k : tiny) k = std::ldexp(k, -70);
  const auto whole = planar(3, knots, pts), scaled = planar(3, tiny, pts);
  const Real a("0.1"), b("0.301"), f = ldexp(Real(1), -70);
  const auto plain = nurbs_verify::arc_length(whole, a, b), small = nurbs_verify::arc_length(scaled, a * f, b * f);
  EXPECT_LT(abs(plain.length - small.length), plain.length * Real("1e-40"));
  EXPECT_LT(small.error_estimate, small.length * Real("1e-40"));  // was 1e-24 of it, over 8,193 pieces
  EXPECT_EQ(small.pieces, plain.pieces);
}

// Issue #37: a helix is no NURBS, so the reference evaluates it in closed form over its fit's
// parameter. Three clockwise turns of radius 10 in G18 (the Z-X plane) rising 3 mm along Y: every
// point 10 from the axis and at the fit's angle, Y linear in the angle swept, the derivatives the
// points' differences, the length sqrt((60 pi)^2 + 3^2), the ends the program's, all to 1e-30 or
// better; a variant's positions (on the fit) lie within the fit's stated bound of it.
TEST(ReferenceTruth, AHelixIsItsClosedFormAtItsFitsAngle) {
  const auto program = nurbs_io::parse_gcode("G21 G18 G90 F6000\nG0 X10 Y0 Z0\nG2 X10 Z0 I-10 K0 Y3 P3\n", "h.ngc");
  ASSERT_EQ(program.segments.size(), 1u);
  const auto& seg = program.segments[0];
  ASSERT_EQ(seg.move, nurbs_io::MoveKind::kHelix);
  const auto helix = nurbs_verify::make_reference(seg), fit = nurbs_verify::make_reference(seg.data);
  ASSERT_TRUE(helix.is_closed_helix());
  ASSERT_FALSE(fit.is_closed_helix());
  const Real tiny("1e-30");
  const Real pi = boost::math::constants::pi<Real>();
  // G18's plane angle runs from Z to X, atan2(x, z); G2 turns it down, from the start (10, 0, 0).
  Real swept = 0, last_angle = atan2(Real(10), Real(0));
  const int n = 3000;
  for (int i = 0; i <= n; ++i) {
    const Real u = (Real(i) + Real("0.5") * (i > 0 && i < n)) / n;  // off the knots, where C' jumps, but the ends
    const auto p = helix.point(u), q = fit.point(u);
    EXPECT_LT(abs(sqrt(p.x * p.x + p.z * p.z) - 10), tiny) << i;
    EXPECT_LT(abs(atan2(p.x, p.z) - atan2(q.x, q.z)), tiny) << i;
    Real step = atan2(p.x, p.z) - last_angle;
    if (step > pi) step -= 2 * pi;
    if (step < -pi) step += 2 * pi;
    swept += step;
    last_angle = atan2(p.x, p.z);
    EXPECT_LT(abs(p.y + 3 * swept / (6 * pi)), tiny) << i;
    if (i == 0 || i == n) continue;
    const Real h("1e-16"), h2("1e-12");
    const auto d = helix.derivatives(u);
    const auto a = helix.point(u - h), b = helix.point(u + h), a2 = helix.point(u - h2), b2 = helix.point(u + h2);
    EXPECT_LT(abs((b.y - a.y) / (2 * h) - d.d1.y) + abs((b.x - a.x) / (2 * h) - d.d1.x), Real("1e-20")) << i;
    EXPECT_LT(abs((b2.z - 2 * p.z + a2.z) / (h2 * h2) - d.d2.z) + abs((b2.x - 2 * p.x + a2.x) / (h2 * h2) - d.d2.x),
              Real("1e-18"))
        << i;
  }
  EXPECT_LT(abs(swept + 6 * pi), tiny);
  const Real length = nurbs_verify::curve_length(helix).length;
  EXPECT_LT(abs(length - sqrt(3600 * pi * pi + 9)), Real("1e-45"));
  const auto start = helix.point(helix.u_begin()), end = helix.point(helix.u_end());
  EXPECT_LT(abs(start.x - 10) + abs(start.y) + abs(start.z), tiny);
  EXPECT_LT(abs(end.x - 10) + abs(end.y - 3) + abs(end.z), tiny);
  nurbs_verify::RunConfig cfg;
  cfg.source = nurbs_verify::CoreSource{nurbs::Variant::kTaylor2};
  cfg.feed_mm_s = 100;
  cfg.period_s = 1e-3;
  const auto run = nurbs_verify::verify_run(seg, helix, cfg, 2);
  EXPECT_GT(run.metrics.eval_error_max_mm, 1e-9);  // the fit's distance, which the fit's own reference hides
  EXPECT_LE(run.metrics.eval_error_max_mm, seg.fit_distance_mm + 1e-12);
  EXPECT_EQ(run.fit_distance_mm, seg.fit_distance_mm);
  EXPECT_EQ(run.metrics.steps_by_fallback, 0u);  // the certified tier measures a helix (certified_helix.hpp)
  EXPECT_LT(run.metrics.end_error_mm, 1e-12);
  EXPECT_NEAR(run.metrics.arc_length_mm, std::sqrt(3600 * M_PI * M_PI + 9), 1e-9);
}

// An end 1 um off the start's radius: the helix spirals to it (as LinuxCNC's arcs do), and its
// closed-form length holds both the quadrature of its speed over the angle and that of |C'| over
// the fit's parameter within one piece, to 1e-40 mm.
TEST(ReferenceTruth, AHelixWhoseEndRadiusDiffersSpiralsToItsEnd) {
  const auto program =
      nurbs_io::parse_gcode("G21 G17 G90 F6000\nG0 X10 Y0 Z0\nG3 X10.001 Y0 I-10 J0 Z-2 P2\n", "s.ngc");
  ASSERT_EQ(program.segments.size(), 1u);
  const auto helix = nurbs_verify::make_reference(program.segments[0]);
  const auto end = helix.point(helix.u_end());
  EXPECT_LT(abs(end.x - Real(10.001)) + abs(end.y) + abs(end.z + 2), Real("1e-45"));  // the program's double
  using Rule = boost::math::quadrature::gauss_kronrod<Real, 31>;
  const Real pi = boost::math::constants::pi<Real>(), sweep = 4 * pi;
  const Real dr = Real(10.001) - 10, slope2 = (dr / sweep) * (dr / sweep) + (2 / sweep) * (2 / sweep);
  const auto speed_in_angle = [&](const Real& t) {
    const Real r = 10 + dr * t / sweep;
    return sqrt(r * r + slope2);
  };
  const Real by_angle = Rule::integrate(speed_in_angle, Real(0), sweep, 8, Real("1e-46"));
  EXPECT_LT(abs(nurbs_verify::curve_length(helix).length - by_angle), Real("1e-40"));
  const auto& bp = helix.breakpoints();
  ASSERT_GT(bp.size(), 12u);
  const auto speed_in_u = [&](const Real& u) {
    const auto d = helix.derivatives(u).d1;
    return sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
  };
  const Real a = bp[10] + (bp[11] - bp[10]) / 7, b = bp[11] - (bp[11] - bp[10]) / 5;
  const Real by_u = Rule::integrate(speed_in_u, a, b, 8, Real("1e-44"));
  EXPECT_LT(abs(nurbs_verify::arc_length(helix, a, b).length - by_u), Real("1e-40"));
}

TEST(TaylorOrder, HalvingThePeriodCutsTaylor1ErrorFourfold) {
  const double r = order_ratio(false);
  std::printf("taylor1 per-step parameter error ratio e(T)/e(T/2): %.3f\n", r);
  EXPECT_NEAR(r, 4.0, 0.4);
}

TEST(TaylorOrder, HalvingThePeriodCutsTaylor2ErrorEightfold) {
  const double r = order_ratio(true);
  std::printf("taylor2 per-step parameter error ratio e(T)/e(T/2): %.3f\n", r);
  EXPECT_NEAR(r, 8.0, 0.8);
}

TEST(Measurement, RunsMeasuredInChunksWithoutRecordsGiveTheSameResultsBitForBit) {
  // Chunks of 7 periods (every boundary case of the fold: a chunk ending mid-acceleration,
  // the partial last period alone in its chunk) against the whole run kept in memory.
  const auto loaded = test_support::bundled("paper-table1");
  const auto ref = nurbs_verify::make_reference(loaded.data);
  for (auto variant : {nurbs::Variant::kTaylor2, nurbs::Variant::kChordExact, nurbs::Variant::kLookahead}) {
    nurbs_verify::RunConfig cfg;
    cfg.source = nurbs_verify::CoreSource{variant};
    cfg.feed_mm_s = 100;
    cfg.period_s = 1e-3;
    cfg.chord_tol_mm = 1e-3;
    cfg.max_accel_mm_s2 = 2000;
    cfg.max_jerk_mm_s3 = 1e5;
    const auto kept = nurbs_verify::verify_run(loaded, ref, cfg, 2);
    cfg.keep_records = false;
    cfg.record_chunk = 7;
    const auto folded = nurbs_verify::verify_run(loaded, ref, cfg, 2);
    EXPECT_TRUE(folded.periods.empty());
    EXPECT_NE(kept.periods.size() % 7, 0u) << "a partial last chunk";
    cfg.keep_records = true;
    EXPECT_EQ(nurbs_verify::run_to_json(folded).dump(), nurbs_verify::run_to_json(kept).dump())
        << nurbs::variant_name(variant);
    EXPECT_GT(kept.metrics.steps, 100u);
  }
}

TEST(Measurement, StraightLineIsExact) {
  const auto loaded = test_support::bundled("line-3d");
  const auto ref = nurbs_verify::make_reference(loaded.data);
  nurbs_verify::RunConfig cfg;
  cfg.source = nurbs_verify::CoreSource{nurbs::Variant::kTaylor2};
  cfg.feed_mm_s = 100;
  cfg.period_s = 1e-3;
  const auto run = nurbs_verify::verify_run(loaded, ref, cfg, 2);
  EXPECT_EQ(run.metrics.steps, 1300u);
  EXPECT_LT(run.metrics.chord_error_max_mm, 1e-13);
  EXPECT_LT(run.metrics.feed_fluctuation_max, 1e-12);
  EXPECT_EQ(run.metrics.end_error_mm, 0.0);
  EXPECT_NEAR(run.metrics.arc_length_mm, 130.0, 1e-12);
  EXPECT_FALSE(run.metrics.steps_over_tol.has_value());
}

TEST(Measurement, FloatRunIsMeasuredAgainstTheDoubleData) {
  // The float core rounds the curve data and u; its evaluation error is a few float ulps
  // of the coordinates (~100 mm: ulp 7.6e-6 mm), far above double's.
  const auto loaded = test_support::bundled("paper-table1");
  const auto ref = nurbs_verify::make_reference(loaded.data);
  nurbs_verify::RunConfig cfg;
  cfg.source = nurbs_verify::CoreSource{nurbs::Variant::kChordLimited, nurbs_verify::CoreScalar::kFloat};
  cfg.feed_mm_s = 100;
  cfg.period_s = 1e-3;
  cfg.chord_tol_mm = 1e-3;
  const auto f = nurbs_verify::verify_run(loaded, ref, cfg, 2);
  cfg.source = nurbs_verify::CoreSource{nurbs::Variant::kChordLimited, nurbs_verify::CoreScalar::kDouble};
  const auto d = nurbs_verify::verify_run(loaded, ref, cfg, 2);
  EXPECT_LT(d.metrics.eval_error_max_mm, 1e-13);
  EXPECT_GT(f.metrics.eval_error_max_mm, 1e-8);
  EXPECT_LT(f.metrics.eval_error_max_mm, 1e-5);
  EXPECT_NEAR(static_cast<double>(f.metrics.steps), static_cast<double>(d.metrics.steps), 2.0);
}

}  // namespace
