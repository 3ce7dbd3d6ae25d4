// A recorded stream measured against the reference, on streams whose truth is known.
#include "nurbs_verify/recorded.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "nurbs_verify/measurement.hpp"
#include "nurbs_verify/program_figures.hpp"
#include "nurbs_verify/run_output.hpp"
#include "test_support.hpp"

namespace {

nurbs_io::StreamSample sample(double x, double y, double z, std::optional<long> line = std::nullopt) {
  return {x, y, z, std::nullopt, line};
}

nurbs_io::StreamSample sample(const nurbs_verify::RealVec3& p) {
  return sample(p.x.convert_to<double>(), p.y.convert_to<double>(), p.z.convert_to<double>());
}

nurbs_verify::RunConfig chord_limited(double feed_mm_s) {
  nurbs_verify::RunConfig cfg;
  cfg.source = nurbs_verify::CoreSource{nurbs::Variant::kChordLimited};
  cfg.feed_mm_s = feed_mm_s;
  cfg.period_s = 1e-3;
  cfg.chord_tol_mm = 1e-3;
  return cfg;
}

/// The suite's own chord-limited run on `loaded` as a stream: C(u_begin), then each commanded
/// position (the first `periods` of them, all when 0).
struct OwnRunAsStream {
  OwnRunAsStream(nurbs_io::LoadedCurve curve, std::size_t periods_kept, double feed_mm_s = 100)
      : loaded(std::move(curve)), ref(nurbs_verify::make_reference(loaded.data)), cfg(chord_limited(feed_mm_s)) {
    periods = nurbs_verify::run_core(loaded, cfg);
    if (periods_kept) periods.resize(periods_kept);
    samples.push_back(sample(ref.point(ref.u_begin())));
    for (const auto& p : periods) samples.push_back(sample(p.position.x, p.position.y, p.position.z));
  }
  nurbs_verify::VerifiedRun internal() const { return nurbs_verify::verify_periods(loaded, ref, cfg, periods, 2); }
  nurbs_io::PositionStream stream() const {
    nurbs_io::PositionStream s;
    s.path = "own-run.csv";
    s.samples = samples;
    s.period_s = cfg.period_s;
    return s;
  }
  nurbs_io::Toolpath program() const { return {"own.json", nurbs_io::ToolpathFormat::kJson, {loaded}}; }
  nurbs_verify::RecordedRun verify() const {
    return nurbs_verify::verify_recorded(program(), stream(), {cfg.feed_mm_s, cfg.chord_tol_mm, 0, 0, std::nullopt}, 2);
  }
  nurbs_io::LoadedCurve loaded;
  nurbs_verify::ReferenceCurve ref;
  nurbs_verify::RunConfig cfg;
  std::vector<nurbs_verify::CommandedPeriod> periods;
  std::vector<nurbs_io::StreamSample> samples;
};

/// Sample k's contour error: its distance to the path, the enclosure's upper end.
double contour(const nurbs_verify::RecordedRun& r, std::size_t k) { return r.match.samples[k].distance.hi; }

bool has_fault(const nurbs_verify::RecordedRun& r, const std::string& part) {
  const auto all = nurbs_verify::recorded_failures(r);
  return std::any_of(all.begin(), all.end(), [&](const std::string& f) { return f.find(part) != std::string::npos; });
}

TEST(Recorded, TheSuitesOwnRunAsAStreamMeasuresAsTheInternalRun) {
  const OwnRunAsStream own(test_support::bundled("butterfly"), 300);
  const auto r = own.verify();
  ASSERT_EQ(r.segments.size(), 1u);
  const auto& seg = r.segments[0];
  const auto internal = own.internal();
  ASSERT_EQ(seg.run.measures.size(), internal.measures.size());
  double worst_arc = 0, worst_chord = 0, worst_contour = 0;
  for (std::size_t k = 0; k < seg.run.measures.size(); ++k) {
    worst_arc = std::max(worst_arc, std::abs(seg.run.measures[k].arc_mm - internal.measures[k].arc_mm));
    worst_chord = std::max(worst_chord, std::abs(seg.run.measures[k].chord_mm - internal.measures[k].chord_mm));
    worst_contour = std::max(worst_contour, contour(r, k + 1));
    ASSERT_GT(seg.run.measures[k].arc_mm, 0) << "period " << k;
  }
  EXPECT_EQ(seg.run.metrics.contour_error_max_mm, seg.contour_max_mm);
  EXPECT_LT(worst_arc, 1e-12);
  EXPECT_LT(worst_chord, 1e-12);
  EXPECT_LT(worst_contour, 1e-12);  // the commanded positions are C(u) rounded to double
  EXPECT_GT(internal.metrics.chord_error_max_mm, 1e-4) << "a run with chord errors to compare";
}

TEST(Recorded, ThePaperCurveClosedAsItIsVerifiesWholeToTheInternalRunsErrorsAndFeeds) {
  // The paper's curve starts and ends at one point: the first sample's foot is u_begin, the last u_end.
  const OwnRunAsStream own(test_support::bundled("paper-table1"), 0);
  const auto internal = own.internal();
  const auto r = own.verify();
  ASSERT_EQ(r.segments.size(), 1u);
  const auto& seg = r.segments[0];
  EXPECT_TRUE(nurbs_verify::recorded_failures(r).empty()) << nurbs_verify::recorded_failures(r).front();
  EXPECT_EQ(seg.first, 0u);
  EXPECT_EQ(seg.last, own.samples.size() - 1);
  EXPECT_EQ(r.samples_outside, 0u);
  EXPECT_EQ(r.match.samples.front().u, own.ref.u_begin().convert_to<double>());
  EXPECT_NEAR(r.match.samples.back().u, own.ref.u_end().convert_to<double>(), 1e-12);
  ASSERT_EQ(seg.run.measures.size(), internal.measures.size());
  for (std::size_t k = 0; k < internal.measures.size(); ++k) {
    ASSERT_NEAR(seg.run.measures[k].chord_mm, internal.measures[k].chord_mm, 1e-12) << "step " << k;
    ASSERT_NEAR(seg.run.measures[k].arc_mm / 1e-3, internal.measures[k].arc_mm / 1e-3, 1e-9) << "feed, step " << k;
  }
  EXPECT_NEAR(seg.run.metrics.chord_error_max_mm, internal.metrics.chord_error_max_mm, 1e-12);
  EXPECT_EQ(seg.run.metrics.steps_over_tol, internal.metrics.steps_over_tol);
  EXPECT_NEAR(seg.run.metrics.execution_rate, 1.0, 1e-12);
  EXPECT_LT(seg.contour_max_mm, 1e-12);
}

TEST(Recorded, UnderAMaximumAccelerationTheTimeIsSetAgainstItsBounds) {
  const OwnRunAsStream own(test_support::bundled("paper-table1"), 0);
  const auto with = [&](double jerk) {
    return nurbs_verify::verify_recorded(own.program(), own.stream(), {100.0, 1e-3, 2000, jerk, std::nullopt}, 2)
        .segments.at(0)
        .run.metrics;
  };
  const auto a = with(0), aj = with(50000);
  // From rest to rest under 2,000 mm/s^2: slower than the run, which starts at full feed (0.533 s).
  EXPECT_GT(a.time_bound_s, a.duration_s);
  EXPECT_EQ(a.time_bound_jerk_s, 0);  // no J_max, no jerk-limited bound
  EXPECT_EQ(aj.time_bound_s, a.time_bound_s);
  EXPECT_GT(aj.time_bound_jerk_s, aj.time_bound_s);  // a jerk limit only adds time
}

TEST(Recorded, ACirclesSamplesDisplacedRadiallyReportTheirDisplacementAsContourError) {
  const auto circle = test_support::bundled("circle-r10");
  const auto ref = nurbs_verify::make_reference(circle.data);
  const auto centre = ref.point((ref.u_begin() + ref.u_end()) / 2);  // opposite the start: centre = mid
  const auto start = ref.point(ref.u_begin());
  const double cx = (start.x + centre.x).convert_to<double>() / 2, cy = (start.y + centre.y).convert_to<double>() / 2;
  const double r = 10, d = 3e-3;
  std::vector<nurbs_io::StreamSample> samples;
  for (int i = 0; i <= 400; ++i) {
    const double a =
        std::atan2(start.y.convert_to<double>() - cy, start.x.convert_to<double>() - cx) + 2 * M_PI * i / 400.0 * 0.999;
    samples.push_back(sample(cx + (r + d) * std::cos(a), cy + (r + d) * std::sin(a), 0));
  }
  nurbs_io::PositionStream stream;
  stream.path = "circle.csv";
  stream.samples = samples;
  stream.period_s = 1e-3;
  const nurbs_io::Toolpath program{"circle.json", nurbs_io::ToolpathFormat::kJson, {circle}};
  const auto recorded = nurbs_verify::verify_recorded(program, stream, {100.0, std::nullopt, 0, 0, 1.0}, 2);
  ASSERT_EQ(recorded.segments.size(), 1u);
  const auto& seg = recorded.segments[0];
  ASSERT_EQ(seg.first, 0u);
  ASSERT_EQ(seg.last, samples.size() - 1);
  for (std::size_t i = 0; i < samples.size(); ++i) ASSERT_NEAR(contour(recorded, i), d, 1e-12) << "sample " << i;
  EXPECT_NEAR(seg.run.metrics.contour_error_rms_mm, d, 1e-12);
}

TEST(Recorded, ADroppedSampleShowsAsTheFeedSpikeOfItsStep) {
  OwnRunAsStream own(test_support::bundled("butterfly"), 300);
  const auto internal = own.internal();
  own.samples.erase(own.samples.begin() + 200);
  const auto r = own.verify();
  ASSERT_EQ(r.segments.size(), 1u);
  const auto& steps = r.segments[0].run.measures;
  // Step 199 now spans periods 199 and 200 of the run: twice the arc, the feed doubled.
  EXPECT_NEAR(steps[199].arc_mm, internal.measures[199].arc_mm + internal.measures[200].arc_mm, 1e-12);
  EXPECT_NEAR(steps[200].arc_mm, internal.measures[201].arc_mm, 1e-12);
  EXPECT_GT(r.segments[0].run.metrics.actual_feed_max_mm_s, 1.9 * own.cfg.feed_mm_s);
  EXPECT_GT(r.segments[0].run.metrics.feed_fluctuation_max, 0.9);
}

TEST(Recorded, AStreamThatStopsAt60PercentFailsWithItsCoverage) {
  const OwnRunAsStream whole(test_support::bundled("butterfly"), 0);
  OwnRunAsStream own(test_support::bundled("butterfly"), whole.periods.size() * 6 / 10);
  const auto r = own.verify();
  ASSERT_EQ(r.segments.size(), 1u);
  EXPECT_NEAR(r.segments[0].run.metrics.execution_rate, 0.6, 0.02);
  EXPECT_TRUE(has_fault(r, "the stream stops")) << "failures: " << nurbs_verify::recorded_failures(r).size();
  EXPECT_TRUE(has_fault(r, "before its end, at sample " + std::to_string(own.samples.size())));
  EXPECT_TRUE(has_fault(r, "the stream ends there"));
}

// Without a trace the steps are measured a chunk at a time and folded, not kept: the same
// metrics bit for bit as the kept run's, across chunk boundaries, and no records.
TEST(Recorded, StepsFoldedAChunkAtATimeGiveTheKeptRunsMetricsBitForBit) {
  const OwnRunAsStream own(test_support::bundled("butterfly"), 2500);
  const auto kept = own.verify();
  nurbs_verify::RecordedSettings folded_settings{own.cfg.feed_mm_s, own.cfg.chord_tol_mm, 0, 0, std::nullopt};
  folded_settings.keep_records = false;
  folded_settings.record_chunk = 999;  // 3 chunks and a part
  const auto folded = nurbs_verify::verify_recorded(own.program(), own.stream(), folded_settings, 2);
  ASSERT_EQ(kept.segments.size(), 1u);
  ASSERT_EQ(folded.segments.size(), 1u);
  const auto& a = kept.segments[0].run;
  const auto& b = folded.segments[0].run;
  EXPECT_TRUE(b.measures.empty() && b.periods.empty());
  EXPECT_EQ(a.measures.size(), 2500u);
  EXPECT_EQ(nurbs_verify::run_to_json(a).dump(), nurbs_verify::run_to_json(b).dump());
  EXPECT_EQ(nurbs_verify::recorded_failures(kept), nurbs_verify::recorded_failures(folded));
}

// One sample 1.4e6 mm off the curve in the middle of the pass is named with its distance; the
// stream goes on matched after it, and every other sample stays on the path.
TEST(Recorded, AGlitchOfOneSampleIsNamedWithItsDistance) {
  OwnRunAsStream own(test_support::bundled("butterfly"), 300);
  own.samples[150].x += 1.4e6;
  const auto r = own.verify();
  EXPECT_TRUE(has_fault(
      r, "sample 151: the stream leaves the path in the middle of a pass (move 1): up to 1.39996e+06 mm off it"))
      << nurbs_verify::recorded_failures(r).front();
  EXPECT_EQ(r.match.off_path, 1u);
  EXPECT_EQ(r.match.on_path, own.samples.size() - 1);
}

// Run backwards, a closed curve (entered at its start, which is its end) runs back along the
// path from its second sample on; an open one too where its ends lie near, else it is entered
// only at its last sample, its start, and stops there at once: each fails, never exit 0.
TEST(Recorded, AReversedStreamIsRefusedAsRunningTheCurveBackwards) {
  for (const char* name : {"butterfly", "paper-table1"}) {  // open, and closed
    OwnRunAsStream own(test_support::bundled(name), 0);
    std::reverse(own.samples.begin(), own.samples.end());
    const auto r = own.verify();
    const bool closed = std::string(name) == "paper-table1";
    EXPECT_TRUE(has_fault(r, "runs back along the path") || has_fault(r, "the stream stops")) << name;
    if (closed) EXPECT_TRUE(has_fault(r, "runs back along the path")) << name;
    if (closed) EXPECT_GT(r.match.on_path, own.samples.size() * 9 / 10) << name;
  }
}

/// data/toolpaths/two-lobes-g52.ngc run by the suite: G0 to the start (samples off both lobes),
/// then each lobe's chord-limited run; program lines on every sample when `lines`.
nurbs_io::PositionStream two_lobes_stream(const nurbs_io::Toolpath& program, bool lines, std::size_t& approach) {
  nurbs_io::PositionStream s;
  s.path = "two-lobes.csv";
  s.period_s = 1e-3;
  for (int i = 0; i <= 20; ++i) s.samples.push_back(sample(-20 + i, -5 + 0.25 * i, 0, lines ? 4 : 0));  // G0
  approach = s.samples.size();
  for (const auto& seg : program.segments) {
    const auto periods = nurbs_verify::run_core(seg, chord_limited(100));
    for (const auto& p : periods)
      s.samples.push_back(sample(p.position.x, p.position.y, p.position.z,
                                 lines ? std::optional<long>(static_cast<long>(seg.first_line)) : std::nullopt));
  }
  for (auto& q : s.samples)
    if (!lines) q.line.reset();
  s.has_line = lines;
  return s;
}

TEST(Recorded, AProgramWithAG0ApproachAndTwoNurbsBlocksMatchesBoth) {
  const auto program = nurbs_io::load_toolpath(test_support::data_path("toolpaths/two-lobes-g52.ngc"));
  ASSERT_EQ(program.segments.size(), 2u);
  EXPECT_EQ(program.segments[0].first_line, 6u);  // G5.2 ... G5.3
  EXPECT_EQ(program.segments[0].last_line, 9u);
  EXPECT_EQ(program.segments[1].first_line, 10u);
  ASSERT_TRUE(program.segments[1].feed_mm_s);
  EXPECT_DOUBLE_EQ(*program.segments[1].feed_mm_s, 5.0);  // F300 mm/min
  for (bool lines : {true, false}) {
    std::size_t approach = 0;
    const auto stream = two_lobes_stream(program, lines, approach);
    const auto r = nurbs_verify::verify_recorded(program, stream, {100.0, 1e-3, 0, 0, std::nullopt}, 2);
    ASSERT_EQ(r.segments.size(), 2u) << "by " << (lines ? "line" : "curve");
    EXPECT_TRUE(nurbs_verify::recorded_failures(r).empty()) << nurbs_verify::recorded_failures(r).front();
    // The approach ends at the first lobe's start (0, 0): its last sample is the lobe's first.
    EXPECT_EQ(r.samples_outside, approach - 1);
    EXPECT_EQ(r.segments[0].first, approach - 1);
    EXPECT_EQ(r.segments[1].first, r.segments[0].last + 1);
    EXPECT_EQ(r.segments[1].last, stream.samples.size() - 1);
    for (const auto& seg : r.segments) {
      EXPECT_LT(seg.contour_max_mm, 1e-12);
      EXPECT_LE(seg.run.metrics.chord_error_max_mm, 1e-3 * (1 + 1e-9));
    }
  }
}

}  // namespace

