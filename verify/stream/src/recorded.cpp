#include "nurbs_verify/recorded.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <tuple>

#include "nurbs_verify/arc_length.hpp"
#include "nurbs_verify/certified_step.hpp"
#include "nurbs_verify/chord_error.hpp"
#include "parallel_for.hpp"

namespace nurbs_verify {

namespace {

using Point = std::array<double, 3>;

RealVec3 real(const nurbs_io::StreamSample& s) { return {Real(s.x), Real(s.y), Real(s.z)}; }
Point array(const nurbs_io::StreamSample& s) { return {s.x, s.y, s.z}; }

/// One step between two samples whose feet are known, in 50 digits: the period as the run
/// records it and its measures (arc signed by the feet's order, chord error against the samples' segment).
std::pair<CommandedPeriod, StepMeasure> fifty_digit_step(const ReferenceCurve& curve,
                                                         const nurbs_io::StreamSample& from,
                                                         const nurbs_io::StreamSample& to, double u_from, double u_to,
                                                         double feed_mm_s, double period_s) {
  const bool back = u_to < u_from;
  const Real lo(back ? u_to : u_from), hi(back ? u_from : u_to);
  const Real arc = arc_length(curve, lo, hi).length;
  StepMeasure m;
  m.arc_mm = (back ? -arc : arc).convert_to<double>();
  const ChordError chord = chord_error_to_segment(curve, lo, hi, real(back ? to : from), real(back ? from : to));
  m.chord_mm = chord.distance.convert_to<double>();
  m.chord_at_u = chord.at_u.convert_to<double>();
  const CurvatureMeasures c = curvature_measures(curve, lo, arc, feed_mm_s, period_s);
  m.chord_estimate_mm = c.chord_estimate_mm;
  m.normal_accel_mm_s2 = c.normal_accel_mm_s2;
  m.arc_lo_mm = m.arc_hi_mm = m.arc_mm;  // 50-digit figures: their own enclosures
  m.chord_lo_mm = m.chord_mm;
  return {CommandedPeriod{u_from, u_to, {to.x, to.y, to.z}, feed_mm_s}, m};
}

/// A step's measures from its enclosures, measured from the lower foot to the higher: the arc
/// signed by the step's direction (back: the stream's foot moved back), the chord error as is.
StepMeasure enclosed_step(const Enclosure& arc_mm, const Enclosure& chord_mm, bool back) {
  StepMeasure m;
  const double arc = arc_mm.lo + (arc_mm.hi - arc_mm.lo) / 2;
  m.arc_mm = back ? -arc : arc;
  m.arc_lo_mm = back ? -arc_mm.hi : arc_mm.lo;
  m.arc_hi_mm = back ? -arc_mm.lo : arc_mm.hi;
  m.chord_lo_mm = chord_mm.lo;
  m.chord_mm = chord_mm.hi;
  return m;
}

/// The same step by the certified tier between the feet: the arc and the chord error against the
/// samples' segment enclosed; a step it cannot narrow enough by the 50-digit tier.
/// The certified tier of a move that is no line nor planar arc: its NURBS, or a helix over its fit.
struct CertifiedMove {
  std::optional<CertifiedCurve> curve;
  std::optional<CertifiedHelix> helix;
  CertifiedSampleStep sample_step(double a, double b, const Point& A, const Point& B) const {
    return helix ? helix->sample_step(a, b, A, B) : certified_sample_step_widened(*curve, a, b, A, B);
  }
};

std::pair<CommandedPeriod, StepMeasure> certified_curve_step(const CertifiedMove& cert, const ReferenceCurve& curve,
                                                             const nurbs_io::StreamSample& from,
                                                             const nurbs_io::StreamSample& to, double u_from,
                                                             double u_to, double feed_mm_s, double period_s) {
  const bool back = u_to < u_from;
  const CertifiedSampleStep c =
      cert.sample_step(back ? u_to : u_from, back ? u_from : u_to, array(back ? to : from), array(back ? from : to));
  if (!decides_length(c.arc_mm) || !decides_error(c.chord_mm, c.error_width_mm)) {
    auto fallback = fifty_digit_step(curve, from, to, u_from, u_to, feed_mm_s, period_s);
    fallback.second.by_fallback = true;
    return fallback;
  }
  StepMeasure m = enclosed_step(c.arc_mm, c.chord_mm, back);
  m.by_wide = c.precision == IntervalPrecision::kWide;
  const double arc = std::abs(m.arc_mm);
  m.chord_at_u = c.chord_at_u;
  const CurvatureMeasures k = curvature_measures(c.speed, c.bend, arc, feed_mm_s, period_s);
  m.chord_estimate_mm = k.chord_estimate_mm;
  m.normal_accel_mm_s2 = k.normal_accel_mm_s2;
  return {CommandedPeriod{u_from, u_to, {to.x, to.y, to.z}, feed_mm_s}, m};
}

/// A step on a line, in closed form (path_distance.hpp): no curvature, no estimate.
std::pair<CommandedPeriod, StepMeasure> line_move_step(const PathMove& move, const nurbs_io::StreamSample& from,
                                                       const nurbs_io::StreamSample& to, const SampleMatch& a,
                                                       const SampleMatch& b, double feed_mm_s) {
  const bool back = b.fraction < a.fraction;
  const LineStep l = line_step(move.start, move.end, back ? b.fraction : a.fraction, back ? a.fraction : b.fraction,
                               array(back ? to : from), array(back ? from : to));
  StepMeasure m = enclosed_step(l.arc_mm, l.chord_mm, back);
  m.chord_at_u = move.u_begin + l.chord_at_fraction * (move.u_end - move.u_begin);
  return {CommandedPeriod{a.u, b.u, {to.x, to.y, to.z}, feed_mm_s}, m};
}

/// Whether a sample lies in an arc's plane (within kArcPlaneSlackMm): its step has a closed form.
bool in_plane(const PlanarArc& arc, const nurbs_io::StreamSample& s) {
  const std::size_t n = static_cast<std::size_t>(arc.axes[2]);
  return std::abs(array(s)[n] - arc.centre[n]) <= kArcPlaneSlackMm;
}

/// A step on a circular arc, in closed form (path_distance.hpp), the curvature 1 / R.
std::pair<CommandedPeriod, StepMeasure> arc_move_step(const PathMove& move, const nurbs_io::StreamSample& from,
                                                      const nurbs_io::StreamSample& to, const SampleMatch& a,
                                                      const SampleMatch& b, double feed_mm_s, double period_s) {
  const bool back = b.fraction < a.fraction;
  const ArcStep c = arc_step(move.arc, back ? b.fraction : a.fraction, back ? a.fraction : b.fraction,
                             array(back ? to : from), array(back ? from : to));
  StepMeasure m = enclosed_step(c.arc_mm, c.chord_mm, back);
  m.chord_at_u = move.u_begin + c.chord_at_fraction * (move.u_end - move.u_begin);
  const double v = std::abs(m.arc_mm) / period_s, planned = feed_mm_s * period_s;
  m.chord_estimate_mm = planned * planned / (8 * move.arc.radius_mm);  // eq. 14, rho = R
  m.normal_accel_mm_s2 = v * v / move.arc.radius_mm;
  return {CommandedPeriod{a.u, b.u, {to.x, to.y, to.z}, feed_mm_s}, m};
}

/// The stream's own speed, acceleration and jerk over samples [first, last] (backward
/// differences of consecutive positions), in place of the feet's: a blend between moves moves
/// the feet, not the tool.
void stream_kinematics(const std::vector<nurbs_io::StreamSample>& s, std::size_t first, std::size_t last, double T,
                       RunMetrics& m) {
  m.accel_max_mm_s2 = m.jerk_max_mm_s3 = 0;
  double v_prev = 0, a_prev = 0;
  for (std::size_t k = first + 1; k <= last; ++k) {
    const Point p = array(s[k]), q = array(s[k - 1]);
    const double v = std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]) / T;
    if (k >= first + 2) {
      const double a = (v - v_prev) / T;
      m.accel_max_mm_s2 = std::max(m.accel_max_mm_s2, std::abs(a));
      if (k >= first + 3) m.jerk_max_mm_s3 = std::max(m.jerk_max_mm_s3, std::abs(a - a_prev) / T);
      a_prev = a;
    }
    v_prev = v;
  }
}

