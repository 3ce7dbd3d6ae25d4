// The certified tier's chord error and arc length against the 50-digit reference they are
// cross-checked with: every enclosure contains the 50-digit value and is narrow (every third step
// of the bundled curves); a step with more maxima than the 50-digit bracketing samples; the
// circle's 20 pi; degenerate steps and curves answer in bounded work.
#include <gtest/gtest.h>

#include <boost/math/constants/constants.hpp>

#include <cmath>
#include <cstdio>

#include "nurbs_io/exact_moves.hpp"
#include "nurbs_verify/arc_length.hpp"
#include "nurbs_verify/certified_arc_length.hpp"
#include "nurbs_verify/certified_chord.hpp"
#include "nurbs_verify/certified_foot.hpp"
#include "nurbs_verify/certified_step.hpp"
#include "nurbs_verify/chord_error.hpp"
#include "nurbs_verify/foot_point.hpp"
#include "nurbs_verify/measurement.hpp"
#include "test_support.hpp"

namespace {

using nurbs_verify::CertifiedCurve;
using nurbs_verify::Real;

CertifiedCurve certified_of(const nurbs_io::CurveData& d) {
  std::vector<std::array<double, 3>> points;
  for (const auto& p : d.control_points) points.push_back({p.x, p.y, p.z});
  return CertifiedCurve(d.degree, d.knots, points, d.weights);
}

nurbs_verify::RunConfig chord_limited(double feed_mm_s) {
  nurbs_verify::RunConfig cfg;
  cfg.source = nurbs_verify::CoreSource{nurbs::Variant::kChordLimited};
  cfg.feed_mm_s = feed_mm_s;
  cfg.period_s = 1e-3;
  cfg.chord_tol_mm = 1e-3;
  return cfg;
}

/// [lo, hi] holds the 50-digit value (as a Real: no rounding in the comparison).
bool contains(const nurbs_verify::CertifiedChordError& c, const Real& exact) {
  return Real(c.lo) <= exact && exact <= Real(c.hi);
}

/// Steps checked: every third (the 50-digit side costs ~0.1 ms a step, 20 times that sanitized).
constexpr std::size_t kEveryNthStep = 3;

/// The bundled curves, each in both tiers with its chord-limited run at 100 mm/s.
constexpr const char* kBundledCurves[] = {"paper-table1", "butterfly", "circle-r10", "line-3d"};
struct BundledRun {
  explicit BundledRun(const char* name)
      : loaded(test_support::bundled(name)),
        ref(nurbs_verify::make_reference(loaded.data)),
        cert(certified_of(loaded.data)),
        periods(nurbs_verify::run_core(loaded, chord_limited(100))) {}
  nurbs_io::LoadedCurve loaded;
  nurbs_verify::ReferenceCurve ref;
  CertifiedCurve cert;
  std::vector<nurbs_verify::CommandedPeriod> periods;
};

TEST(CertifiedChord, TheBundledCurvesStepsAreEnclosedNarrowly) {
  for (const char* name : kBundledCurves) {
    const BundledRun run(name);
    const auto& ref = run.ref;
    const auto& cert = run.cert;
    const auto& periods = run.periods;
    std::size_t boxes = 0;
    double widest = 0;
    std::size_t wide = 0, checked = 0;
    for (std::size_t k = 0; k < periods.size(); k += kEveryNthStep) {
      const auto& p = periods[k];
      ++checked;
      const auto c = nurbs_verify::certified_chord_error(cert, p.u_start, p.u_end);
      wide += c.hi - c.lo > 1e-12;
      const Real exact = nurbs_verify::chord_error(ref, Real(p.u_start), Real(p.u_end)).distance;
      ASSERT_TRUE(contains(c, exact)) << name << " step u " << p.u_start << ".." << p.u_end << ": [" << c.lo << ", "
                                      << c.hi << "] misses " << exact;
      widest = std::max(widest, c.hi - c.lo);
      boxes += c.boxes;
    }
    EXPECT_EQ(wide, 0u) << name;  // doubles about a nearby origin decide every step here
    std::printf("%s: %zu of %zu steps, widest enclosure %.3g mm, %zu over 1e-12 mm, %.1f boxes a step\n", name, checked,
                periods.size(), widest, wide, static_cast<double>(boxes) / static_cast<double>(checked));
  }
}

// Issue #37: a circle of radius R programmed as G2 (an exact rational quadratic, exact_moves.hpp)
// has, for a chord of length c, the chord error R - sqrt(R^2 - c^2 / 4). Every step of a
// chord-limited run on it: the certified enclosure holds that figure to 1e-12 mm.
TEST(CertifiedChord, AG2CirclesStepsHaveTheSagittaOfTheirChord) {
  const double R = 10;
  nurbs_io::CurveData data = nurbs_io::arc_move({R, 0, 0}, {R, 0, 0}, {0, 0, 0}, nurbs_io::ArcPlane::kXY, false);
  data.name = "g2-circle";
  const nurbs_io::LoadedCurve loaded{
      "g2-circle", data, nurbs::NurbsCurve<double>(data.degree, data.knots, data.control_points, data.weights)};
  const auto ref = nurbs_verify::make_reference(loaded.data);
  const CertifiedCurve cert = certified_of(loaded.data);
  const auto periods = nurbs_verify::run_core(loaded, chord_limited(100));
  ASSERT_GT(periods.size(), 600u);  // 2 pi R / (V T) = 628 periods
  double worst = 0;
  for (const auto& p : periods) {
    const auto A = ref.point(Real(p.u_start)), B = ref.point(Real(p.u_end));
    const Real dx = B.x - A.x, dy = B.y - A.y, dz = B.z - A.z, c2 = dx * dx + dy * dy + dz * dz;
    const Real sagitta = Real(R) - sqrt(Real(R * R) - c2 / 4);
    const auto c = nurbs_verify::certified_chord_error(cert, p.u_start, p.u_end);
    ASSERT_LE(c.hi - c.lo, 1e-12) << "u " << p.u_start;
    ASSERT_LE(Real(c.lo), sagitta + Real(1e-12)) << "u " << p.u_start;
    ASSERT_GE(Real(c.hi), sagitta - Real(1e-12)) << "u " << p.u_start;
    worst = std::max(worst, std::abs((Real(c.lo + (c.hi - c.lo) / 2) - sagitta).convert_to<double>()));
  }
  std::printf("G2 circle R 10: %zu steps, largest |certified midpoint - sagitta| %.3g mm\n", periods.size(), worst);
}

// A Bezier of degree 9 (the files' highest) whose control points alternate about the chord:
// eight humps of the distance in one smooth piece, one higher than the rest. The certified tier encloses the highest;
// the test says whether the 50-digit bracketing (kChordBracketSamples a piece, at most four maxima expected) finds it.
TEST(CertifiedChord, FindsTheHighestOfManyMaxima) {
  std::vector<std::array<double, 3>> pts;
  for (int i = 0; i <= 9; ++i)
    pts.push_back({static_cast<double>(i), i == 0 || i == 9 ? 0 : (i % 2 ? 4e-4 : -4e-4), 0});
  pts[6][1] = -9e-4;  // one hump higher than the rest
  std::vector<double> knots(10, 0.0);
  knots.insert(knots.end(), 10, 1.0);
  const std::vector<double> weights(pts.size(), 1.0);
  const CertifiedCurve cert(9, knots, pts, weights);
  const nurbs_verify::ReferenceCurve ref(9, knots, pts, weights);
  const auto c = nurbs_verify::certified_chord_error(cert, 0, 1);
  // Points of the 50-digit curve, each a lower bound of the maximum: 20,001 samples.
  Real sampled = 0;
  for (int i = 0; i <= 20000; ++i) sampled = std::max(sampled, abs(ref.point(Real(i) / 20000).y));  // chord: the x axis
  EXPECT_GE(Real(c.hi), sampled);
  EXPECT_GE(Real(c.lo), sampled - Real("1e-12"));
  EXPECT_LE(c.hi - c.lo, 1e-12);
  const Real bracketed = nurbs_verify::chord_error(ref, Real(0), Real(1)).distance;
  EXPECT_LE(bracketed, Real(c.hi));  // whatever it finds is a point of the curve
  std::printf("highest of many maxima: certified [%.15g, %.15g] mm in %zu boxes; 50-digit bracketing %.15g mm: %s\n",
              c.lo, c.hi, c.boxes, bracketed.convert_to<double>(), Real(c.lo) <= bracketed ? "found it" : "missed it");
}

// A step of no length, a curve whose points coincide, a curve of 10^4 coincident-point spans:
// answers, in at most kCertifiedChordMaxBoxes boxes each.
TEST(CertifiedChord, DegenerateStepsAndCurvesAnswerInBoundedWork) {
  const auto loaded = test_support::bundled("paper-table1");
  const auto cert = certified_of(loaded.data);
  const auto none = nurbs_verify::certified_chord_error(cert, 0.3, 0.3);
  EXPECT_EQ(none.lo, 0);
  EXPECT_LE(none.hi, 1e-12);
  const std::size_t n = 10003;
  std::vector<double> knots{0, 0, 0, 0};
  for (std::size_t i = 1; i + 3 < n; ++i) knots.push_back(static_cast<double>(i));
  knots.insert(knots.end(), 4, static_cast<double>(n - 3));
  const CertifiedCurve point(3, knots, std::vector<std::array<double, 3>>(n, {5, 5, 0}), std::vector<double>(n, 1.0));
  const auto whole = nurbs_verify::certified_chord_error(point, 0, static_cast<double>(n - 3));
  EXPECT_LE(whole.hi, 1e-12);
  EXPECT_LE(whole.boxes, nurbs_verify::kCertifiedChordMaxBoxes + 3 * (n - 3));  // and 3 a span: its ends, its box
}

/// The arc length goal of issue #36: within 1e-12 relative plus 1e-15 mm.
bool narrow_length(const nurbs_verify::CertifiedLength& l) { return l.hi - l.lo <= 1e-12 * l.hi + 1e-15; }

TEST(CertifiedArcLength, TheBundledCurvesStepsAreEnclosedNarrowly) {
  for (const char* name : kBundledCurves) {
    const BundledRun run(name);
    const auto& ref = run.ref;
    const auto& cert = run.cert;
    const auto& periods = run.periods;
    std::size_t pieces = 0, checked = 0;
    for (std::size_t k = 0; k < periods.size(); k += kEveryNthStep) {
      const auto& p = periods[k];
      ++checked;
      const auto l = nurbs_verify::certified_arc_length(cert, p.u_start, p.u_end);
      const Real exact = nurbs_verify::arc_length(ref, Real(p.u_start), Real(p.u_end)).length;
      ASSERT_TRUE(Real(l.lo) <= exact && exact <= Real(l.hi)) << name << " step u " << p.u_start << ".." << p.u_end
                                                              << ": [" << l.lo << ", " << l.hi << "] misses " << exact;
      ASSERT_TRUE(narrow_length(l)) << name << " step " << k << ": [" << l.lo << ", " << l.hi << "]";
      pieces += l.pieces;
    }
    std::printf("%s: %zu steps' lengths enclosed, %.2f pieces a step\n", name, checked,
                static_cast<double>(pieces) / static_cast<double>(checked));
  }
}

// The whole circle of radius 10 (rational quadratic arcs) is 20 pi mm long: a figure of no
// reference's making, enclosed to 1e-12 relative.
TEST(CertifiedArcLength, TheCircleIsTwentyPi) {
  const auto loaded = test_support::bundled("circle-r10");
  const auto cert = certified_of(loaded.data);
  const auto l = nurbs_verify::certified_arc_length(cert, cert.u_begin(), cert.u_end());
  const Real twenty_pi = 20 * boost::math::constants::pi<Real>();
  EXPECT_TRUE(Real(l.lo) <= twenty_pi && twenty_pi <= Real(l.hi)) << "[" << l.lo << ", " << l.hi << "]";
  EXPECT_TRUE(narrow_length(l)) << "[" << l.lo << ", " << l.hi << "]";
  std::printf("circle r10: [%.17g, %.17g] mm in %zu pieces\n", l.lo, l.hi, l.pieces);
}

// A run's whole length, span by span (kWholeLengthPiecesPerSpan): a long span of a degree-6
// random rational curve (ci/random-rational-curves 120 11, r0017) is decided in doubles.
TEST(CertifiedArcLength, ALongSpansWholeLengthIsDecidedWithoutTheFallback) {
  nurbs_io::CurveData d;
  d.name = "random-11-17";
  d.degree = 6;
  d.knots = {0.0,
             0.0,
             0.0,
             0.0,
             0.0,
             0.0,
             0.0,
             0.09241912873546387,
             0.13429226578338183,
             0.21742010077476626,
             0.39942549951156125,
             0.7716803920046936,
             0.8625773580447229,
             1.0,
             1.0,
             1.0,
             1.0,
             1.0,
             1.0,
             1.0};
  d.control_points = {{-20.364, -22.364, 21.228}, {21.177, -8.449, -12.975}, {13.791, -0.507, 2.987},
                      {16.651, 33.198, -7.152},   {13.339, 28.28, 24.473},   {31.092, 36.623, 11.222},
                      {16.807, 24.18, -6.271},    {-28.305, 19.299, 39.281}, {-26.588, -23.651, -6.004},
                      {-2.284, 18.462, -15.72},   {32.976, 20.251, -38.626}, {24.032, -14.996, -24.19},
                      {7.068, 8.002, -2.247}};
  d.weights = {0.6696675237576688, 15.260296714565255, 0.5098706404226404, 17.062183885665466, 20.514218823493955,
               2.4003125934768135, 21.183073909698606, 1.4165493022456555, 11.486050552220787, 0.9000784401036007,
               0.5103252323278632, 23.285719767115808, 3.025175645099269};
  const nurbs_io::LoadedCurve curve{
      d.name, d, nurbs::NurbsCurve<double>(d.degree, d.knots, d.control_points, d.weights), 0, 0, {}};
  auto cfg = chord_limited(200);
  cfg.chord_tol_mm = 5e-4;
  const auto reference = nurbs_verify::make_reference(d);
  const auto run = nurbs_verify::verify_run(curve, reference, cfg);
  const auto& m = run.metrics;
  EXPECT_FALSE(m.arc_length_by_fallback);
  EXPECT_LE(m.arc_length_hi_mm - m.arc_length_lo_mm, 1e-12 * m.arc_length_hi_mm);
  const auto exact = nurbs_verify::curve_length(reference);
  EXPECT_LE(Real(m.arc_length_lo_mm), exact.length + exact.error_estimate);
  EXPECT_GE(Real(m.arc_length_hi_mm), exact.length - exact.error_estimate);
}

// The two curves that held the 50-digit quadrature for minutes (issue #36), and a curve of 10^4
// coincident-point spans: each answered in bounded work, the first and last with length 0.
// A whole length is the sum of its spans' enclosures: added in a row, 12,000 spans of a cubic
// (a program's spline, a 20,003-point fit) were 1.2e-12 relative wide from rounding alone, past
// the 1e-12 a length is decided at, and the run fell to a 50-digit quadrature of minutes. Added
// in pairs, the sum is as wide as its parts and a few ulps of the total.
TEST(CertifiedArcLength, AWholeLengthOfManySpansIsDecidedSpanBySpan) {
  const double x = 1.0229187421;  // a span's length, mm, as a point enclosure
  const std::vector<nurbs_verify::CertifiedLength> spans(12000, nurbs_verify::CertifiedLength{x, x, 1});
  const nurbs_verify::CertifiedLength sum = nurbs_verify::certified_sum(spans);
  EXPECT_LE(sum.lo, 12000 * x);
  EXPECT_GE(sum.hi, 12000 * x);
  EXPECT_LT(sum.hi - sum.lo, 1e-14 * sum.hi) << "rounding alone";
  EXPECT_TRUE(nurbs_verify::decides_length({sum.lo, sum.hi}));
  EXPECT_EQ(sum.pieces, 12000u);
}

TEST(CertifiedArcLength, DegenerateCurvesAnswerAtOnce) {
  const std::vector<double> cubic{0, 0, 0, 0, 1, 1, 1, 1};
  const CertifiedCurve point(3, cubic, std::vector<std::array<double, 3>>(4, {2, -3, 1}), {1, 2, 1, 1});
  const auto l = nurbs_verify::certified_arc_length(point, 0, 1);
  EXPECT_EQ(l.lo, 0);
  EXPECT_EQ(l.hi, 0);
  EXPECT_LE(l.pieces, 1u);
  // Degree 1, rational, a repeated control point: the middle span has no length.
  const CertifiedCurve repeated(1, {0, 0, 1, 2, 3, 3}, {{0, 0, 0}, {1, 1, 0}, {1, 1, 0}, {2, 0, 0}}, {1, 3, 0.5, 1});
  const auto r = nurbs_verify::certified_arc_length(repeated, 0, 3);
  const double two_sqrt2 = 2 * std::sqrt(2.0);  // the two legs, straight whatever the weights
  EXPECT_LE(r.lo, two_sqrt2 * (1 + 1e-15));
  EXPECT_GE(r.hi, two_sqrt2 * (1 - 1e-15));
  EXPECT_TRUE(narrow_length(r)) << "[" << r.lo << ", " << r.hi << "]";
  const std::size_t n = 10003;
  std::vector<double> knots{0, 0, 0, 0};
  for (std::size_t i = 1; i + 3 < n; ++i) knots.push_back(static_cast<double>(i));
  knots.insert(knots.end(), 4, static_cast<double>(n - 3));
  const CertifiedCurve many(3, knots, std::vector<std::array<double, 3>>(n, {5, 5, 0}), std::vector<double>(n, 1.0));
  const auto w = nurbs_verify::certified_arc_length(many, 0, static_cast<double>(n - 3));
  EXPECT_EQ(w.hi, 0);
  EXPECT_EQ(w.pieces, n - 3);  // one a span
}

}  // namespace

