// Issue #47: a recorded stream matched to its program by geometry, on synthetic streams whose
// deviations are known in closed form: blends of a known depth at corners, a stream beside a
// long polyline, and streams that misbehave, each of which must fail naming the sample.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "nurbs_verify/certified_step.hpp"
#include "nurbs_verify/recorded.hpp"

namespace {

using Point = std::array<double, 2>;
constexpr double kPi = 3.14159265358979323846;

/// How a synthetic stream tags its samples with program lines (move m is on line m + 3).
enum class Tags { kCorrect, kNone, kOneMoveInThree, kLagOneMove };

std::optional<long> tag(Tags t, std::size_t move) {
  const long line = static_cast<long>(move) + 3;
  switch (t) {
    case Tags::kCorrect: return line;
    case Tags::kNone: return std::nullopt;
    case Tags::kOneMoveInThree: return 3 + 3 * (static_cast<long>(move) / 3);  // LinuxCNC's merged runs
    case Tags::kLagOneMove: return std::max(3L, line - 1);
  }
  return std::nullopt;
}

/// Samples about h apart along the polyline through `p`, each inner corner rounded by the arc
/// tangent to both legs whose middle lies `d` from them (radius d / (1 - cos(turn / 2))), every
/// arc's middle a sample.
nurbs_io::PositionStream blended(const std::vector<Point>& p, double d, double h, Tags tags) {
  nurbs_io::PositionStream s;
  s.path = "blended.csv";
  s.period_s = 1e-3;
  s.has_line = tags != Tags::kNone;
  const auto add = [&](double x, double y, std::size_t move) {
    s.samples.push_back({x, y, 0, std::nullopt, tag(tags, move)});
  };
  Point from = p[0];
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const double lx = p[i + 1][0] - p[i][0], ly = p[i + 1][1] - p[i][1], len = std::hypot(lx, ly);
    const double ux = lx / len, uy = ly / len;
    Point to = p[i + 1];
    double r = 0, t = 0, turn = 0, vx = 0, vy = 0;
    if (i + 2 < p.size()) {  // the corner at p[i + 1]
      const double mx = p[i + 2][0] - p[i + 1][0], my = p[i + 2][1] - p[i + 1][1], ml = std::hypot(mx, my);
      vx = mx / ml, vy = my / ml;
      turn = std::acos(std::clamp(ux * vx + uy * vy, -1.0, 1.0));
      r = d / (1 - std::cos(turn / 2));
      t = r * std::tan(turn / 2);
      to = {p[i + 1][0] - t * ux, p[i + 1][1] - t * uy};
    }
    const double run = std::hypot(to[0] - from[0], to[1] - from[1]);
    const int n = std::max(1, static_cast<int>(std::ceil(run / h)));
    for (int j = 0; j < n; ++j) add(from[0] + (to[0] - from[0]) * j / n, from[1] + (to[1] - from[1]) * j / n, i);
    if (i + 2 < p.size()) {
      const double side = ux * vy - uy * vx > 0 ? 1 : -1;  // the turn's side: the centre's
      const double cx = to[0] - side * uy * r, cy = to[1] + side * ux * r;
      const double a0 = std::atan2(to[1] - cy, to[0] - cx);
      const int m = std::max(2, static_cast<int>(std::ceil(r * turn / (2 * h))));
      for (int j = 0; j < 2 * m; ++j) {
        const double a = a0 + side * turn * j / (2 * m);
        add(cx + r * std::cos(a), cy + r * std::sin(a), j < m ? i : i + 1);
      }
      from = {p[i + 1][0] + t * vx, p[i + 1][1] + t * vy};
    }
  }
  add(p.back()[0], p.back()[1], p.size() - 2);
  return s;
}

nurbs_io::Toolpath program_of(const std::vector<Point>& p, const std::string& control, int feed_mm_min = 600) {
  std::string text = "G21 G90 " + control + " F" + std::to_string(feed_mm_min) + "\n";
  char line[96];
  std::snprintf(line, sizeof line, "G0 X%.12f Y%.12f\n", p[0][0], p[0][1]);
  text += line;
  for (std::size_t i = 1; i < p.size(); ++i) {
    std::snprintf(line, sizeof line, "G1 X%.12f Y%.12f\n", p[i][0], p[i][1]);
    text += line;
  }
  return nurbs_io::parse_gcode(text, "blended.ngc");
}