/// One move's samples measured: its steps as a run, its contour figures, what of it they cover.
RecordedSegment measure_move(const StreamPath& path, std::size_t i, const nurbs_io::PositionStream& stream,
                             const StreamMatch& match, const std::vector<std::size_t>& samples,
                             const RecordedSettings& settings, double feed, unsigned threads) {
  const nurbs_io::LoadedCurve& seg = path.program().segments[i];
  const PathMove& move = path.moves()[i];
  const ReferenceCurve& ref = path.reference(i);
  RecordedSegment r;
  r.segment = i;
  r.first = samples.front();
  r.last = samples.back();
  r.samples = samples.size();
  RunConfig cfg;
  cfg.source = RecordedSource{stream.path};
  cfg.reference = settings.reference;
  cfg.feed_mm_s = feed;
  cfg.period_s = stream.period_s;
  cfg.chord_tol_mm = settings.chord_tol_mm;
  cfg.max_accel_mm_s2 = settings.max_accel_mm_s2;
  cfg.max_jerk_mm_s3 = settings.max_jerk_mm_s3;
  cfg.keep_records = settings.keep_records;
  MeasuredFold fold(seg, ref, cfg, threads);
  const bool certified = cfg.reference == ReferenceTier::kCertified;
  // Its steps: consecutive samples both on it. A line's, and an arc's in its plane, in closed form.
  const auto& s = stream.samples;
  std::vector<std::size_t> steps;
  for (std::size_t j = 0; j + 1 < samples.size(); ++j)
    if (samples[j + 1] == samples[j] + 1) steps.push_back(samples[j]);
  const auto closed = [&](std::size_t k) {
    return move.geometry == MoveGeometry::kLine ||
           (move.geometry == MoveGeometry::kArc && in_plane(move.arc, s[k]) && in_plane(move.arc, s[k + 1]));
  };
  const bool all_closed = std::all_of(steps.begin(), steps.end(), closed);
  std::optional<CertifiedMove> cert;
  if (certified && !all_closed) {
    cert.emplace();
    cert->helix = make_certified_helix(seg);
    if (!cert->helix) cert->curve = make_certified(seg.data);
  }
  const std::size_t chunk = std::max<std::size_t>(1, std::min(steps.size(), settings.record_chunk));
  std::vector<CommandedPeriod> periods(chunk);
  std::vector<StepMeasure> measures(chunk);
  for (std::size_t from = 0; from < steps.size(); from += chunk) {
    const std::size_t n = std::min(chunk, steps.size() - from);
    parallel_for(n, threads, 16, [&](std::size_t j) {
      const std::size_t k = steps[from + j];
      const SampleMatch &a = match.samples[k], &b = match.samples[k + 1];
      if (move.geometry == MoveGeometry::kLine)
        std::tie(periods[j], measures[j]) = line_move_step(move, s[k], s[k + 1], a, b, feed);
      else if (closed(k))
        std::tie(periods[j], measures[j]) = arc_move_step(move, s[k], s[k + 1], a, b, feed, stream.period_s);
      else if (cert)
        std::tie(periods[j], measures[j]) =
            certified_curve_step(*cert, ref, s[k], s[k + 1], a.u, b.u, feed, stream.period_s);
      else
        std::tie(periods[j], measures[j]) = fifty_digit_step(ref, s[k], s[k + 1], a.u, b.u, feed, stream.period_s);
    });
    for (std::size_t j = 0; j < n; ++j) fold.add(periods[j], measures[j]);
  }
  r.run = fold.finish();
  r.run.curve_path = path.program().path;
  RunMetrics& m = r.run.metrics;
  double sq = 0, lo = 0;
  std::size_t by_fallback = 0, by_wide = 0;
  for (std::size_t k : samples) {
    const SampleMatch& f = match.samples[k];
    r.contour_max_mm = std::max(r.contour_max_mm, f.distance.hi);
    lo = std::max(lo, f.distance.lo);
    sq += f.distance.hi * f.distance.hi;
    by_fallback += f.by_fallback;
    by_wide += f.by_wide;
  }
  r.contour_rms_mm = std::sqrt(sq / static_cast<double>(samples.size()));
  m.contour_error_max_mm = m.contour_error_max_hi_mm = r.contour_max_mm;
  m.contour_error_max_lo_mm = lo;
  m.contour_error_rms_mm = r.contour_rms_mm;
  m.feet_by_fallback = by_fallback;
  m.feet_by_wide = by_wide;
  stream_kinematics(s, r.first, r.last, stream.period_s, m);
  // What of it the samples leave, reported: a blend leaves a move before its end.
  const auto [lowest, highest] = std::minmax_element(samples.begin(), samples.end(), [&](std::size_t a, std::size_t b) {
    return match.samples[a].fraction < match.samples[b].fraction;
  });
  r.start_gap_mm = match.samples[*lowest].fraction * move.length_mm;
  r.end_gap_mm = (1 - match.samples[*highest].fraction) * move.length_mm;
  return r;
}

}  // namespace

