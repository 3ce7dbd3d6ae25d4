#include "nurbs_verify/recorded.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <optional>
#include <tuple>

#include "nurbs_verify/arc_length.hpp"
#include "nurbs_verify/certified_foot.hpp"
#include "nurbs_verify/certified_step.hpp"
#include "nurbs_verify/chord_error.hpp"
#include "nurbs_verify/foot_point.hpp"
#include "parallel_for.hpp"

namespace nurbs_verify {

namespace {

RealVec3 real(const nurbs_io::StreamSample& s) { return {Real(s.x), Real(s.y), Real(s.z)}; }
std::array<double, 3> array(const nurbs_io::StreamSample& s) { return {s.x, s.y, s.z}; }

std::array<double, 3> array(const RealVec3& p) {
  return {p.x.convert_to<double>(), p.y.convert_to<double>(), p.z.convert_to<double>()};
}

double distance(const nurbs_io::StreamSample& s, const std::array<double, 3>& p) {
  return std::hypot(s.x - p[0], s.y - p[1], s.z - p[2]);
}

/// The first sample from `from` within kRecordedMatchToleranceMm of p, or the stream's size.
std::size_t first_near(const std::vector<nurbs_io::StreamSample>& s, std::size_t from, const std::array<double, 3>& p) {
  while (from < s.size() && distance(s[from], p) > kRecordedMatchToleranceMm) ++from;
  return from;
}

/// A sample's foot: its parameter and its distance to the curve, enclosed (the 50-digit
/// search's figure is both ends).
struct SampleFoot {
  Real u;
  double distance_lo = 0, distance_hi = 0;
};

/// Where a segment's feet come from: the certified search (the certified tier's), with the
/// 50-digit one for a sample it cannot narrow to kDecidedErrorWidthMm (counted), or the 50-digit
/// search alone (mp50).
class FeetSource {
 public:
  FeetSource(const ReferenceCurve& ref, const nurbs_io::LoadedCurve& seg, ReferenceTier tier) : ref_(ref) {
    if (tier == ReferenceTier::kCertified && certified_tier_measures(seg)) {
      certified_curve_.emplace(make_certified(seg.data));
      certified_.emplace(*certified_curve_);
    }
    fallback_ = tier == ReferenceTier::kCertified && !certified_;
  }

  /// The ties of samples [first, last): contiguous runs in parallel, each sample's search hinted
  /// by the foot before it (`hint` for the first of a run: the foot before the block, or NaN).
  std::vector<std::vector<SampleFoot>> tied_feet(const std::vector<nurbs_io::StreamSample>& samples, std::size_t first,
                                                 std::size_t last, unsigned threads, double hint) {
    std::vector<std::vector<SampleFoot>> out(last - first);
    const std::size_t runs = std::max<std::size_t>(1, std::min<std::size_t>(out.size(), 4 * std::max(1u, threads)));
    const std::size_t per_run = (out.size() + runs - 1) / runs;
    std::atomic<std::size_t> fallbacks{0}, widened{0};
    parallel_for(runs, threads, 1, [&](std::size_t r) {
      double previous = hint;
      for (std::size_t i = r * per_run; i < std::min(out.size(), (r + 1) * per_run); ++i) {
        out[i] = ties(array(samples[first + i]), previous, fallbacks, widened);
        previous = out[i].front().u.convert_to<double>();
      }
    });
    feet_by_fallback += fallbacks;
    feet_by_wide += widened;
    return out;
  }

  std::size_t feet_by_fallback = 0, feet_by_wide = 0;