/// From the origin, legs of `leg` mm turning by 30, 90 and 150 degrees.
std::vector<Point> three_corners(double leg = 10) {
  std::vector<Point> p{{0, 0}};
  double heading = 0;
  for (double turn : {0.0, 30.0, -90.0, 150.0}) {
    heading += turn * kPi / 180;
    p.push_back({p.back()[0] + leg * std::cos(heading), p.back()[1] + leg * std::sin(heading)});
  }
  return p;
}

std::vector<std::string> failures(const nurbs_verify::RecordedRun& r) { return nurbs_verify::recorded_failures(r); }

bool has_fault(const nurbs_verify::RecordedRun& r, const std::string& part) {
  const auto all = failures(r);
  return std::any_of(all.begin(), all.end(), [&](const std::string& f) { return f.find(part) != std::string::npos; });
}

nurbs_verify::RecordedRun verify(const nurbs_io::Toolpath& program, const nurbs_io::PositionStream& stream) {
  nurbs_verify::RecordedSettings settings;
  settings.coverage_gap_mm = 0.1;
  return nurbs_verify::verify_recorded(program, stream, settings, 2);
}

// Blends 4 um deep at corners of 30, 90 and 150 degrees under G64 P0.01: each corner reports
// 4 um to 1e-9 mm however the stream tags its lines (correctly, not at all, one move in three
// as LinuxCNC's merged runs, a move late); every sample is on the path, nothing fails.
TEST(StreamMatch, BlendsOfKnownDepthReportItAtEachCornerWhateverTheLineTags) {
  const auto p = three_corners();
  const auto program = program_of(p, "G64 P0.01");
  ASSERT_EQ(program.segments.size(), 4u);
  for (Tags t : {Tags::kCorrect, Tags::kNone, Tags::kOneMoveInThree, Tags::kLagOneMove}) {
    const auto stream = blended(p, 4e-3, 0.01, t);
    const auto r = verify(program, stream);
    EXPECT_TRUE(failures(r).empty()) << static_cast<int>(t) << ": " << failures(r).front();
    EXPECT_EQ(r.match.on_path, stream.samples.size()) << static_cast<int>(t);
    ASSERT_EQ(r.program.corners.size(), 3u) << static_cast<int>(t);
    const double turns[] = {30, 90, 150};
    for (std::size_t c = 0; c < 3; ++c) {
      EXPECT_NEAR(r.program.corners[c].turn_deg, turns[c], 1e-9);
      EXPECT_NEAR(r.program.corners[c].deviation_mm, 4e-3, 1e-9) << "corner " << c << ", tags " << static_cast<int>(t);
      EXPECT_EQ(r.program.corners[c].line, c + 3);
    }
    EXPECT_NEAR(r.contour_max_mm, 4e-3, 1e-9);
    ASSERT_EQ(r.segments.size(), 4u);
    ASSERT_EQ(r.program.passes.size(), 1u);
  }
}

// The same blends 12 um deep fail each corner over P0.01 naming its line and ratio; under G64
// without P, blends 1.5 mm deep (LinuxCNC's on tort.ngc) are reported with their figure, not failed.
TEST(StreamMatch, ABlendOverPFailsNamingItsLineAndOneWithoutPIsReportedOnly) {
  const auto p = three_corners();
  const auto over = verify(program_of(p, "G64 P0.01"), blended(p, 12e-3, 0.01, Tags::kCorrect));
  for (std::size_t line : {3u, 4u, 5u})
    EXPECT_TRUE(has_fault(over, "line " + std::to_string(line) + ": the blend at its end"))
        << line << ": " << failures(over).back();
  EXPECT_TRUE(has_fault(over, "lies 0.012 mm off the path, over its tolerance 0.01 mm (G64 P; ratio 1.200)"));
  const auto wide = three_corners(30);  // room for the blends: 12 mm of a leg at 30 degrees
  const auto free = verify(program_of(wide, "G64"), blended(wide, 1.5, 0.01, Tags::kCorrect));
  EXPECT_TRUE(failures(free).empty()) << failures(free).front();
  ASSERT_EQ(free.program.corners.size(), 3u);
  for (const auto& c : free.program.corners) {
    EXPECT_NEAR(c.deviation_mm, 1.5, 1e-9);
    EXPECT_FALSE(c.tolerance_mm);
  }
}