RecordedRun verify_recorded(const nurbs_io::Toolpath& program, const nurbs_io::PositionStream& stream,
                            const RecordedSettings& settings, unsigned threads) {
  if (!(stream.period_s > 0)) throw RecordedError(stream.path + ": no period (give --period or a t column)");
  MatchSettings match_settings;
  match_settings.period_s = stream.period_s;
  match_settings.coverage_gap_mm = settings.coverage_gap_mm;
  for (std::size_t i = 0; i < program.segments.size(); ++i) {
    const nurbs_io::LoadedCurve& seg = program.segments[i];
    const std::optional<double> feed = settings.feed_mm_s ? settings.feed_mm_s : seg.feed_mm_s;
    if (!feed)
      throw RecordedError(program.path + ": segment " + std::to_string(i + 1) + " (" + seg.data.name +
                          "): no feed (no F word before it); give --feed");
    match_settings.feed_mm_s.push_back(*feed);
  }
  const StreamPath path(program, settings.reference);
  RecordedRun out;
  out.stream_path = stream.path;
  out.samples = stream.samples.size();
  out.match = match_stream(path, stream, match_settings);
  out.feed_mm_s = match_settings.feed_mm_s;
  out.faults = out.match.faults;
  out.samples_outside = out.match.between_passes + out.match.off_path;
  // Each move's samples, in order.
  std::vector<std::vector<std::size_t>> on(program.segments.size());
  double sq = 0;
  for (std::size_t k = 0; k < out.match.samples.size(); ++k) {
    const SampleMatch& f = out.match.samples[k];
    if (f.state != SampleState::kOnPath) continue;
    on[f.move].push_back(k);
    out.contour_max_mm = std::max(out.contour_max_mm, f.distance.hi);
    sq += f.distance.hi * f.distance.hi;
  }
  if (out.match.on_path) out.contour_rms_mm = std::sqrt(sq / static_cast<double>(out.match.on_path));
  std::vector<std::size_t> ran;
  for (std::size_t i = 0; i < on.size(); ++i)
    if (!on[i].empty()) ran.push_back(i);
  out.segments.resize(ran.size());
  // Many short moves: in parallel, one a thread; few long ones: each one's steps in parallel.
  const bool by_move = ran.size() >= 4 * std::max(1u, threads);
  const auto one = [&](std::size_t j, unsigned inner) {
    out.segments[j] =
        measure_move(path, ran[j], stream, out.match, on[ran[j]], settings, match_settings.feed_mm_s[ran[j]], inner);
  };
  if (by_move) {
    for (std::size_t i : ran) path.reference(i);  // built before the threads share the path
    parallel_for(ran.size(), threads, 4, [&](std::size_t j) { one(j, 1); });
  } else {
    for (std::size_t j = 0; j < ran.size(); ++j) one(j, threads);
  }
  out.program = measure_program(path, stream, out, settings.axis_limits, settings.max_accel_mm_s2);
  return out;
}

std::vector<std::string> recorded_failures(const RecordedRun& run) {
  std::vector<std::string> out = run.faults;
  out.insert(out.end(), run.program.faults.begin(), run.program.faults.end());
  for (const auto& seg : run.segments) {
    out.insert(out.end(), seg.faults.begin(), seg.faults.end());
    for (const auto& f : seg.run.period_faults)
      out.push_back("segment " + std::to_string(seg.segment + 1) + ": " + f.what);
  }
  return out;
}

}  // namespace nurbs_verify