namespace {

// Positions off the bundled curves (each period's commanded point moved by up to 50 um across
// it, a controller's following error): the certified foot's distance enclosure holds the
// 50-digit foot search's distance, at most 1e-12 mm wide, its parameter at the same place.
TEST(CertifiedFoot, PositionsOffTheBundledCurvesAreEnclosed) {
  for (const char* name : kBundledCurves) {
    const BundledRun run(name);
    const auto& periods = run.periods;
    const nurbs_verify::FootPointFinder mp50(run.ref);
    const nurbs_verify::CertifiedFootFinder finder(run.cert);
    std::size_t checked = 0, boxes = 0;
    double widest = 0;
    for (std::size_t k = 0; k < periods.size(); k += 7 * kEveryNthStep, ++checked) {
      const auto& p = periods[k];
      const double off = 5e-5 * std::sin(static_cast<double>(k));  // mm, both sides of the curve
      const std::array<double, 3> q{p.position.x + off, p.position.y - off, p.position.z + off / 2};
      const auto feet = finder.closest_ties(q, nurbs_verify::kFootTieMm);
      ASSERT_FALSE(feet.empty()) << name << " period " << k;
      const auto& f = feet.front();
      const auto exact = mp50.closest(q);
      ASSERT_TRUE(Real(f.distance.lo) <= exact.distance && exact.distance <= Real(f.distance.hi))
          << name << " period " << k << ": [" << f.distance.lo << ", " << f.distance.hi << "] misses "
          << exact.distance;
      EXPECT_LE(f.distance.hi - f.distance.lo, 1e-12) << name << " period " << k;
      EXPECT_NEAR(f.u, exact.u.convert_to<double>(), 1e-6) << name << " period " << k;
      widest = std::max(widest, f.distance.hi - f.distance.lo);
      boxes += f.boxes;
    }
    std::printf("%s: %zu positions, widest enclosure %.3g mm, %.1f boxes a position\n", name, checked, widest,
                static_cast<double>(boxes) / static_cast<double>(checked));
  }
}

// The closed circle's start and end pass its first point, (10, 0): a position 0.1 um outside it
// is that far from two places, one foot each.
TEST(CertifiedFoot, AClosedCurvesStartAndEndAreTwoTies) {
  const auto loaded = test_support::bundled("circle-r10");
  const auto cert = certified_of(loaded.data);
  const nurbs_verify::CertifiedFootFinder finder(cert);
  const auto feet = finder.closest_ties({10 + 1e-4, 0, 0}, nurbs_verify::kFootTieMm);
  ASSERT_EQ(feet.size(), 2u);
  EXPECT_NEAR(std::min(feet[0].u, feet[1].u), cert.u_begin(), 1e-9);
  EXPECT_NEAR(std::max(feet[0].u, feet[1].u), cert.u_end(), 1e-9);
  EXPECT_NEAR(feet[0].distance.hi, 1e-4, 1e-12);
}

}  // namespace