// A blend within P that reaches farther along the moves than LinuxCNC's own would (95 um deep
// under P0.1 at 90 degrees: 0.32 mm of each leg against its 0.24) kept its promise: no failure.
TEST(StreamMatch, ABlendWithinPReachingFartherThanLinuxcncsKeptItsPromise) {
  const std::vector<Point> p{{0, 0}, {10, 0}, {10, 10}};
  const auto r = verify(program_of(p, "G64 P0.1"), blended(p, 0.095, 0.01, Tags::kCorrect));
  EXPECT_TRUE(failures(r).empty()) << failures(r).front();
  ASSERT_EQ(r.program.corners.size(), 1u);
  EXPECT_NEAR(r.program.corners[0].deviation_mm, 0.095, 1e-9);
}

// A stream 3 um outside a 10^4-move polygon (a 100 mm circle's chords) reports 3 um: every
// sample, the headline, each move's run and the trace's figure are one computation.
TEST(StreamMatch, AStream3UmBesideA10000MovePolylineReports3Um) {
  const int n = 10000;
  const double radius = 100, d = 3e-3;
  std::vector<Point> p;
  for (int i = 0; i <= n; ++i) p.push_back({radius * std::cos(2 * kPi * i / n), radius * std::sin(2 * kPi * i / n)});
  const auto program = program_of(p, "G64 P0.01", 3000);  // 0.05 mm a period: a chord in 1.3
  ASSERT_EQ(program.segments.size(), static_cast<std::size_t>(n));
  nurbs_io::PositionStream stream;
  stream.path = "beside.csv";
  stream.period_s = 1e-3;
  for (int i = 0; i < n; ++i)  // three samples inside each chord, moved outwards along its normal
    for (int j = 1; j <= 3; ++j) {
      const Point &a = p[static_cast<std::size_t>(i)], &b = p[static_cast<std::size_t>(i) + 1];
      const double lx = b[0] - a[0], ly = b[1] - a[1], len = std::hypot(lx, ly);
      stream.samples.push_back({a[0] + lx * j / 4 + d * ly / len, a[1] + ly * j / 4 - d * lx / len, 0, {}, {}});
    }
  const auto r = verify(program, stream);
  EXPECT_EQ(r.match.on_path, stream.samples.size());
  EXPECT_NEAR(r.contour_max_mm, d, 1e-12);
  double least = INFINITY, runs_max = 0;
  for (const auto& m : r.match.samples) least = std::min(least, m.distance.lo);
  for (const auto& s : r.segments) runs_max = std::max(runs_max, s.run.metrics.contour_error_max_mm);
  EXPECT_NEAR(least, d, 1e-12);
  EXPECT_EQ(runs_max, r.contour_max_mm);
  EXPECT_EQ(r.segments.size(), static_cast<std::size_t>(n));
  // The stream starts and ends a quarter chord in: within the coverage allowed.
  EXPECT_TRUE(failures(r).empty()) << failures(r).front();
}

/// A stream along G1 X100 at 0.01 mm a period, with `edit` applied to its samples.
template <class Edit>
nurbs_verify::RecordedRun long_line(const Edit& edit) {
  const auto program = nurbs_io::parse_gcode("G21 G90 G64 P0.01 F600\nG1 X100\n", "line.ngc");
  nurbs_io::PositionStream s;
  s.path = "line.csv";
  s.period_s = 1e-3;
  for (int i = 0; i <= 10000; ++i) s.samples.push_back({i * 0.01, 0, 0, std::nullopt, 2});
  edit(s.samples);
  s.has_line = true;
  return verify(program, s);
}