 private:
  std::vector<SampleFoot> ties(const std::array<double, 3>& q, double hint, std::atomic<std::size_t>& fallbacks,
                               std::atomic<std::size_t>& widened) const {
    if (certified_) {
      const auto decides = [](const std::vector<CertifiedFoot>& places) {
        return !places.empty() && std::all_of(places.begin(), places.end(),
                                              [](const CertifiedFoot& f) { return decides_error(f.distance); });
      };
      auto places = certified_->closest_ties(q, kFootTieMm, hint);
      if (!decides(places)) {  // the same search in the wide arithmetic
        auto wide = certified_->closest_ties(q, kFootTieMm, hint, IntervalPrecision::kWide);
        if (decides(wide)) places = std::move(wide), ++widened;
      }
      const auto certified = [&] {
        std::vector<SampleFoot> out;
        for (const auto& f : places) out.push_back({Real(f.u), f.distance.lo, f.distance.hi});
        return out;
      };
      if (decides(places)) return certified();
      const auto mp50 = fifty_digit_finder().closest_ties(q);
      // Its closest point closer than the 50-digit search's, which can miss the global minimum
      // (CertifiedTier.SeededRandomCurvesFeetHoldTheFiftyDigitDistance): kept.
      if (!places.empty() && Real(places.front().distance.hi) < mp50.front().distance) return certified();
      ++fallbacks;
      return fifty_digit(mp50);
    }
    if (fallback_) ++fallbacks;
    return fifty_digit(fifty_digit_finder().closest_ties(q));
  }

  /// The 50-digit search, built when first needed (sampling the curve in 50 digits costs more
  /// than a short stream's certified feet).
  const FootPointFinder& fifty_digit_finder() const {
    std::call_once(mp50_built_, [&] { mp50_.emplace(ref_); });
    return *mp50_;
  }

  static std::vector<SampleFoot> fifty_digit(const std::vector<FootPoint>& ties) {
    std::vector<SampleFoot> out;
    for (const auto& f : ties) {
      const double d = f.distance.convert_to<double>();
      out.push_back({f.u, d, d});
    }
    return out;
  }

  const ReferenceCurve& ref_;
  mutable std::once_flag mp50_built_;
  mutable std::optional<FootPointFinder> mp50_;
  std::optional<CertifiedCurve> certified_curve_;
  std::optional<CertifiedFootFinder> certified_;
  bool fallback_ = false;  ///< a certified run's helix: its feet are the 50-digit search's
};

/// Feet chosen by continuity: of a sample's ties, the one nearest the previous foot.
class FootTrack {
 public:
  explicit FootTrack(Real start) : previous_(std::move(start)) {}
  const SampleFoot& next(const std::vector<SampleFoot>& ties) {
    const SampleFoot* pick = &ties.front();
    for (const auto& t : ties)
      if (abs(t.u - previous_) < abs(pick->u - previous_)) pick = &t;
    previous_ = pick->u;
    return *pick;
  }
  double previous() const { return previous_.convert_to<double>(); }