// A rational line (degree 1, weights 0.26 beside 5.4) and a straight run of a rational cubic:
// the chord error of a step on a segment is decided at its ends, where the distance to the chord
// is largest (it is convex), and at the corner between two segments the point past the chord's
// end bounds it from below; the cubic's run by the hull of its Bezier points. Each decides in
// doubles, holding the 50-digit figure.
TEST(CertifiedChord, RationalLinesAndStraightRunsDecide) {
  nurbs_io::CurveData line;
  line.degree = 1;
  line.knots = {0.0, 0.0, 0.290856478429369, 0.46466285337431434, 0.5165356940444077, 0.6720015786552359, 1.0, 1.0};
  line.control_points = {{26.866, 4.682, 10.221},    {14.453, -0.856, -39.735},  {19.861, 0.238, 2.816},
                         {-34.716, 18.943, -19.825}, {-21.217, 20.515, -21.541}, {-3.173, 27.643, -33.861}};
  line.weights = {0.08755384407035931, 0.18273462443024993, 5.366013637416285,
                  0.2589711670164161,  1.5969271096912818,  0.034467329820500374};
  nurbs_io::CurveData run;
  run.degree = 3;
  run.knots = {0, 0, 0, 0, 0.5, 1, 1, 1, 1};
  run.control_points = {{0, 0, 0}, {1, 2, 3}, {2, 4, 6}, {5, 10, 15}, {9, 1, 4}};
  run.weights = {1, 3, 0.5, 1, 2};
  struct Step {
    const nurbs_io::CurveData* curve;
    double a, b;
  };
  const Step steps[] = {{&line, 0.51350048250312574, 0.51353771368913059},  // on one segment
                        {&line, 0.28884036803727581, 0.29088605010568158},  // across a corner
                        {&run, 0.1, 0.3}};                                  // the cubic's straight span
  for (const Step& s : steps) {
    const auto cert = certified_of(*s.curve);
    const auto ref = nurbs_verify::make_reference(*s.curve);
    const auto c = nurbs_verify::certified_chord_error(cert, s.a, s.b);
    const Real exact = nurbs_verify::chord_error(ref, Real(s.a), Real(s.b)).distance;
    EXPECT_LE(c.hi - c.lo, nurbs_verify::kDecidedErrorWidthMm) << s.a << ".." << s.b << ": [" << c.lo << ", " << c.hi;
    EXPECT_TRUE(contains(c, exact)) << s.a << ".." << s.b << ": [" << c.lo << ", " << c.hi << "] misses " << exact;
  }
}