// A stream that runs back, jumps 10 mm ahead, or leaves the path by 1 mm in the middle of a
// long move names the sample and the distance, and fails.
TEST(StreamMatch, AStreamThatRunsBackJumpsOrLeavesThePathFailsNamingTheSample) {
  const auto clean = long_line([](auto&) {});
  EXPECT_TRUE(failures(clean).empty()) << failures(clean).front();
  const auto back = long_line([](auto& s) {  // from x = 50 back to 40 and on again: 1,000 samples back
    for (std::size_t k = 5001; k < s.size(); ++k) s[k].x = k <= 6000 ? 50 - (k - 5000) * 0.01 : (k - 2000) * 0.01;
    s.resize(9000);
    s.push_back({100, 0, 0, std::nullopt, 2});
  });
  EXPECT_TRUE(has_fault(back,
                        "samples 5002-7000: the stream runs back along the path (move 1 (line 2)): up to 10 mm "
                        "behind the stream's progress, at sample 6001"))
      << failures(back).front();
  const auto jump = long_line([](auto& s) {
    for (std::size_t k = 3001; k < s.size(); ++k) s[k].x = std::min(100.0, s[k].x + 10);
  });
  EXPECT_TRUE(has_fault(jump, "sample 3002: the stream jumps 10.01 mm in one period")) << failures(jump).front();
  const auto leaves = long_line([](auto& s) {
    for (std::size_t k = 4000; k <= 4100; ++k) s[k].y = 1;
  });
  EXPECT_TRUE(has_fault(leaves,
                        "samples 4001-4101: the stream leaves the path in the middle of a pass (move 1 (line "
                        "2)): up to 1 mm off it"))
      << failures(leaves).front();
  EXPECT_EQ(leaves.match.off_path, 101u);
  // Off by 50 um, within kOffPathMm but over G64 P0.01: the same samples, over the move's tolerance.
  const auto over = long_line([](auto& s) {
    for (std::size_t k = 4000; k <= 4100; ++k) s[k].y = 0.05;
  });
  EXPECT_TRUE(has_fault(over,
                        "samples 4001-4101: the stream lies up to 0.05 mm off the path, over move 1 (line 2)'s "
                        "tolerance 0.01 mm"))
      << (failures(over).empty() ? "" : failures(over).front());
}

// A stream that leaves a zigzag of 20,000 moves 0.05 mm long and runs on 0.5 mm beside it: each
// off sample's window holds 4,096 moves, each nearer than the last, and every one was a foot
// search (18 s for 49,000 samples). Nearest box first, a sample needs a few; the verdict names
// the same excursion.
TEST(StreamMatch, AStreamFarOffItsPassFindsEachFootAmongFewMoves) {
  std::vector<Point> p;
  for (int i = 0; i <= 20000; ++i) p.push_back({i * 0.05, (i % 2) * 0.05});
  const auto program = program_of(p, "G64 P0.01", 1200);
  nurbs_io::PositionStream s;
  s.path = "beside.csv";
  s.period_s = 1e-3;
  for (int k = 0; k < 5000; ++k) {  // 0.02 mm a period along the zigzag, 0.5 mm above it from sample 1001
    const double at = k * 0.02 / std::hypot(0.05, 0.05);
    const int i = static_cast<int>(at);
    const double f = at - i, y0 = (i % 2) * 0.05, y1 = ((i + 1) % 2) * 0.05;
    s.samples.push_back({(i + f) * 0.05, y0 + (y1 - y0) * f + (k > 1000 ? 0.5 : 0), 0, {}, {}});
  }
  const auto r = verify(program, s);
  EXPECT_EQ(r.match.off_path, 3999u);
  EXPECT_TRUE(has_fault(r, "samples 1002-5000: the stream leaves the path in the middle of a pass"))
      << failures(r).front();
  EXPECT_LT(r.match.feet, 40 * s.samples.size());  // was 4,096 a sample off the path
}

// A program's path as the matcher sees it: an arc's NURBS parameter from its angle (the pieces'
// stereographic parameter) names the same point as the closed form.
TEST(StreamMatch, AnArcsParameterFromItsAngleIsItsNurbsPoint) {
  const auto program =
      nurbs_io::parse_gcode("G21 G90 G17 F600\nG0 X10 Y0\nG3 X-7 Y7.1414284285428499 I-10 J0\n", "arc.ngc");
  ASSERT_EQ(program.segments.size(), 1u);
  const nurbs_verify::StreamPath path(program, nurbs_verify::ReferenceTier::kCertified);
  ASSERT_EQ(path.moves()[0].geometry, nurbs_verify::MoveGeometry::kArc);
  for (double f : {0.0, 0.1, 0.25, 0.5, 0.77, 1.0}) {
    const auto q = path.point(0, f);
    const auto at = path.reference(0).point(nurbs_verify::Real(path.arc_u(0, f)));
    EXPECT_NEAR(at.x.convert_to<double>(), q[0], 1e-12) << f;
    EXPECT_NEAR(at.y.convert_to<double>(), q[1], 1e-12) << f;
    const auto foot = path.foot(0, q, NAN);
    EXPECT_NEAR(foot.fraction, f, 1e-12) << f;
    EXPECT_LT(foot.distance.hi, 1e-12);
  }
}

}  // namespace