 private:
  Real previous_;
};

/// One step between two samples whose feet are known: the period as the run records it and
/// its measures (arc signed by the feet's order, chord error against the samples' segment).
std::pair<CommandedPeriod, StepMeasure> measure_sample_step(const ReferenceCurve& curve,
                                                            const nurbs_io::StreamSample& from,
                                                            const nurbs_io::StreamSample& to, const Real& u_from,
                                                            const Real& u_to, double feed_mm_s, double period_s) {
  const bool back = u_to < u_from;
  const Real &lo = back ? u_to : u_from, &hi = back ? u_from : u_to;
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
  CommandedPeriod p{u_from.convert_to<double>(), u_to.convert_to<double>(), {to.x, to.y, to.z}, feed_mm_s};
  return {p, m};
}

/// The same step by the certified tier between the feet (as doubles): the arc and the chord error
/// against the samples' segment enclosed; a step it cannot narrow enough by the 50-digit tier.
std::pair<CommandedPeriod, StepMeasure> measure_sample_step(const CertifiedCurve& cert, const ReferenceCurve& curve,
                                                            const nurbs_io::StreamSample& from,
                                                            const nurbs_io::StreamSample& to, const Real& u_from,
                                                            const Real& u_to, double feed_mm_s, double period_s) {
  const bool back = u_to < u_from;
  const double a = (back ? u_to : u_from).convert_to<double>(), b = (back ? u_from : u_to).convert_to<double>();
  const CertifiedSampleStep c =
      certified_sample_step_widened(cert, a, b, array(back ? to : from), array(back ? from : to));
  if (!decides_length(c.arc_mm) || !decides_error(c.chord_mm)) {
    auto fallback = measure_sample_step(curve, from, to, u_from, u_to, feed_mm_s, period_s);
    fallback.second.by_fallback = true;
    return fallback;
  }
  StepMeasure m;
  m.by_wide = c.precision == IntervalPrecision::kWide;
  const double arc = c.arc_mm.lo + (c.arc_mm.hi - c.arc_mm.lo) / 2;
  m.arc_mm = back ? -arc : arc;
  m.arc_lo_mm = back ? -c.arc_mm.hi : c.arc_mm.lo;
  m.arc_hi_mm = back ? -c.arc_mm.lo : c.arc_mm.hi;
  m.chord_lo_mm = c.chord_mm.lo;
  m.chord_mm = c.chord_mm.hi;
  m.chord_at_u = c.chord_at_u;
  const CurvatureMeasures k = curvature_measures(c.speed, c.bend, arc, feed_mm_s, period_s);
  m.chord_estimate_mm = k.chord_estimate_mm;
  m.normal_accel_mm_s2 = k.normal_accel_mm_s2;
  CommandedPeriod p{u_from.convert_to<double>(), u_to.convert_to<double>(), {to.x, to.y, to.z}, feed_mm_s};
  return {p, m};
}

std::string segment_label(const nurbs_io::LoadedCurve& seg, std::size_t index) {
  std::string s = "segment " + std::to_string(index + 1) + " (" + seg.data.name;
  if (seg.first_line) s += ", lines " + std::to_string(seg.first_line) + "-" + std::to_string(seg.last_line);
  return s + ")";
}

std::string format(const char* fmt, double a, double b = 0, double c = 0, double d = 0) {
  char line[256];
  std::snprintf(line, sizeof line, fmt, a, b, c, d);
  return line;
}

/// The samples of one segment and their feet, before they are measured.
struct Candidates {
  std::size_t first = 0, end = 0;  ///< samples [first, end)
  std::vector<Real> feet;
  std::vector<double> contour, contour_lo;  ///< each sample's distance to its foot enclosed
  std::optional<double> end_contour;        ///< by the curve: the contour error of sample `end`, which left it
};

/// What a scan of samples does with one's foot: keeps it and goes on, keeps it as the last, or
/// stops before it.
enum class Scan { kGoOn, kLast, kStop };

/// The feet of samples from c.end on, up to `limit`, until `judge` ends the scan: found a block at
/// a time in parallel, the blocks growing from a few samples (a move may hold only a few).
template <class Judge>
void scan_feet(Candidates& c, FeetSource& finder, const std::vector<nurbs_io::StreamSample>& s, std::size_t limit,
               unsigned threads, FootTrack& track, const Judge& judge) {
  std::size_t block = 8 * std::max(1u, threads);
  while (c.end < limit) {
    const std::size_t to = std::min(limit, c.end + block);
    for (const auto& ties : finder.tied_feet(s, c.end, to, threads, track.previous())) {
      const SampleFoot& f = track.next(ties);
      const Scan verdict = judge(f);
      if (verdict == Scan::kStop) {
        c.end_contour = f.distance_hi;
        return;
      }
      c.feet.push_back(f.u);
      c.contour.push_back(f.distance_hi);
      c.contour_lo.push_back(f.distance_lo);
      ++c.end;
      if (verdict == Scan::kLast) return;
    }
    block = std::min<std::size_t>(block * 2, 64 * std::max(1u, threads));
  }
}

/// By line: the samples on the segment's program lines, with the one before when it lies within
/// the tolerance of the curve's start (where the previous move left the machine). When the next
/// move shares its lines (a loop's body, a subroutine called again), they are split by geometry:
/// this move's end at the first sample whose foot is its end, or before the first that lies
/// farther than `leave_mm` from it.
std::optional<Candidates> by_line(const nurbs_io::LoadedCurve& seg, const ReferenceCurve& ref, FeetSource& finder,
                                  const nurbs_io::PositionStream& stream, std::size_t cursor, unsigned threads,
                                  bool shares_next, double leave_mm) {
  const auto& s = stream.samples;
  const auto on = [&](std::size_t i) {
    return *s[i].line >= static_cast<long>(seg.first_line) && *s[i].line <= static_cast<long>(seg.last_line);
  };
  std::size_t j0 = cursor;
  while (j0 < s.size() && !on(j0)) ++j0;
  if (j0 == s.size()) return std::nullopt;
  std::size_t j1 = j0;
  while (j1 < s.size() && on(j1)) ++j1;
  if (j0 > 0 && distance(s[j0 - 1], array(ref.point(ref.u_begin()))) <= kRecordedMatchToleranceMm) --j0;
  FootTrack track(ref.u_begin());
  if (shares_next) {
    Candidates c{j0, j0, {}, {}, {}};
    const Real end = ref.u_end() - (ref.u_end() - ref.u_begin()) * kFootEndSlack;
    scan_feet(c, finder, s, j1, threads, track, [&](const SampleFoot& f) {
      if (!(f.distance_hi <= leave_mm)) return Scan::kStop;
      return f.u >= end ? Scan::kLast : Scan::kGoOn;
    });
    if (c.feet.empty()) return std::nullopt;
    return c;
  }
  Candidates c{j0, j1, {}, {}, {}};
  for (const auto& ties : finder.tied_feet(s, j0, j1, threads, track.previous())) {
    const SampleFoot& f = track.next(ties);
    c.feet.push_back(f.u);
    c.contour.push_back(f.distance_hi);
    c.contour_lo.push_back(f.distance_lo);
  }
  return c;
}

/// By the curve: from the first sample within the tolerance of its start, while the samples
/// stay within the tolerance of it.
std::optional<Candidates> by_curve(const ReferenceCurve& ref, FeetSource& finder,
                                   const nurbs_io::PositionStream& stream, std::size_t cursor, unsigned threads) {
  const auto& s = stream.samples;
  const std::size_t j0 = first_near(s, cursor, array(ref.point(ref.u_begin())));
  if (j0 == s.size()) return std::nullopt;
  Candidates c{j0, j0, {}, {}, {}};
  FootTrack track(ref.u_begin());
  scan_feet(c, finder, s, s.size(), threads, track,
            [](const SampleFoot& f) { return f.distance_hi <= kRecordedMatchToleranceMm ? Scan::kGoOn : Scan::kStop; });
  return c;
}

/// The segment runs from its lowest foot (the last sample there: rest at the start stays
/// outside) to its highest after it (the first there: rest at the end, and samples of the next
/// move whose feet clamp to u_end, stay outside). "There" is within kFootEndSlack of the domain.
std::pair<std::size_t, std::size_t> trim(const Candidates& c, const ReferenceCurve& ref) {
  const Real slack = (ref.u_end() - ref.u_begin()) * kFootEndSlack;
  const Real lowest = *std::min_element(c.feet.begin(), c.feet.end());
  std::size_t lo = 0;
  while (lo + 1 < c.feet.size() && !(c.feet[lo] <= lowest + slack)) ++lo;
  while (lo + 1 < c.feet.size() && c.feet[lo + 1] <= lowest + slack) ++lo;
  const Real highest = *std::max_element(c.feet.begin() + static_cast<std::ptrdiff_t>(lo), c.feet.end());
  std::size_t hi = lo;
  while (hi + 1 < c.feet.size() && !(c.feet[hi] >= highest - slack)) ++hi;
  return {lo, hi};
}

/// Steps whose foot goes back along the curve (beyond rounding) among the candidates, and
/// whether they outnumber those that go forward: the stream runs the segment backwards.
void note_direction(const Candidates& c, const std::string& label, std::vector<std::string>& faults) {
  std::size_t back = 0, forward = 0;
  for (std::size_t i = 1; i < c.feet.size(); ++i) {
    if (c.feet[i] < c.feet[i - 1]) ++back;
    if (c.feet[i] > c.feet[i - 1]) ++forward;
  }
  if (back > forward)
    faults.push_back(label + ": the stream runs it backwards (" + std::to_string(back) + " of " +
                     std::to_string(c.feet.size() - 1) + " steps from sample " + std::to_string(c.first + 1) +
                     " move the foot back)");
}

/// By the curve, an open curve whose end the stream reaches before its start is run backwards.
void note_end_before_start(const ReferenceCurve& ref, const std::vector<nurbs_io::StreamSample>& s, std::size_t cursor,
                           const std::string& label, std::vector<std::string>& faults) {
  const auto start = array(ref.point(ref.u_begin())), end = array(ref.point(ref.u_end()));
  if (std::hypot(start[0] - end[0], start[1] - end[1], start[2] - end[2]) <= kRecordedMatchToleranceMm) return;
  const std::size_t at_start = first_near(s, cursor, start), at_end = first_near(s, cursor, end);
  if (at_end < at_start)
    faults.push_back(label + ": the stream reaches its end (sample " + std::to_string(at_end + 1) +
                     ") before its start (sample " + std::to_string(at_start + 1) + "): it runs it backwards");
}

/// The fault of a segment no sample ran.
std::string unmatched(const ReferenceCurve& ref, const std::string& label, bool lines, std::size_t cursor) {
  const RealVec3 start = ref.point(ref.u_begin());
  return label +
         (lines ? ": no sample on its program lines"
                : ": no sample within " + format("%g mm of its start (%.6g, %.6g, %.6g)", kRecordedMatchToleranceMm,
                                                 start.x.convert_to<double>(), start.y.convert_to<double>(),
                                                 start.z.convert_to<double>())) +
         " after sample " + std::to_string(cursor + 1);
}

/// The first step whose foot moves back along the curve beyond rounding: its index from the
/// segment's first sample and its arc (negative), mm.
struct Backwards {
  std::size_t step = 0;
  double arc_mm = 0;
};

/// The segment's steps, sample to sample over candidates [lo, hi], measured record_chunk at a
/// time and folded as a run (kept in it only for a trace: settings.keep_records).
VerifiedRun measure_steps(const nurbs_io::LoadedCurve& seg, const ReferenceCurve& ref,
                          const nurbs_io::PositionStream& stream, const RecordedSettings& settings, const Candidates& c,
                          std::size_t lo, std::size_t hi, double feed, unsigned threads,
                          std::optional<Backwards>& backwards) {
  RunConfig cfg;
  cfg.source = RecordedSource{stream.path};
  cfg.reference = settings.reference;
  cfg.feed_mm_s = feed;
  cfg.period_s = stream.period_s;
  cfg.chord_tol_mm = settings.chord_tol_mm;
  cfg.max_accel_mm_s2 = settings.max_accel_mm_s2;
  cfg.max_jerk_mm_s3 = settings.max_jerk_mm_s3;
  cfg.keep_records = settings.keep_records;
  const auto& s = stream.samples;
  MeasuredFold fold(seg, ref, cfg, threads);
  const bool certified = cfg.reference == ReferenceTier::kCertified;
  const std::optional<CertifiedCurve> cert =
      certified && certified_tier_measures(seg) ? std::optional(make_certified(seg.data)) : std::nullopt;
  const std::size_t steps = hi - lo, chunk = std::max<std::size_t>(1, std::min(steps, settings.record_chunk));
  std::vector<CommandedPeriod> periods(chunk);
  std::vector<StepMeasure> measures(chunk);
  for (std::size_t from = 0; from < steps; from += chunk) {
    const std::size_t n = std::min(chunk, steps - from);
    parallel_for(n, threads, 4, [&](std::size_t i) {
      const std::size_t k = lo + from + i;
      const auto &from_sample = s[c.first + k], &to_sample = s[c.first + k + 1];
      std::tie(periods[i], measures[i]) =
          cert
              ? measure_sample_step(*cert, ref, from_sample, to_sample, c.feet[k], c.feet[k + 1], feed, stream.period_s)
              : measure_sample_step(ref, from_sample, to_sample, c.feet[k], c.feet[k + 1], feed, stream.period_s);
      measures[i].by_fallback = measures[i].by_fallback || (certified && !cert);
    });
    for (std::size_t i = 0; i < n; ++i) {
      fold.add(periods[i], measures[i]);
      if (!backwards && measures[i].arc_mm < -kBackwardsToleranceMm)
        backwards = Backwards{from + i, measures[i].arc_mm};
    }
  }
  return fold.finish();
}

/// What the segment's samples leave of it: the arc before the first foot and after the last,
/// against the coverage tolerance, and the first foot moving back along the curve.
void note_coverage(RecordedSegment& r, const ReferenceCurve& ref, const Candidates& c, std::size_t lo, std::size_t hi,
                   double allowed, const BlendReach& reach, const std::string& limit, const std::string& label,
                   const std::optional<Backwards>& backwards) {
  r.start_gap_mm = arc_length(ref, ref.u_begin(), c.feet[lo]).length.convert_to<double>();
  r.end_gap_mm = arc_length(ref, c.feet[hi], ref.u_end()).length.convert_to<double>();
  const double length = r.run.metrics.arc_length_mm;
  // A blend may join the move up to its reach after the start and leave it that far before the end.
  if (r.start_gap_mm > std::max(allowed, reach.start_mm))
    r.faults.push_back(label + ": the stream starts " +
                       format("%.6g mm (%.1f %% of its length)", r.start_gap_mm, 100 * r.start_gap_mm / length) +
                       " after its start, at sample " + std::to_string(r.first + 1) +
                       (reach.start_mm > allowed ? format(" (the blend's reach %g mm)", reach.start_mm) : limit));
  if (r.end_gap_mm > std::max(allowed, reach.end_mm)) {
    // Where the stream went: a glitch of one sample far off the curve reads as one, not as a stop.
    const std::optional<double> next_off = hi + 1 < c.contour.size() ? std::optional(c.contour[hi + 1]) : c.end_contour;
    r.faults.push_back(
        label + ": the stream stops " +
        format("%.6g mm before its end, at %.1f %% of its length", r.end_gap_mm, 100 * (1 - r.end_gap_mm / length)) +
        ", sample " + std::to_string(r.last + 1) +
        (reach.end_mm > allowed ? format(" (the blend's reach %g mm)", reach.end_mm) : limit) +
        (next_off ? "; the next sample, " + std::to_string(r.last + 2) + ", lies " +
                        format("%.6g mm from the curve", *next_off)
                  : std::string()));
  }
  if (backwards) {
    const std::size_t k = backwards->step;
    r.faults.push_back(
        label + ": sample " + std::to_string(r.first + k + 2) + ": its foot moves back " +
        format("%.6g mm along the curve (u %.17g -> %.17g)", -backwards->arc_mm, r.u_foot[k], r.u_foot[k + 1]));
  }
}

/// One matched segment measured: its samples trimmed to its ends, their feet and contour
/// errors, its steps as a run, its coverage and direction.
RecordedSegment measure_segment(const nurbs_io::Toolpath& program, std::size_t i, const ReferenceCurve& ref,
                                const nurbs_io::PositionStream& stream, const RecordedSettings& settings,
                                const Candidates& c, bool lines, std::size_t cursor, double feed, unsigned threads,
                                std::size_t feet_by_fallback, std::size_t feet_by_wide, const BlendReach& reach) {
  const nurbs_io::LoadedCurve& seg = program.segments[i];
  const std::string label = segment_label(seg, i);
  RecordedSegment r;
  r.segment = i;
  r.matched_by = lines ? "line" : "curve";
  note_direction(c, label, r.faults);
  if (!lines) note_end_before_start(ref, stream.samples, cursor, label, r.faults);
  const auto [lo, hi] = trim(c, ref);
  r.first = c.first + lo;
  r.last = c.first + hi;
  double contour_max_lo = 0;
  for (std::size_t k = lo; k <= hi; ++k) {
    r.u_foot.push_back(c.feet[k].convert_to<double>());
    r.contour_mm.push_back(c.contour[k]);
    contour_max_lo = std::max(contour_max_lo, c.contour_lo[k]);
  }
  std::optional<Backwards> backwards;
  r.run = measure_steps(seg, ref, stream, settings, c, lo, hi, feed, threads, backwards);
  r.run.curve_path = program.path;
  double sq = 0;
  for (double d : r.contour_mm) r.contour_max_mm = std::max(r.contour_max_mm, d), sq += d * d;
  r.contour_rms_mm = std::sqrt(sq / static_cast<double>(r.contour_mm.size()));
  r.run.metrics.contour_error_max_mm = r.contour_max_mm;
  r.run.metrics.contour_error_rms_mm = r.contour_rms_mm;
  // The largest distance lies between the largest of the samples' lower ends and of their upper.
  r.run.metrics.contour_error_max_lo_mm = contour_max_lo;
  r.run.metrics.contour_error_max_hi_mm = r.contour_max_mm;
  r.run.metrics.feet_by_fallback = feet_by_fallback;
  r.run.metrics.feet_by_wide = feet_by_wide;
  const double allowed = settings.coverage_gap_mm.value_or(kCoverageGapPeriods * feed * stream.period_s);
  const std::string limit = settings.coverage_gap_mm
                                ? format(" (limit %g mm, --coverage-tol)", allowed)
                                : format(" (limit %g mm, %g periods at the feed)", allowed, kCoverageGapPeriods);
  note_coverage(r, ref, c, lo, hi, allowed, reach, limit, label, backwards);
  return r;
}

}  // namespace

RecordedRun verify_recorded(const nurbs_io::Toolpath& program, const nurbs_io::PositionStream& stream,
                            const RecordedSettings& settings, unsigned threads) {
  if (!(stream.period_s > 0)) throw RecordedError(stream.path + ": no period (give --period or a t column)");
  RecordedRun out;
  out.stream_path = stream.path;
  out.samples = stream.samples.size();
  out.segment_of_sample.assign(stream.samples.size(), -1);
  bool lines = stream.has_line;
  for (const auto& seg : program.segments) lines = lines && seg.first_line > 0;
  std::size_t cursor = 0;
  const std::vector<BlendReach> reach = blend_reach(program);
  for (std::size_t i = 0; i < program.segments.size(); ++i) {
    const nurbs_io::LoadedCurve& seg = program.segments[i];
    const std::optional<double> feed = settings.feed_mm_s ? settings.feed_mm_s : seg.feed_mm_s;
    if (!feed)
      throw RecordedError(program.path + ": " + segment_label(seg, i) + ": no feed (no F word before it); give --feed");
    const ReferenceCurve ref = make_reference(seg);
    FeetSource finder(ref, seg, settings.reference);
    const bool shares_next = i + 1 < program.segments.size() && program.segments[i + 1].first_line <= seg.last_line &&
                             program.segments[i + 1].last_line >= seg.first_line;
    // A blend's samples lie within its reach of the move: one farther has left it.
    const double leave_mm = kRecordedMatchToleranceMm + reach[i].start_mm + reach[i].end_mm;
    const auto c = lines ? by_line(seg, ref, finder, stream, cursor, threads, shares_next, leave_mm)
                         : by_curve(ref, finder, stream, cursor, threads);
    if (!c) {
      out.faults.push_back(unmatched(ref, segment_label(seg, i), lines, cursor));
      continue;
    }
    RecordedSegment r = measure_segment(program, i, ref, stream, settings, *c, lines, cursor, *feed, threads,
                                        finder.feet_by_fallback, finder.feet_by_wide, reach[i]);
    for (std::size_t k = r.first; k <= r.last; ++k) out.segment_of_sample[k] = static_cast<int>(i);
    cursor = r.last;
    out.segments.push_back(std::move(r));
  }
  out.samples_outside =
      static_cast<std::size_t>(std::count(out.segment_of_sample.begin(), out.segment_of_sample.end(), -1));
  out.program = measure_program(program, stream, out, reach, settings.axis_limits, settings.max_accel_mm_s2);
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
