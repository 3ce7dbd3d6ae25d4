// The certified tier on a helix (certified_helix.hpp) against closed forms computed apart from
// it: the fit's angles in 50 digits (its de Boor, ReferenceCurve), then a constant-radius helix's
// arc sqrt(R^2 + c^2) |dphi|, its chord error 2 R sin^2(dphi / 4) (at the step's middle, the
// farthest point for a step of a few degrees), its length and a position's distance to it. And
// certified_trig.hpp's enclosures against 50-digit sine, cosine and arctangent.
#include <gtest/gtest.h>

#include <boost/math/constants/constants.hpp>
#include <cmath>
#include <cstdio>
#include <random>

#include "nurbs_io/toolpath.hpp"
#include "nurbs_verify/certified_chord.hpp"
#include "nurbs_verify/certified_helix_piece.hpp"
#include "nurbs_verify/certified_trig.hpp"
#include "nurbs_verify/foot_point.hpp"
#include "nurbs_verify/measurement.hpp"

namespace {

using nurbs_verify::Real;

bool holds(const nurbs_verify::Enclosure& e, const Real& v) { return Real(e.lo) <= v && v <= Real(e.hi); }

// Ten turns of radius 10 counterclockwise in G17, 30 mm down: every taylor2 step at 100 mm/s,
// 1 ms decided, each enclosure holding the closed form and at most 1e-12 mm (chord) and 1e-12
// relative (arc) wide; the whole length sqrt((200 pi)^2 + 30^2).
TEST(CertifiedHelix, TenTurnStepsHoldTheirClosedForm) {
  const auto program = nurbs_io::parse_gcode("G21 G17 G90 F6000\nG0 X10 Y0 Z0\nG3 X10 Y0 I-10 J0 Z-30 P10\n", "t.ngc");
  ASSERT_EQ(program.segments.size(), 1u);
  const auto& seg = program.segments[0];
  const auto helix = nurbs_verify::make_certified_helix(seg);
  ASSERT_TRUE(helix.has_value());
  const auto fit = nurbs_verify::make_reference(seg.data);
  const Real pi = boost::math::constants::pi<Real>(), R(10), c = Real(30) / (20 * pi);
  nurbs_verify::RunConfig cfg;
  cfg.source = nurbs_verify::CoreSource{nurbs::Variant::kTaylor2};
  cfg.feed_mm_s = 100;
  cfg.period_s = 1e-3;
  const auto periods = nurbs_verify::run_core(seg, cfg);
  ASSERT_GT(periods.size(), 6000u);
  const auto angle = [&](double u) {
    const auto p = fit.point(Real(u));
    return atan2(p.y, p.x);
  };
  double widest_chord = 0, widest_arc = 0;
  for (std::size_t k = 0; k < periods.size(); ++k) {
    const auto& p = periods[k];
    const auto step = helix->step(p.u_start, p.u_end, {p.position.x, p.position.y, p.position.z});
    Real dphi = angle(p.u_end) - angle(p.u_start);
    if (dphi < 0) dphi += 2 * pi;  // counterclockwise, a step of far under a turn
    const Real arc = sqrt(R * R + c * c) * dphi, chord = 2 * R * pow(sin(dphi / 4), 2);
    ASSERT_TRUE(holds(step.arc_mm, arc)) << k << " " << step.arc_mm.lo << " " << arc;
    ASSERT_TRUE(holds(step.chord_mm, chord)) << k << " " << step.chord_mm.lo << " " << chord;
    widest_chord = std::max(widest_chord, step.chord_mm.hi - step.chord_mm.lo);
    widest_arc = std::max(widest_arc, (step.arc_mm.hi - step.arc_mm.lo) / step.arc_mm.hi);
  }
  EXPECT_LE(widest_chord, 1e-12);
  EXPECT_LE(widest_arc, 1e-12);
  EXPECT_TRUE(holds(helix->length(), sqrt(pow(20 * pi * R, 2) + 900)));
  const auto run = nurbs_verify::verify_periods(seg, nurbs_verify::make_reference(seg), cfg, periods, 2);
  EXPECT_EQ(run.metrics.steps_by_fallback, 0u);
  EXPECT_FALSE(run.metrics.arc_length_by_fallback);
}

// A position off a clockwise helix of radius 10 rising 3 mm a turn in G18 (Z-X plane, along Y),
// d outward from its axis at a turn's angle: its distance is d, whatever turn it lies beside; on
// the axis no angle is closer than another, and the search says nothing rather than guess.
TEST(CertifiedHelix, APositionsDistanceIsTheClosedForms) {
  const auto program = nurbs_io::parse_gcode("G21 G18 G90 F6000\nG0 X10 Y0 Z0\nG2 X10 Z0 I-10 K0 Y12 P4\n", "h.ngc");
  const auto helix = nurbs_verify::make_certified_helix(program.segments[0]);
  ASSERT_TRUE(helix.has_value());
  const double d = 2.5e-3;
  for (int i = 1; i < 40; ++i) {
    const double phi = i * 0.6123, rise = 3 * phi / (2 * M_PI);  // G18's angle from Z towards X, turned down
    const std::array<double, 3> q{(10 + d) * std::cos(phi), rise, (10 + d) * std::sin(phi)};
    const auto feet = helix->closest_ties(q, 1e-9);
    ASSERT_FALSE(feet.empty()) << i;
    EXPECT_LE(feet[0].distance.lo, d + 1e-15) << i;
    EXPECT_GE(feet[0].distance.hi, d - 1e-15) << i;
    EXPECT_LE(feet[0].distance.hi - feet[0].distance.lo, 1e-12) << i;
    EXPECT_NEAR(feet[0].u, phi / (8 * M_PI), 1e-3) << i;  // the fit's parameter, near the fraction swept
  }
  EXPECT_TRUE(helix->closest_ties({0, 5, 0}, 1e-9).empty());
}

// Far from the origin (a turn of radius 318 mm, a move of 1/10^4 of it) a radius rounds to 1e-13
// mm, and a foot's gap stops narrowing there: its box is settled, not cut on until the work bound
// (every cut lay within the tie: the search once returned nothing, and a stream's feet went to
// the 50-digit search). Positions beside, before and past the move: decided, holding the 50-digit
// search's distance.
TEST(CertifiedHelix, AFootFarFromTheOriginSettlesAtTheRoundingFloor) {
  const double r = 317.95, a0 = 2 * M_PI * 1256 / 10000, a1 = 2 * M_PI * 1257 / 10000;
  char text[400];
  std::snprintf(
      text, sizeof text, "G21 G90 G17 F6000\nG0 X%.12f Y%.12f Z0.628\nG3 X%.12f Y%.12f Z0.6285 I%.12f J%.12f\n",
      r * std::cos(a0), r * std::sin(a0), r * std::cos(a1), r * std::sin(a1), -r * std::cos(a0), -r * std::sin(a0));
  const auto program = nurbs_io::parse_gcode(text, "far.ngc");
  const auto helix = nurbs_verify::make_certified_helix(program.segments[0]);
  ASSERT_TRUE(helix.has_value());
  const auto reference = nurbs_verify::make_reference(program.segments[0]);
  const nurbs_verify::FootPointFinder fifty(reference);
  for (const double a : {a0 - 2e-4, a0, a0 + 3e-4, a1, a1 + 1e-5, a1 + 4e-4}) {
    for (const double off : {0.0, 3e-3, -0.2}) {
      const std::array<double, 3> q{(r + off) * std::cos(a), (r + off) * std::sin(a), 0.6282};
      const auto feet = helix->closest_ties(q, nurbs_verify::kFootTieMm);
      ASSERT_FALSE(feet.empty()) << a << " " << off;
      EXPECT_TRUE(nurbs_verify::decides_error(feet[0].distance)) << a << " " << off;
      const Real exact = fifty.closest(q).distance;
      EXPECT_LE(Real(feet[0].distance.lo), exact + Real(1e-15)) << a << " " << off;
      EXPECT_GE(Real(feet[0].distance.hi), exact - Real(1e-15)) << a << " " << off;
    }
  }
}

// sin, cos and the angle of a vector hold the 50-digit values over points and boxes of angles up
// to 40 rad, near 0, across pi / 2 and in every quadrant, and on the diagonals, where the ratio's
// enclosure reaches past 1 (a stream's samples were once left undecided there).
TEST(CertifiedTrig, EnclosuresHoldTheFiftyDigitValues) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> wide(-40, 40), narrow(-2, 2), width(0, 0.3);
  const nurbs_verify::IntervalRounding upward;
  for (int i = 0; i < 4000; ++i) {
    const double lo = i % 2 ? wide(rng) : narrow(rng), hi = lo + (i % 3 ? width(rng) : 0.0);
    const auto sc = nurbs_verify::sin_cos(nurbs_verify::Interval(lo, hi));
    for (int k = 0; k <= 8; ++k) {
      const Real x = Real(lo) + (Real(hi) - Real(lo)) * k / 8;
      ASSERT_LE(Real(sc.sin.lower()), sin(x)) << lo << " " << hi;
      ASSERT_GE(Real(sc.sin.upper()), sin(x)) << lo << " " << hi;
      ASSERT_LE(Real(sc.cos.lower()), cos(x)) << lo << " " << hi;
      ASSERT_GE(Real(sc.cos.upper()), cos(x)) << lo << " " << hi;
    }
    if (hi == lo) EXPECT_LE(sc.sin.upper() - sc.sin.lower(), 2e-15);  // a few ulps at a point
    const double x = narrow(rng), y = narrow(rng);
    const auto a = nurbs_verify::angle_of(nurbs_verify::Interval(x), nurbs_verify::Interval(y));
    const Real exact = atan2(Real(y), Real(x)), turn = 2 * boost::math::constants::pi<Real>();
    const Real on_turn = exact + turn * round((Real(boost::numeric::median(a)) - exact) / turn);
    ASSERT_LE(Real(a.lower()), on_turn) << x << " " << y;
    ASSERT_GE(Real(a.upper()), on_turn) << x << " " << y;
    EXPECT_LE(a.upper() - a.lower(), 2e-15);
  }
  // Boxes on a diagonal, |y| = |x| to an ulp: y / x encloses ratios just past 1 (a stream's
  // samples were once left undecided there).
  for (const double x : {1.0, -0.75, 3.5e-3, -1e5})
    for (const double y : {x, -x}) {
      const nurbs_verify::Interval X(std::min(x, std::nextafter(x, INFINITY)),
                                     std::max(x, std::nextafter(x, INFINITY)));
      const nurbs_verify::Interval Y(std::min(y, std::nextafter(y, INFINITY)),
                                     std::max(y, std::nextafter(y, INFINITY)));
      const auto a = nurbs_verify::angle_of(X, Y);
      EXPECT_LE(a.upper() - a.lower(), 2e-15) << x << " " << y;  // not [-inf, inf]
      for (const double cx : {X.lower(), X.upper()})
        for (const double cy : {Y.lower(), Y.upper()}) {
          const Real exact = atan2(Real(cy), Real(cx)), turn = 2 * boost::math::constants::pi<Real>();
          const Real on_turn = exact + turn * round((Real(boost::numeric::median(a)) - exact) / turn);
          EXPECT_LE(Real(a.lower()), on_turn) << x << " " << y;
          EXPECT_GE(Real(a.upper()), on_turn) << x << " " << y;
        }
    }
}