namespace {

// An arc's steps in the circle's closed form (arc_step) are the certified tier's steps on the
// arc's NURBS (its rational quadratic pieces) to 1e-12 mm: the arc and the chord error against
// the samples' segment, for a stream 3 um outside and inside a 270 degree arc.
TEST(StreamMatch, AnArcsClosedFormStepsAreTheCertifiedNurbsSteps) {
  const auto program = nurbs_io::parse_gcode("G21 G90 G17 F600\nG0 X10 Y0\nG3 X0 Y-10 I-10 J0\n", "arc270.ngc");
  const nurbs_verify::StreamPath path(program, nurbs_verify::ReferenceTier::kCertified);
  ASSERT_EQ(path.moves()[0].geometry, nurbs_verify::MoveGeometry::kArc);
  const auto cert = nurbs_verify::make_certified(program.segments[0].data);
  for (double offset : {3e-3, -3e-3}) {
    double worst_arc = 0, worst_chord = 0;
    for (int k = 0; k < 200; ++k) {
      const double fa = k / 200.0, fb = (k + 1.7) / 200.0;  // steps longer than the samples' spacing
      auto A = path.point(0, fa), B = path.point(0, std::min(1.0, fb));
      for (auto* p : {&A, &B}) {
        const double r = std::hypot((*p)[0], (*p)[1]);
        (*p)[0] *= (r + offset) / r, (*p)[1] *= (r + offset) / r;
      }
      const auto a = path.foot(0, A, NAN), b = path.foot(0, B, NAN);
      const auto closed = nurbs_verify::arc_step(path.moves()[0].arc, a.fraction, b.fraction, A, B);
      const auto nurbs = nurbs_verify::certified_sample_step_widened(cert, a.u, b.u, A, B);
      ASSERT_LE(closed.chord_mm.hi - closed.chord_mm.lo, 1e-12) << k;
      worst_arc = std::max(worst_arc, std::abs(closed.arc_mm.hi - nurbs.arc_mm.hi));
      worst_chord = std::max(worst_chord, std::abs(closed.chord_mm.hi - nurbs.chord_mm.hi));
    }
    EXPECT_LT(worst_arc, 1e-12) << offset;
    EXPECT_LT(worst_chord, 1e-12) << offset;
  }
}

}  // namespace

namespace {

// A stream along the segment a -> b, `n` samples (b itself last), each tagged `line`.
void run_along(nurbs_io::PositionStream& s, const std::array<double, 3>& a, const std::array<double, 3>& b, int n,
               long line) {
  for (int j = 1; j <= n; ++j) {
    const double t = static_cast<double>(j) / n;
    s.samples.push_back(
        {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2]), std::nullopt, line});
  }
}

}  // namespace

// LinuxCNC's tort.ngc: a 7.2 mm G1 between two rapids, shorter than its start's allowance (the
// rapid's blend reach), was entered and then, still "entering" at its end, taken back as a rapid
// passing by: "no sample ran it", though 484 samples tagged with its line ran it. The stream's own
// tags now say it ran the pass.
TEST(StreamMatch, AShortPassBetweenRapidsThatTheStreamTagsIsRun) {
  const auto program = nurbs_io::parse_gcode(
      "G21 G90\nG0 X0 Y0 Z20\nG1 F900 X10.5 Y10.5 Z15.5\nG0 X15 Y7 Z13\nG1 F900 X19.5 Y4.5 Z8\nG0 X22.5 Y6 Z5\n"
      "G1 F900 X25 Y6 Z5\n",
      "short.ngc");
  nurbs_io::PositionStream s;
  s.path = "short.csv";
  s.period_s = 1e-3;
  s.has_line = true;
  s.samples.push_back({0, 0, 20, std::nullopt, 2L});
  run_along(s, {0, 0, 20}, {10.5, 10.5, 15.5}, 1060, 3);  // 15.5 mm at 15 mm/s
  run_along(s, {10.5, 10.5, 15.5}, {15, 7, 13}, 31, 4);   // a rapid, 21 degrees off the G1 after it
  run_along(s, {15, 7, 13}, {19.5, 4.5, 8}, 480, 5);      // 7.2 mm at 15 mm/s
  run_along(s, {19.5, 4.5, 8}, {22.5, 6, 5}, 30, 6);      // a rapid
  run_along(s, {22.5, 6, 5}, {25, 6, 5}, 170, 7);         // 2.5 mm at 15 mm/s
  const auto r = verify(program, s);
  EXPECT_FALSE(has_fault(r, "no sample ran it")) << failures(r).front();
  ASSERT_EQ(r.match.passes.size(), 3u);
  EXPECT_TRUE(r.match.passes[1].first_sample.has_value());
}