namespace {

// A stream that follows the butterfly 3 um off it (every sample moved along its period's
// normal, in the plane): the certified tier encloses the largest contour error, the 50-digit
// foot search's figure inside, at most 1e-12 mm wide, about 3 um.
TEST(Recorded, TheLargestContourErrorIsEnclosed) {
  OwnRunAsStream own(test_support::bundled("butterfly"), 2000);
  for (std::size_t k = 1; k < own.samples.size(); ++k) {
    const auto& p = own.periods[k - 1];
    const auto d = own.ref.derivatives(nurbs_verify::Real(p.u_end)).d1;
    const double tx = d.x.convert_to<double>(), ty = d.y.convert_to<double>(), n = std::hypot(tx, ty);
    own.samples[k].x -= 3e-3 * ty / n;
    own.samples[k].y += 3e-3 * tx / n;
  }
  const auto r = own.verify();
  ASSERT_EQ(r.segments.size(), 1u);
  const auto& m = r.segments[0].run.metrics;
  EXPECT_LE(m.contour_error_max_lo_mm, m.contour_error_max_mm);
  EXPECT_GE(m.contour_error_max_hi_mm, m.contour_error_max_mm);
  EXPECT_LE(m.contour_error_max_hi_mm - m.contour_error_max_lo_mm, 1e-12);
  EXPECT_NEAR(m.contour_error_max_mm, 3e-3, 1e-6);  // the curve bends away: a little less than 3 um
}

}  // namespace

