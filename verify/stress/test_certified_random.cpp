// The certified tier against the 50-digit one on the stress suite's seeded random curves
// (issue #36: at least 10^4 steps) and 2,000 feet. About 50 s in a release build, most of it
// the 50-digit side: labelled heavy, it runs in the release suite, not under the sanitizers or
// qemu.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "nurbs/variants.hpp"
#include "nurbs_verify/arc_length.hpp"
#include "nurbs_verify/certified_arc_length.hpp"
#include "nurbs_verify/certified_chord.hpp"
#include "nurbs_verify/certified_foot.hpp"
#include "nurbs_verify/certified_step.hpp"
#include "nurbs_verify/chord_error.hpp"
#include "nurbs_verify/foot_point.hpp"
#include "nurbs_verify/measurement.hpp"
#include "nurbs_verify/reference_curve.hpp"
#include "stress.hpp"

namespace {

std::vector<std::array<double, 3>> points_of(const nurbs_stress::StressCase& c) {
  std::vector<std::array<double, 3>> points;
  for (const auto& p : c.curve.control_points) points.push_back({p.x, p.y, p.z});
  return points;
}

using nurbs_verify::Real;

/// The 50-digit distance from C(u) to the chord [C(a), C(b)]: a point's, no search.
Real chord_distance_at(const nurbs_verify::ReferenceCurve& ref, const Real& a, const Real& b, const Real& u) {
  const auto A = ref.point(a), B = ref.point(b), P = ref.point(u);
  const Real ex = B.x - A.x, ey = B.y - A.y, ez = B.z - A.z, vx = P.x - A.x, vy = P.y - A.y, vz = P.z - A.z;
  const Real e2 = ex * ex + ey * ey + ez * ez;
  Real t = e2 > 0 ? (vx * ex + vy * ey + vz * ez) / e2 : Real(0);
  t = std::min(Real(1), std::max(Real(0), t));
  const Real dx = vx - t * ex, dy = vy - t * ey, dz = vz - t * ez;
  return sqrt(dx * dx + dy * dy + dz * dz);
}

/// One seeded case as both tiers see it.
struct SeededCase {
  const nurbs_stress::StressCase& c;
  const nurbs_verify::ReferenceCurve& reference;
  const nurbs_verify::CertifiedCurve& certified;
  std::uint64_t curve = 0;  ///< which of the seeded curves, in order
  std::size_t period = 0;   ///< the period's index in its run
  std::string where;        ///< the case and period, for a failure's message
};

/// fn(case, period) for every `stride`-th taylor2 period of the seeded cases (classic and curl
/// companions alternating, at their own feeds), `per_curve` a curve, `total` in all.
template <class Fn>
void for_seeded_periods(std::size_t total, std::size_t per_curve, std::size_t stride, Fn&& fn) {
  std::size_t done = 0;
  for (std::uint64_t i = 0; done < total; ++i) {
    const auto c = i % 2 ? nurbs_stress::make_curl_case(1, i / 2) : nurbs_stress::make_case(1, i / 2);
    const nurbs::NurbsCurve<double> curve(c.curve.degree, c.curve.knots, c.curve.control_points, c.curve.weights);
    const nurbs::InterpolationSettings<double> settings{c.feed_mm_s, c.period_s, c.chord_tol_mm};
    const auto points = points_of(c);
    const nurbs_verify::ReferenceCurve reference(c.curve.degree, c.curve.knots, points, c.curve.weights);
    const nurbs_verify::CertifiedCurve cert(c.curve.degree, c.curve.knots, points, c.curve.weights);
    auto run = nurbs::make_interpolator(nurbs::Variant::kTaylor2, curve, settings);
    for (std::size_t k = 0, taken = 0; !run->finished() && taken < per_curve && done < total; ++k) {
      const auto p = run->step();
      if (k % stride) continue;
      ++taken, ++done;
      fn(SeededCase{c, reference, cert, i, k,
                    c.degeneracies + " case " + std::to_string(c.index) + (i % 2 ? " (curl)" : "") + " period " +
                        std::to_string(k)},
         p);
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
}

}  // namespace

// Issue #36: the certified tier's enclosures hold the 50-digit figures on 10^4 steps of seeded
// random curves the bundled ones do not resemble (repeated points, cusps, weights 1e-3..1e3,
// knots of multiplicity p, sizes from micrometres to metres, and the curl companions): every
// 16th period of taylor2 at the case's own feed, 25 a curve. Where the certified lower bound
// is above the 50-digit chord error, the 50-digit bracketing missed a maximum: the point the
// certified tier found must then be that far from the chord in 50 digits too.
TEST(CertifiedTier, SeededRandomCurvesStepsHoldTheFiftyDigitFigures) {
  std::size_t steps = 0, wide_chords = 0, wide_arcs = 0, missed = 0, widened = 0, widened_decided = 0;
  for_seeded_periods(10000, 25, 16, [&](const SeededCase& s, const nurbs::Period<double>& p) {
    ++steps;
    const auto& reference = s.reference;
    const auto& where = s.where;
    const Real a(p.u_start), b(p.u_end);
    const auto arc = nurbs_verify::certified_arc_length(s.certified, p.u_start, p.u_end);
    const auto chord = nurbs_verify::certified_chord_error(s.certified, p.u_start, p.u_end);
    const auto exact_arc = nurbs_verify::arc_length(reference, a, b);
    // The 50-digit length is good to its error estimate, or to its own tolerances (a stationary
    // run's length is 50-digit rounding noise, 1e-47 mm, where the certified one is exactly 0).
    const Real slack = std::max(exact_arc.error_estimate, nurbs_verify::kArcLengthAbsoluteToleranceMm +
                                                              nurbs_verify::kArcLengthTolerance * exact_arc.length);
    ASSERT_LE(Real(arc.lo), exact_arc.length + slack) << where;
    ASSERT_GE(Real(arc.hi), exact_arc.length - slack) << where;
    wide_arcs += !nurbs_verify::decides_length({arc.lo, arc.hi});
    const Real exact_chord = nurbs_verify::chord_error(reference, a, b).distance;
    ASSERT_GE(Real(chord.hi), exact_chord - nurbs_verify::kArcLengthAbsoluteToleranceMm) << where;  // its noise
    if (Real(chord.lo) > exact_chord) {
      ++missed;
      ASSERT_GE(chord_distance_at(reference, a, b, Real(chord.at_u)), Real(chord.lo)) << where;
    }
    wide_chords += !nurbs_verify::decides_error({chord.lo, chord.hi});
    if (nurbs_verify::decides_error({chord.lo, chord.hi}) && nurbs_verify::decides_length({arc.lo, arc.hi})) return;
    // Undecided in doubles: their deeper measure's and the wide arithmetic's enclosures must hold
    // the same figures.
    using nurbs_verify::IntervalPrecision;
    const auto deep_arc = nurbs_verify::deepened_arc_length(s.certified, p.u_start, p.u_end, arc);
    ASSERT_LE(Real(deep_arc.lo), exact_arc.length + slack) << where << " (deep)";
    ASSERT_GE(Real(deep_arc.hi), exact_arc.length - slack) << where << " (deep)";
    const auto wide_arc = nurbs_verify::certified_arc_length(
        s.certified, p.u_start, p.u_end, nurbs_verify::kWideArcPiecesPerSpan, IntervalPrecision::kWide);
    const auto wide_chord =
        nurbs_verify::certified_chord_error(s.certified, p.u_start, p.u_end, IntervalPrecision::kWide);
    ++widened;
    ASSERT_LE(Real(wide_arc.lo), exact_arc.length + slack) << where << " (wide)";
    ASSERT_GE(Real(wide_arc.hi), exact_arc.length - slack) << where << " (wide)";
    ASSERT_GE(Real(wide_chord.hi), exact_chord - nurbs_verify::kArcLengthAbsoluteToleranceMm) << where << " (wide)";
    if (Real(wide_chord.lo) > exact_chord) {
      ASSERT_GE(chord_distance_at(reference, a, b, Real(wide_chord.at_u)), Real(wide_chord.lo)) << where << " (wide)";
    }
    const auto both = [](const auto& x, const auto& y) { return nurbs_verify::meet({x.lo, x.hi}, {y.lo, y.hi}); };
    const auto chord_both = both(chord, wide_chord), arc_both = both(deep_arc, wide_arc);
    const bool decided = nurbs_verify::decides_error(chord_both) && nurbs_verify::decides_length(arc_both);
    widened_decided += decided;
    EXPECT_TRUE(decided) << where << ": left to mp50, chord [" << chord_both.lo << ", " << chord_both.hi << "] arc ["
                         << arc_both.lo << ", " << arc_both.hi << "]";
  });
  EXPECT_EQ(steps, 10000u);
  // None goes to mp50: every step doubles leave open is decided by the deeper doubles or the
  // wide arithmetic.
  EXPECT_EQ(widened - widened_decided, 0u);
  std::printf(
      "%zu steps: %zu chord and %zu arc enclosures too wide to decide in doubles, %zu maxima the 50-digit "
      "bracketing missed; of the %zu steps doubles left open, the wide arithmetic decided %zu (the rest: mp50's)\n",
      steps, wide_chords, wide_arcs, missed, widened, widened_decided);
}

// Where doubles' rounding leaves a step open, the wide (MPFR) arithmetic decides it, certified:
// the first such step of the seeded curves, measured as a run measures it (measure_step), comes
// from the wide tier, not the 50-digit fallback, and its enclosures hold the 50-digit figures.
TEST(CertifiedTier, TheWideArithmeticDecidesStepsDoublesLeaveOpen) {
  bool found = false;
  for_seeded_periods(10000, 25, 16, [&](const SeededCase& s, const nurbs::Period<double>& p) {
    if (found) return;
    const std::array<double, 3> end{p.position.x, p.position.y, p.position.z};
    const auto doubles = nurbs_verify::certified_step(s.certified, p.u_start, p.u_end, end);
    const auto decided = [](const nurbs_verify::CertifiedStep& c) {
      return nurbs_verify::decides_error(c.chord_mm, c.error_width_mm) &&
             nurbs_verify::decides_error(c.eval_error_mm, c.error_width_mm) && nurbs_verify::decides_length(c.arc_mm);
    };
    if (decided(doubles)) return;
    const auto widened = nurbs_verify::certified_step_widened(s.certified, p.u_start, p.u_end, end);
    if (widened.precision != nurbs_verify::IntervalPrecision::kWide || !decided(widened)) return;
    found = true;
    const auto m = nurbs_verify::measure_step(s.certified, s.reference, p, s.c.period_s);
    EXPECT_TRUE(m.by_wide) << s.where;
    EXPECT_FALSE(m.by_fallback) << s.where;
    const Real a(p.u_start), b(p.u_end);
    const auto exact_arc = nurbs_verify::arc_length(s.reference, a, b);
    const Real exact_chord = nurbs_verify::chord_error(s.reference, a, b).distance;
    const Real slack = std::max(exact_arc.error_estimate, nurbs_verify::kArcLengthAbsoluteToleranceMm +
                                                              nurbs_verify::kArcLengthTolerance * exact_arc.length);
    EXPECT_LE(Real(m.arc_lo_mm), exact_arc.length + slack) << s.where;
    EXPECT_GE(Real(m.arc_hi_mm), exact_arc.length - slack) << s.where;
    EXPECT_GE(Real(m.chord_mm), exact_chord - nurbs_verify::kArcLengthAbsoluteToleranceMm) << s.where;
    EXPECT_LE(m.chord_mm - m.chord_lo_mm, widened.error_width_mm) << s.where;
    std::printf("%s: doubles' chord [%.17g, %.17g], widened [%.17g, %.17g]\n", s.where.c_str(), doubles.chord_mm.lo,
                doubles.chord_mm.hi, widened.chord_mm.lo, widened.chord_mm.hi);
  });
  EXPECT_TRUE(found) << "no seeded step needed the wide arithmetic and was decided by it";
}

// The certified foot search against the 50-digit one on the same curves: positions off every
// 64th period's end (by up to a third of the step, in a direction that turns with k). The
// certified lower bound is never above the 50-digit distance (that of a point of the curve);
// where its upper bound is below, the 50-digit search missed the closest point, and the foot
// the certified search names must be that close in 50 digits too.
TEST(CertifiedTier, SeededRandomCurvesFeetHoldTheFiftyDigitDistance) {
  std::size_t positions = 0, wide = 0, missed = 0, boxes = 0, widened_decided = 0;
  std::optional<nurbs_verify::FootPointFinder> mp50;  // both searches built once a curve
  std::optional<nurbs_verify::CertifiedFootFinder> finder;
  std::uint64_t built_for = ~std::uint64_t{0};
  for_seeded_periods(2000, 8, 64, [&](const SeededCase& s, const nurbs::Period<double>& p) {
    ++positions;
    if (s.curve != built_for) mp50.emplace(s.reference), finder.emplace(s.certified), built_for = s.curve;
    const double reach = p.feed * s.c.period_s / 3, angle = static_cast<double>(s.period);
    const std::array<double, 3> q{p.position.x + reach * std::sin(angle), p.position.y + reach * std::cos(angle),
                                  p.position.z + reach * std::sin(2 * angle)};
    const Real exact = mp50->closest(q).distance;
    const Real noise(1e-40);  // the 50-digit distance's own rounding
    // Each arithmetic's closest point: its lower bound at most the 50-digit distance; an upper one
    // below it names a point that close in 50 digits (the 50-digit search missed it).
    const auto check = [&](const nurbs_verify::CertifiedFoot& f, const char* tier) {
      ASSERT_LE(Real(f.distance.lo), exact + noise)
          << s.where << " (" << tier << "): [" << f.distance.lo << ", " << f.distance.hi << "]";
      if (Real(f.distance.hi) < exact - noise) {
        missed += tier[0] == 'd';
        const auto C = s.reference.point(Real(f.u));
        const Real dx = C.x - q[0], dy = C.y - q[1], dz = C.z - q[2];
        ASSERT_LE(sqrt(dx * dx + dy * dy + dz * dz), Real(f.distance.hi)) << s.where << " (" << tier << ")";
      }
    };
    const auto feet = finder->closest_ties(q, nurbs_verify::kFootTieMm);
    ASSERT_FALSE(feet.empty()) << s.where;
    boxes += feet.front().boxes;
    check(feet.front(), "double");
    if (nurbs_verify::decides_error(feet.front().distance)) return;
    ++wide;
    const auto wide_feet = finder->closest_ties(q, nurbs_verify::kFootTieMm, std::numeric_limits<double>::quiet_NaN(),
                                                nurbs_verify::IntervalPrecision::kWide);
    ASSERT_FALSE(wide_feet.empty()) << s.where << " (wide)";
    check(wide_feet.front(), "wide");
    widened_decided += nurbs_verify::decides_error(wide_feet.front().distance);
  });
  EXPECT_EQ(positions, 2000u);
  std::printf(
      "%zu positions: %zu foot distances too wide to decide in doubles (the wide arithmetic decided %zu), %zu "
      "closest points the 50-digit search missed, %.1f boxes a position\n",
      positions, wide, widened_decided, missed, static_cast<double>(boxes) / static_cast<double>(positions));
}

// The first step of seeded case 498 crosses four spans of 0.04 to 1.5e-7 in u, one with a
// near-stationary knot among speeds of 7e5 mm/u, where doubles' rounding about the step's
// origin is wide: its pieces about their own span's point, and the parts whose width cutting
// no longer narrows measured in the wide arithmetic, decide it without the fallback.
TEST(CertifiedTier, StepsAcrossShortSpansAreDecided) {
  const auto c = nurbs_stress::make_case(1, 498);
  const nurbs::NurbsCurve<double> curve(c.curve.degree, c.curve.knots, c.curve.control_points, c.curve.weights);
  const auto points = points_of(c);
  const nurbs_verify::ReferenceCurve reference(c.curve.degree, c.curve.knots, points, c.curve.weights);
  const nurbs_verify::CertifiedCurve cert(c.curve.degree, c.curve.knots, points, c.curve.weights);
  auto run = nurbs::make_interpolator(nurbs::Variant::kTaylor2, curve,
                                      nurbs::InterpolationSettings<double>{c.feed_mm_s, c.period_s, c.chord_tol_mm});
  const auto p = run->step();
  ASSERT_GT(cert.breakpoints_inside(p.u_start, p.u_end).size(), 2u);
  const auto m = nurbs_verify::measure_step(cert, reference, p, c.period_s);
  EXPECT_FALSE(m.by_fallback);
  EXPECT_LE(m.arc_hi_mm - m.arc_lo_mm, nurbs_verify::kDecidedLengthRelative * m.arc_hi_mm);
  const auto exact = nurbs_verify::arc_length(reference, Real(p.u_start), Real(p.u_end));
  EXPECT_LE(Real(m.arc_lo_mm), exact.length + exact.error_estimate);
  EXPECT_GE(Real(m.arc_hi_mm), exact.length - exact.error_estimate);
}
