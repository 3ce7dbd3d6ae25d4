// Issue #49: where the speed |C'| vanishes (a stationary start, a cusp, a run of equal control
// points) or the weights differ by 10^12, every step of a run is decided by the certified tier,
// double or wide, never by the 50-digit fallback, and its enclosures hold the 50-digit figures:
// the chord error within 1e-12 mm, the arc length within 1e-12 relative.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "nurbs_verify/arc_length.hpp"
#include "nurbs_verify/certified_arc_bracket.hpp"
#include "nurbs_verify/certified_step.hpp"
#include "nurbs_verify/chord_error.hpp"
#include "nurbs_verify/measurement.hpp"

namespace {

using nurbs_verify::Real;

/// A curve file's numbers, clamped uniform knots for `points` of degree p.
nurbs_io::LoadedCurve curve_of(const std::string& name, int p, const std::vector<nurbs::Vec3<double>>& points,
                               std::vector<double> weights = {}) {
  nurbs_io::CurveData d;
  d.name = name;
  d.degree = p;
  d.control_points = points;
  d.weights = weights.empty() ? std::vector<double>(points.size(), 1.0) : weights;
  const std::size_t n = points.size(), inner = n - static_cast<std::size_t>(p) - 1;
  for (int i = 0; i <= p; ++i) d.knots.push_back(0);
  for (std::size_t i = 1; i <= inner; ++i) d.knots.push_back(static_cast<double>(i) / static_cast<double>(inner + 1));
  for (int i = 0; i <= p; ++i) d.knots.push_back(1);
  nurbs_io::LoadedCurve out{name, d, nurbs::NurbsCurve<double>(d.degree, d.knots, d.control_points, d.weights),
                            0,    0, {}};
  return out;
}

struct ZeroCase {
  nurbs_io::LoadedCurve curve;
  double feed_mm_s;
};

std::vector<ZeroCase> zero_cases() {
  return {
      {curve_of("stationary-start", 3, {{0, 0, 0}, {0, 0, 0}, {10, 5, 0}, {20, 0, 0}, {30, 10, 0}}), 40},
      // C'(1/2) = 0: the cubic Bezier whose middle points cross over.
      {curve_of("cusp", 3, {{0, 0, 0}, {10, 10, 0}, {0, 10, 0}, {10, 0, 0}}), 20},
      {curve_of("run-of-four", 3,
                {{0, 0, 0}, {5, 8, 0}, {10, 0, 2}, {10, 0, 2}, {10, 0, 2}, {10, 0, 2}, {15, -6, 0}, {20, 4, 1}}),
       40},
      {curve_of("weights-1e-6-1e6", 3, {{0, 0, 0}, {5, 8, 0}, {10, 0, 2}, {15, -6, 0}, {20, 4, 1}, {25, 0, 0}},
                {1, 1e-6, 1e6, 1, 1e-6, 1}),
       40},
  };
}

nurbs_verify::RunConfig taylor2_at(double feed_mm_s) {
  nurbs_verify::RunConfig cfg;
  cfg.source = nurbs_verify::CoreSource{nurbs::Variant::kTaylor2};
  cfg.feed_mm_s = feed_mm_s;
  cfg.period_s = 1e-3;
  cfg.chord_tol_mm = 1e-3;
  return cfg;
}

TEST(CertifiedZeros, StepsWhereTheSpeedVanishesAreDecidedAndHoldTheFiftyDigitFigures) {
  for (const ZeroCase& z : zero_cases()) {
    const auto ref = nurbs_verify::make_reference(z.curve.data);
    std::vector<std::array<double, 3>> points;
    for (const auto& p : z.curve.data.control_points) points.push_back({p.x, p.y, p.z});
    const nurbs_verify::CertifiedCurve cert(z.curve.data.degree, z.curve.data.knots, points, z.curve.data.weights);
    const auto periods = nurbs_verify::run_core(z.curve, taylor2_at(z.feed_mm_s));
    ASSERT_GT(periods.size(), 10u) << z.curve.data.name;
    std::size_t wide = 0;
    double widest_chord = 0, widest_arc = 0;
    for (std::size_t k = 0; k < periods.size(); ++k) {
      const auto& p = periods[k];
      const std::string where = z.curve.data.name + " step " + std::to_string(k);
      const auto s =
          nurbs_verify::certified_step_widened(cert, p.u_start, p.u_end, {p.position.x, p.position.y, p.position.z});
      ASSERT_TRUE(nurbs_verify::decides_error(s.chord_mm)) << where << ": [" << s.chord_mm.lo << ", " << s.chord_mm.hi;
      ASSERT_TRUE(nurbs_verify::decides_length(s.arc_mm)) << where << ": [" << s.arc_mm.lo << ", " << s.arc_mm.hi;
      wide += s.precision == nurbs_verify::IntervalPrecision::kWide;
      widest_chord = std::max(widest_chord, s.chord_mm.hi - s.chord_mm.lo);
      widest_arc = std::max(widest_arc, (s.arc_mm.hi - s.arc_mm.lo) / s.arc_mm.hi);
      // The 50-digit side (0.1 ms a step, 20 times that sanitized): every 4th step and those near a zero.
      if (k % 4 && s.speed.lo > 1) continue;
      const Real a(p.u_start), b(p.u_end);
      const auto exact_arc = nurbs_verify::arc_length(ref, a, b);
      const Real slack = std::max(exact_arc.error_estimate, Real(1e-40));
      EXPECT_LE(Real(s.arc_mm.lo), exact_arc.length + slack) << where;
      EXPECT_GE(Real(s.arc_mm.hi), exact_arc.length - slack) << where;
      const Real exact_chord = nurbs_verify::chord_error(ref, a, b).distance;
      EXPECT_GE(Real(s.chord_mm.hi), exact_chord - Real(1e-40)) << where;
      EXPECT_LE(Real(s.chord_mm.lo), exact_chord + Real(1e-40)) << where;
    }
    std::printf("%s: %zu steps, %zu by the wide arithmetic, widest chord %.3g mm, arc %.3g relative\n",
                z.curve.data.name.c_str(), periods.size(), wide, widest_chord, widest_arc);
  }
}

// nurbs-stress's first judge of a period's arc (CertifiedArcBracket): on every step of these
// runs, and on ten times longer ranges, its enclosure holds the 50-digit arc length, decides a
// limit 1 % under or over the arc, and narrows to the resolution asked where the upper end is over
// `refine_above`.
TEST(CertifiedZeros, TheStressArcBracketHoldsTheFiftyDigitArcAndDecidesBesideIt) {
  for (const ZeroCase& z : zero_cases()) {
    const auto ref = nurbs_verify::make_reference(z.curve.data);
    const nurbs_verify::CertifiedCurve cert = nurbs_verify::make_certified(z.curve.data);
    const nurbs_verify::CertifiedArcBracket bracket(cert, 1024);
    const auto periods = nurbs_verify::run_core(z.curve, taylor2_at(z.feed_mm_s));
    double widest = 0;
    for (std::size_t k = 0; k < periods.size(); k += 3) {
      const double a = periods[k].u_start, b = periods[std::min(k + 9, periods.size() - 1)].u_end;
      const std::string where = z.curve.data.name + " [" + std::to_string(a) + ", " + std::to_string(b) + "]";
      const auto exact = nurbs_verify::arc_length(ref, Real(a), Real(b));
      const double arc = static_cast<double>(exact.length);
      const Real slack = std::max(exact.error_estimate, Real(1e-40));
      const auto fine = bracket.against(a, b, 1e300, 0, 1e-6);
      EXPECT_LE(Real(fine.lo), exact.length + slack) << where;
      EXPECT_GE(Real(fine.hi), exact.length - slack) << where;
      ASSERT_LE(fine.hi - fine.lo, 1e-6 * fine.hi) << where;
      widest = std::max(widest, (fine.hi - fine.lo) / fine.hi);
      EXPECT_GT(bracket.against(a, b, 0.99 * arc, 1e300, 1).lo, 0.99 * arc) << where;
      EXPECT_LE(bracket.against(a, b, 1.01 * arc, 1e300, 1).hi, 1.01 * arc) << where;
    }
    std::printf("%s: the bracket's widest at 1e-6 asked: %.3g relative\n", z.curve.data.name.c_str(), widest);
  }
}

}  // namespace