namespace {

// A stream along G1 X10, then G1 Y10 at 10 mm/s that rounds the 90 degree corner with an arc
// tangent to both lines whose middle lies `cut` mm off both (a sample exactly there).
nurbs_io::PositionStream corner_stream(double cut) {
  const double r = cut / (1 - 1 / std::sqrt(2.0)), step = 0.01, pi = 3.14159265358979323846;
  nurbs_io::PositionStream s;
  s.path = "corner.csv";
  s.period_s = 1e-3;
  s.has_line = true;
  for (double x = 0; x < 10 - r; x += step) s.samples.push_back(sample(x, 0, 0, 2));
  const int n = 2 * static_cast<int>(std::ceil(r * pi / 2 / step / 2));  // even: a sample at the middle
  for (int i = 0; i <= n; ++i) {
    const double a = -pi / 2 + pi / 2 * i / n;  // about (10 - r, r), from (10 - r, 0) to (10, r)
    s.samples.push_back(sample(10 - r + r * std::cos(a), r + r * std::sin(a), 0, 2 * i <= n ? 2 : 3));
  }
  for (double y = r + step; y <= 10 + 1e-12; y += step) s.samples.push_back(sample(10, y, 0, 3));
  return s;
}

// Issue #37's corner test: a 90 degree corner cut by exactly d reports d and d / P, fails over P
// naming the line, and the axes' figures are held to their limits.
TEST(Recorded, ACornerCutByDReportsDAndItsRatioToTheBlendTolerance) {
  const auto program = nurbs_io::parse_gcode("G21 G90 G64 P0.01 F600\nG1 X10 Y0\nG1 X10 Y10\n", "corner.ngc");
  ASSERT_EQ(program.segments.size(), 2u);
  nurbs_verify::RecordedSettings settings{std::nullopt, std::nullopt, 0, 0, 1.0};
  for (double cut : {0.008, 0.015}) {
    const auto stream = corner_stream(cut);
    const auto r = nurbs_verify::verify_recorded(program, stream, settings, 2);
    ASSERT_EQ(r.segments.size(), 2u);
    ASSERT_EQ(r.program.corners.size(), 1u);
    const auto& c = r.program.corners[0];
    EXPECT_EQ(c.line, 2u);
    EXPECT_NEAR(c.turn_deg, 90, 1e-12);
    EXPECT_NEAR(c.deviation_mm, cut, 1e-12);
    EXPECT_NEAR(c.closest_mm, cut * std::sqrt(2.0), 1e-4);  // the corner point is sqrt(2) further, to the chords
    ASSERT_TRUE(c.tolerance_mm);
    EXPECT_DOUBLE_EQ(*c.tolerance_mm, 0.01);
    EXPECT_EQ(c.over, cut > 0.01);
    EXPECT_EQ(has_fault(r,
                        "line 2: the blend at its end (90 deg corner) lies 0.015 mm off the path, over its "
                        "tolerance 0.01 mm (G64 P; ratio 1.500), at sample "),
              cut > 0.01);
    // One pass of 20 mm less the cut at 10 mm/s: the stream's time is its samples', at most 2 s.
    ASSERT_EQ(r.program.passes.size(), 1u);
    EXPECT_LT(r.program.passes[0].bound_s, 2.0);
    EXPECT_GE(r.program.passes[0].time_s, r.program.passes[0].bound_s - 1e-3);
    EXPECT_NEAR(r.program.axes[0].velocity_max_mm_s, 10, 1e-6);
  }
  // The same stream against axis limits: the fillet's 100 / 0.027 mm/s^2 is over 2,000 on X.
  settings.axis_limits.accel_mm_s2 = {2000.0, 2000.0, 2000.0};
  settings.axis_limits.velocity_mm_s = {20.0, 20.0, 20.0};
  settings.axis_limits.source = "test";
  auto r = nurbs_verify::verify_recorded(program, corner_stream(0.008), settings, 2);
  EXPECT_GT(r.program.axes[0].accel_max_mm_s2, 2000);
  EXPECT_TRUE(has_fault(r, "axis X: acceleration ")) << (r.program.faults.empty() ? "" : r.program.faults[0]);
  EXPECT_TRUE(has_fault(r, "over its limit 2000 (test), at sample "));
  EXPECT_FALSE(has_fault(r, "velocity"));
  settings.axis_limits.accel_mm_s2 = {1e5, 1e5, 1e5};
  r = nurbs_verify::verify_recorded(program, corner_stream(0.008), settings, 2);
  EXPECT_TRUE(r.program.faults.empty()) << r.program.faults[0];
}

}  // namespace