// A recorded stream's step on a helix of radius R rising 5 mm a turn: samples d = 3 um outside
// it at the step's ends (the stream of nurbs-bench-stream's helices row), steps of 0.01-0.2 mm. The distance is
// largest at the ends, as 1,000 points of the step in 50 digits confirm; near an end it is
// monotone, so a box there is bounded by its end's point, and each step is decided in a few
// boxes (SegmentDistance::over).
TEST(CertifiedChord, MonotoneBoxesAreBoundedByTheirEnd) {
  const Real pi = boost::math::constants::pi<Real>();
  const double d = 3e-3, rise_per_rad = 5 / (2 * M_PI);
  std::size_t steps = 0, boxes = 0;
  for (const double R : {5.0, 50.0, 500.0})
    for (const double step_mm : {0.01, 0.1, 0.2}) {  // 0.1: 100 mm/s at 1 ms; sagittas under d
      const double dphi = step_mm / R;
      const Real r(R), n(rise_per_rad), a(dphi);
      // H(phi) - H(0) in the start's frame (certified_helix_piece.hpp), and d further out.
      const auto H = [&](const Real& phi, const Real& out) {
        return std::array<Real, 3>{(r + out) * cos(phi) - r, (r + out) * sin(phi), n * phi};
      };
      const auto rounded = [](const std::array<Real, 3>& p) {
        return std::array<double, 3>{p[0].convert_to<double>(), p[1].convert_to<double>(), p[2].convert_to<double>()};
      };
      const std::array<double, 3> A = rounded(H(Real(0), Real(d))), B = rounded(H(a, Real(d)));
      const auto distance = [&](const std::array<Real, 3>& P) {  // to the segment [A, B], 50 digits
        Real e2 = 0, ev = 0;
        for (int i = 0; i < 3; ++i)
          e2 += (Real(B[i]) - A[i]) * (Real(B[i]) - A[i]), ev += (P[i] - A[i]) * (Real(B[i]) - A[i]);
        const Real t = std::min(Real(1), std::max(Real(0), ev / e2));
        Real sum = 0;
        for (int i = 0; i < 3; ++i) sum += pow(P[i] - A[i] - t * (Real(B[i]) - A[i]), 2);
        return sqrt(sum);
      };
      const Real exact = std::max(distance(H(Real(0), Real(0))), distance(H(a, Real(0))));
      for (int k = 1; k < 1000; ++k)
        ASSERT_LT(distance(H(a * k / 1000, Real(0))), exact) << R << " " << step_mm << " " << k;
      const nurbs_verify::IntervalRounding upward;
      const nurbs_verify::Interval zero(0.0);
      const nurbs_verify::HelixPiece piece(0, 1, nurbs_verify::Interval(R), zero, nurbs_verify::Interval(rise_per_rad),
                                           nurbs_verify::Interval(dphi));
      const auto as_interval = [](const std::array<double, 3>& p) {
        return nurbs_verify::IntervalVec3{nurbs_verify::Interval(p[0]), nurbs_verify::Interval(p[1]),
                                          nurbs_verify::Interval(p[2])};
      };
      const auto c = nurbs_verify::certified_helix_chord_error(piece, as_interval(A), as_interval(B), false);
      EXPECT_LE(Real(c.lo), exact) << R << " " << step_mm;
      EXPECT_GE(Real(c.hi), exact) << R << " " << step_mm;
      EXPECT_LE(c.hi - c.lo, 1e-12) << R << " " << step_mm;
      ++steps, boxes += c.boxes;
    }
  std::printf("samples 3 um outside helices: %zu steps, %.1f boxes a step\n", steps,
              static_cast<double>(boxes) / static_cast<double>(steps));
  EXPECT_LE(boxes, 8 * steps);
}

}  // namespace