namespace {

// A 51 m line at 10 mm/s: the double intervals' chord error of a 0.01 mm step near its end is
// 3.4e-11 mm wide (4.6 ulps of 51,000), past the 1e-12 mm an error decides at, and every such step
// went to the wide tier. Within 8 units of the step's resolution (an ulp of its control points'
// coordinates, |C'| times an ulp of its u) the doubles decide its errors; the enclosures still hold the true 0, and
// a short curve near the origin keeps 1e-12 mm.
TEST(CertifiedStep, AnErrorIsDecidedAtTheResolutionOfItsStep) {
  const double L = 51000;
  for (const double u_end : {L, 1.0}) {  // u along the length, and u in [0, 1] (|C'| = L)
    const CertifiedCurve line(1, {0, 0, u_end, u_end}, {{{0, 0, 0}}, {{L, 0, 0}}}, {1, 1});
    for (const double x : {50000.005, 5000.005}) {
      const double a = x / L * u_end, b = (x + 0.01) / L * u_end;
      const std::array<double, 3> at_b{b * L / u_end, 0, 0};
      const auto step = nurbs_verify::certified_step(line, a, b, at_b);
      const double ulp_u = std::nextafter(b, 1e9) - b;
      EXPECT_GE(step.error_width_mm, 8 * std::max(std::nextafter(L, 1e9) - L, L / u_end * ulp_u));
      EXPECT_TRUE(nurbs_verify::decides_error(step.chord_mm, step.error_width_mm)) << u_end << " " << x;
      EXPECT_TRUE(nurbs_verify::decides_error(step.eval_error_mm, step.error_width_mm)) << u_end << " " << x;
      EXPECT_LE(step.chord_mm.lo, 0.0);
      EXPECT_GE(step.chord_mm.hi, 0.0);
      EXPECT_LE(step.eval_error_mm.lo, 1e-11);
      EXPECT_NEAR(step.arc_mm.lo, 0.01, 1e-10);
      if (u_end == L && x > 10000) {
        EXPECT_FALSE(nurbs_verify::decides_error(step.chord_mm));  // at 1e-12 mm
      }
    }
  }
  EXPECT_EQ(nurbs_verify::decided_error_width_mm(510, 100, 0.5), nurbs_verify::kDecidedErrorWidthMm);
  EXPECT_EQ(nurbs_verify::decided_error_width_mm(NAN, 1, 1), nurbs_verify::kDecidedErrorWidthMm);
}

}  // namespace