namespace {

/// Two laps of the 10 mm square from (0, 0), its corners rounded by arcs of radius r (the start
/// and the end not), at 0.05 mm a period, every sample on program line 2.
nurbs_io::PositionStream two_rounded_laps(double r) {
  struct Piece {  // a line from (x, y) by (dx, dy), or a quarter turn about (x, y) from angle a0
    bool arc;
    double x, y, dx, dy, a0;
  };
  const double h = 1.5707963267948966;
  std::vector<Piece> pieces;
  for (int lap = 0; lap < 2; ++lap) {
    const double start = lap == 0 ? 0 : r;
    pieces.push_back({false, start, 0, 10 - r - start, 0, 0});
    pieces.push_back({true, 10 - r, r, 0, 0, -h});
    pieces.push_back({false, 10, r, 0, 10 - 2 * r, 0});
    pieces.push_back({true, 10 - r, 10 - r, 0, 0, 0});
    pieces.push_back({false, 10 - r, 10, -(10 - 2 * r), 0, 0});
    pieces.push_back({true, r, 10 - r, 0, 0, h});
    pieces.push_back({false, 0, 10 - r, 0, lap == 0 ? -(10 - 2 * r) : -(10 - r), 0});
    if (lap == 0) pieces.push_back({true, r, r, 0, 0, 2 * h});
  }
  const auto length = [&](const Piece& p) { return p.arc ? r * h : std::hypot(p.dx, p.dy); };
  nurbs_io::PositionStream stream;
  stream.path = "loop.csv";
  stream.period_s = 1e-3;
  stream.has_line = true;
  double total = 0;
  for (const auto& p : pieces) total += length(p);
  for (double s = 0;; s += 0.05) {
    double along = std::min(s, total);
    std::size_t i = 0;
    while (i + 1 < pieces.size() && along > length(pieces[i])) along -= length(pieces[i++]);
    const Piece& p = pieces[i];
    const double t = along / length(p);
    if (p.arc)
      stream.samples.push_back(sample(p.x + r * std::cos(p.a0 + h * t), p.y + r * std::sin(p.a0 + h * t), 0, 2));
    else
      stream.samples.push_back(sample(p.x + t * p.dx, p.y + t * p.dy, 0, 2));
    if (s >= total) break;
  }
  return stream;
}

// A loop's body is one program line that many moves share (rs274 numbers each move by it): two
// laps of a 10 mm square on line 2, the stream at F rounding each corner with an arc of 0.05 mm. Split by
// geometry, each move gets its own samples (the first lap's, not the second's), nothing fails,
// and the pass's time at F counts the samples two moves share once: within a period of its time.
TEST(Recorded, ALoopsMovesOnOneLineAreSplitByGeometry) {
  const std::string lap = "G1 X10 Y0\nG1 X10 Y10\nG1 X0 Y10\nG1 X0 Y0\n";
  auto program = nurbs_io::parse_gcode("G21 G90 G64 F3000\n" + lap + lap, "loop.ngc");
  ASSERT_EQ(program.segments.size(), 8u);
  for (auto& seg : program.segments) seg.first_line = seg.last_line = 2;
  const auto stream = two_rounded_laps(0.05);
  const auto r = nurbs_verify::verify_recorded(program, stream, {std::nullopt, std::nullopt, 0, 0, 0.1}, 2);
  const auto failures = nurbs_verify::recorded_failures(r);
  EXPECT_TRUE(failures.empty()) << failures.front();
  ASSERT_EQ(r.segments.size(), 8u);
  const double lap_samples = (stream.samples.size() - 1) / 2.0;
  for (std::size_t i = 0; i < 8; ++i) {  // a side's share of a lap, give or take the corners' arcs
    EXPECT_NEAR(static_cast<double>(r.segments[i].first), lap_samples * i / 4, 10) << i;
    EXPECT_NEAR(static_cast<double>(r.segments[i].last), lap_samples * (i + 1) / 4, 10) << i;
  }
  ASSERT_EQ(r.program.passes.size(), 1u);
  const auto& pass = r.program.passes[0];
  EXPECT_NEAR(pass.time_s, static_cast<double>(stream.samples.size() - 1) * 1e-3, 1e-9);
  EXPECT_LE(pass.bound_s, pass.time_s + 1e-9);
  EXPECT_GT(pass.bound_s, pass.time_s - 2e-3);
}

// Issue #37's helix: the reference evaluates it in closed form, so a stream 3 um outside a
// two-turn helix (R 10, 2 mm down) is 3 um from it to 1e-12 mm, not to the fit's bound; 3 um
// along the axis is 3 um cos(slope) away. The certified tier measures every foot and step
// (certified_helix.hpp), each enclosure holding the 50-digit tier's figure.
TEST(Recorded, AHelixStreamIsMeasuredAgainstTheHelixItself) {
  const auto program =
      nurbs_io::parse_gcode("G21 G17 G90 F3000\nG0 X10 Y0 Z0\nG3 X10 Y0 I-10 J0 Z-2 P2\n", "helix.ngc");
  ASSERT_EQ(program.segments.size(), 1u);
  ASSERT_EQ(program.segments[0].move, nurbs_io::MoveKind::kHelix);
  const auto& arc = *program.segments[0].arc;
  nurbs_io::PositionStream stream;
  stream.path = "helix.csv";
  stream.period_s = 1e-3;
  const double d = 3e-3;
  for (int i = 0; i <= 2600; ++i) {  // 2.6 s: the helix's 125.7 mm at F takes 2.514 s
    const auto p = arc.point_at(i / 2600.0);
    const double a = std::atan2(p.y, p.x);  // the centre is (0, 0)
    stream.samples.push_back(sample(p.x + d * std::cos(a), p.y + d * std::sin(a), p.z));
  }
  const auto r = nurbs_verify::verify_recorded(program, stream, {std::nullopt, std::nullopt, 0, 0, 0.1}, 2);
  ASSERT_EQ(r.segments.size(), 1u);
  const auto& seg = r.segments[0];
  EXPECT_NEAR(seg.contour_max_mm, d, 1e-12);
  double least = INFINITY;
  for (std::size_t k = seg.first; k <= seg.last; ++k) least = std::min(least, contour(r, k));
  EXPECT_NEAR(least, d, 1e-12);
  EXPECT_GT(program.segments[0].fit_distance_mm, 1e-9);  // what measuring the fit would have missed by
  // Every sample but the two beside its ends (their feet clamped there: not yet, no longer on it).
  EXPECT_EQ(seg.samples, stream.samples.size() - 2);
  EXPECT_EQ(seg.run.metrics.feet_by_fallback, 0u);
  EXPECT_EQ(seg.run.metrics.steps_by_fallback, 0u);
  EXPECT_FALSE(seg.run.metrics.arc_length_by_fallback);
  EXPECT_TRUE(nurbs_verify::recorded_failures(r).empty()) << nurbs_verify::recorded_failures(r).front();
  nurbs_verify::RecordedSettings fifty{std::nullopt, std::nullopt, 0, 0, 0.1};
  fifty.reference = nurbs_verify::ReferenceTier::kMp50;
  const auto mp = nurbs_verify::verify_recorded(program, stream, fifty, 2);
  ASSERT_EQ(mp.segments.size(), 1u);
  const auto holds = [](double lo, double hi, double v) { return lo - 1e-15 <= v && v <= hi + 1e-15; };
  for (std::size_t k = seg.first; k <= seg.last; ++k) {
    const auto& d = r.match.samples[k].distance;
    EXPECT_TRUE(holds(d.lo, d.hi, contour(mp, k))) << k;
    EXPECT_LE(d.hi - d.lo, 1e-12) << k;
  }
  const auto& ours = seg.run.measures;
  const auto& theirs = mp.segments[0].run.measures;
  ASSERT_EQ(ours.size(), theirs.size());
  ASSERT_GT(ours.size(), 2500u);
  for (std::size_t j = 0; j < ours.size(); ++j) {
    // Between feet the two searches place a rounding apart (1e-16 of the sweep: ~1e-14 mm of arc).
    EXPECT_NEAR(ours[j].arc_mm, theirs[j].arc_mm, 1e-13) << j;
    EXPECT_LE(ours[j].arc_hi_mm - ours[j].arc_lo_mm, 1e-12 * ours[j].arc_hi_mm) << j;
    EXPECT_TRUE(holds(ours[j].chord_lo_mm, ours[j].chord_mm, theirs[j].chord_mm)) << j;
    EXPECT_LE(ours[j].chord_mm - ours[j].chord_lo_mm, 1e-12) << j;
  }
  for (auto& q : stream.samples) {
    const double a = std::atan2(q.y, q.x), rr = std::hypot(q.x, q.y) - d;
    q.x = rr * std::cos(a), q.y = rr * std::sin(a), q.z += d;
  }
  const auto axial = nurbs_verify::verify_recorded(program, stream, {std::nullopt, std::nullopt, 0, 0, 0.1}, 2);
  ASSERT_EQ(axial.segments.size(), 1u);
  // tan(slope) = rise / length of the turns = 2 / (10 * 4 pi); the two ends are d off the end points.
  const double slope = std::atan(2 / (40 * M_PI));
  for (std::size_t k : {100u, 1300u, 2500u}) EXPECT_NEAR(contour(axial, k), d * std::cos(slope), 1e-12);
}

// A sample of 1e300 in a rapid (between the two feed moves, where no contour is judged) gives
// an axis an infinite jerk: a fault naming it, not a figure written as null under exit 0.
TEST(RecordedProgram, FiguresThatAreNotFiniteFail) {
  const auto program = nurbs_io::parse_gcode("G21 G90 F600\nG1 X10 Y0\nG0 X20 Y0\nG1 X30 Y0\n", "rapid.ngc");
  ASSERT_EQ(program.segments.size(), 2u);
  nurbs_io::PositionStream s;
  s.path = "rapid.csv";
  s.period_s = 1e-3;
  for (int i = 0; i <= 1000; ++i) s.samples.push_back(sample(i * 0.01, 0, 0));
  for (int i = 1; i < 10; ++i) s.samples.push_back(sample(i == 5 ? 1e300 : 10 + i, 0, 0));
  for (int i = 0; i <= 1000; ++i) s.samples.push_back(sample(20 + i * 0.01, 0, 0));
  const nurbs_verify::RecordedSettings settings{std::nullopt, std::nullopt, 0, 0, 1.0};
  const auto r = nurbs_verify::verify_recorded(program, s, settings, 2);
  EXPECT_TRUE(has_fault(r, "axis X: jerk at sample ")) << (r.program.faults.empty() ? "none" : r.program.faults[0]);
  EXPECT_TRUE(has_fault(r, "is inf: not a measurement"));
  s.samples[1005] = sample(15, 0, 0);  // the same stream without it: no such fault
  EXPECT_FALSE(has_fault(nurbs_verify::verify_recorded(program, s, settings, 2), "not a measurement"));
}

// --ini is read as every input is: a FIFO or a device is refused (a FIFO blocked for ever,
// /dev/zero filled 2 GB), one line naming it; a real INI is read.
TEST(RecordedProgram, AnIniThatIsNoRegularFileIsRefused) {
  for (const char* path : {"/dev/zero", "/dev/null", "/"}) {
    try {
      nurbs_verify::read_ini_axis_limits(path);
      ADD_FAILURE() << path << " was read";
    } catch (const nurbs_verify::AxisLimitsError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
    }
  }
  const std::string ini = ::testing::TempDir() + "limits.ini";
  std::ofstream(ini) << "[TRAJ]\nLINEAR_UNITS = mm\n[AXIS_X]\nMAX_VELOCITY = 50\nMAX_ACCELERATION = 500\n";
  const auto limits = nurbs_verify::read_ini_axis_limits(ini);
  ASSERT_TRUE(limits.accel_mm_s2[0]);
  EXPECT_EQ(*limits.accel_mm_s2[0], 500);
}

}  // namespace