namespace {

// A step's breakpoints among 20,000 knots, some doubled, found by binary search (a linear scan
// per step made a planar arc of P1000 turns quadratic): strictly inside (a, b), each once, in order.
TEST(CertifiedCurve, BreakpointsInsideAStepAreFoundAmongManyKnots) {
  std::vector<double> knots{0, 0, 0};
  for (int i = 1; i < 10000; ++i) knots.insert(knots.end(), i % 7 ? 1 : 2, i * 1e-4);
  knots.insert(knots.end(), 3, 1.0);
  std::vector<std::array<double, 3>> points(knots.size() - 3);
  for (std::size_t i = 0; i < points.size(); ++i) points[i] = {static_cast<double>(i), 0, 0};
  const CertifiedCurve curve(2, knots, points, std::vector<double>(points.size(), 1.0));
  const auto inside = curve.breakpoints_inside(0.50005, 0.5007);
  ASSERT_EQ(inside.size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(inside[static_cast<std::size_t>(i)], (5001 + i) * 1e-4);
  EXPECT_TRUE(curve.breakpoints_inside(0.5001, 0.5001).empty());
  EXPECT_EQ(curve.breakpoints_inside(0.5001, 0.5003).size(), 1u);  // 0.5002, not the ends
  EXPECT_EQ(curve.breakpoints_inside(-1, 2).size(), 9999u);
}

}  // namespace
