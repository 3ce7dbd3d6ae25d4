#include "nurbs_verify/stream_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "nurbs_io/output_file.hpp"

namespace nurbs_verify {
namespace {

nlohmann::json coverage_json(const RecordedSegment& s, const StreamMatch& m) {
  return {{"matched_by", "geometry"},       {"first_sample", s.first + 1},     {"last_sample", s.last + 1},
          {"samples", s.samples},           {"u_first", m.samples[s.first].u}, {"u_last", m.samples[s.last].u},
          {"start_gap_mm", s.start_gap_mm}, {"end_gap_mm", s.end_gap_mm},      {"failures", s.faults}};
}

nlohmann::json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json program_json(const ProgramFigures& p) {
  nlohmann::json corners = nlohmann::json::array(), axes = nlohmann::json::array(), passes = nlohmann::json::array();
  for (const auto& c : p.corners)
    corners.push_back(
        {{"segment", c.segment + 1},
         {"line", c.line},
         {"turn_deg", c.turn_deg},
         {"point", c.point},
         {"deviation_mm", c.deviation_mm},
         {"closest_mm", c.closest_mm},
         {"nearest_sample", c.nearest_sample + 1},
         {"tolerance_mm", optional_json(c.tolerance_mm)},
         {"ratio", c.tolerance_mm && *c.tolerance_mm > 0 ? nlohmann::json(c.deviation_mm / *c.tolerance_mm)
                                                         : nlohmann::json(nullptr)},
         {"over", c.over}});
  for (std::size_t a = 0; a < 3; ++a) {
    const AxisFigure& f = p.axes[a];
    axes.push_back({{"axis", std::string(1, f.axis)},
                    {"velocity_max_mm_s", f.velocity_max_mm_s},
                    {"velocity_at_sample", f.velocity_at + 1},
                    {"velocity_limit_mm_s", optional_json(p.limits.velocity_mm_s[a])},
                    {"accel_max_mm_s2", f.accel_max_mm_s2},
                    {"accel_at_sample", f.accel_at + 1},
                    {"accel_limit_mm_s2", optional_json(p.limits.accel_mm_s2[a])},
                    {"jerk_max_mm_s3", f.jerk_max_mm_s3},
                    {"jerk_at_sample", f.jerk_at + 1},
                    {"jerk_limit_mm_s3", optional_json(p.limits.jerk_mm_s3[a])}});
  }
  for (const auto& s : p.passes)
    passes.push_back(
        {{"first_segment", s.first_segment + 1},
         {"last_segment", s.last_segment + 1},
         {"length_mm", s.length_mm},
         {"time_s", s.time_s},
         {"bound_s", s.bound_s},
         {"time_over_bound", s.bound_s > 0 ? nlohmann::json(s.time_s / s.bound_s) : nlohmann::json(nullptr)}});
  return {{"corners", corners}, {"axes", axes}, {"axis_limits_from", p.limits.source}, {"passes", passes}};
}

}  // namespace

void add_stream_run_json(nlohmann::json& j, std::size_t run, const RecordedRun& r, const std::string& trace) {
  j["coverage"] = coverage_json(r.segments[run], r.match);
  j["samples_outside_curves"] = r.samples_outside;
  if (!trace.empty()) j["trace_file"] = trace;
}

void add_stream_json(nlohmann::json& doc, const RunPlan& plan, const RecordedRun& r) {
  nlohmann::json passes = nlohmann::json::array();
  for (std::size_t p = 0; p < r.match.passes.size(); ++p) {
    const PassCoverage& c = r.match.passes[p];
    passes.push_back({{"pass", p + 1},
                      {"first_sample", c.first_sample ? nlohmann::json(*c.first_sample + 1) : nlohmann::json(nullptr)},
                      {"last_sample", c.last_sample ? nlohmann::json(*c.last_sample + 1) : nlohmann::json(nullptr)},
                      {"start_gap_mm", c.start_gap_mm},
                      {"end_gap_mm", c.end_gap_mm}});
  }
  doc["recorded"] = {{"stream_file", r.stream_path},
                     {"samples", r.samples},
                     {"period_s", plan.stream->stream.period_s},
                     {"matched_by", "geometry"},
                     {"segments_in_program", plan.files[0].segments.size()},
                     {"segments_matched", r.segments.size()},
                     {"samples_on_path", r.match.on_path},
                     {"samples_between_passes", r.match.between_passes},
                     {"samples_off_path", r.match.off_path},
                     {"samples_outside_curves", r.samples_outside},
                     {"off_path_mm", kOffPathMm},
                     {"contour_error_max_mm", r.contour_max_mm},
                     {"contour_error_rms_mm", r.contour_rms_mm},
                     {"coverage", passes},
                     {"failures", recorded_failures(r)}};
  doc["recorded"]["program"] = program_json(r.program);
}

void write_stream_trace(const std::string& path, const nurbs_io::PositionStream& stream, const RecordedRun& r) {
  nurbs_io::OutputFile out(path, "--trace");
  // Each move's run, and the step of it each sample ends (its steps in sample order).
  std::vector<const RecordedSegment*> run_of(r.feed_mm_s.size(), nullptr);
  for (const auto& s : r.segments) run_of[s.segment] = &s;
  std::vector<std::size_t> steps_seen(r.feed_mm_s.size(), 0);
  // contour_mm is contour_mm_hi and chord_mm chord_mm_hi (the proven bounds), arc_mm the middle of its
  // enclosure; tier: the least certain tier among the sample's foot and step (step_tier_name).
  out.stream() << "k,x,y,z,u_foot,contour_mm,arc_mm,chord_mm,feed_mm_s,segment,state,step_mm,contour_mm_lo,"
                  "contour_mm_hi,arc_mm_lo,arc_mm_hi,chord_mm_lo,chord_mm_hi,tier\n";
  char line[1024];
  static const char* const kState[] = {"path", "between", "off"};
  for (std::size_t k = 0; k < stream.samples.size(); ++k) {
    const auto& q = stream.samples[k];
    const SampleMatch& m = r.match.samples[k];
    int n = std::snprintf(line, sizeof line, "%zu,%.17g,%.17g,%.17g,", k, q.x, q.y, q.z);
    const auto rest = [&] { return sizeof line - static_cast<std::size_t>(n); };
    const char* state = kState[static_cast<int>(m.state)];
    const StepMeasure* sm = nullptr;  // the step this sample ends, if it is measured
    if (m.state == SampleState::kBetweenPasses) {
      n += std::snprintf(line + n, rest(), ",,,,,0,%s,", state);
    } else if (m.state == SampleState::kOffPath) {
      n += std::snprintf(line + n, rest(), ",%.17g,,,,%u,%s,", m.distance.hi, m.move + 1, state);
    } else {
      const RecordedSegment* s = run_of[m.move];
      const bool step = k > 0 && r.match.samples[k - 1].state == SampleState::kOnPath &&
                        r.match.samples[k - 1].move == m.move && s && steps_seen[m.move] < s->run.measures.size();
      if (step) {
        sm = &s->run.measures[steps_seen[m.move]++];
        n += std::snprintf(line + n, rest(), "%.17g,%.17g,%.17g,%.17g,%.17g,%u,%s,", m.u, m.distance.hi, sm->arc_mm,
                           sm->chord_mm, sm->arc_mm / stream.period_s, m.move + 1, state);
      } else {
        n += std::snprintf(line + n, rest(), "%.17g,%.17g,,,,%u,%s,", m.u, m.distance.hi, m.move + 1, state);
      }
    }
    // The stream's own step into the sample: its motion, whatever the feet do.
    if (k > 0) {
      const auto& p = stream.samples[k - 1];
      n += std::snprintf(line + n, rest(), "%.17g", std::hypot(q.x - p.x, q.y - p.y, q.z - p.z));
    }
    // The enclosures: the foot's distance wherever there is a foot, the step's where it is measured.
    if (m.state == SampleState::kBetweenPasses)
      n += std::snprintf(line + n, rest(), ",,");
    else
      n += std::snprintf(line + n, rest(), ",%.17g,%.17g", m.distance.lo, m.distance.hi);
    if (sm)
      n += std::snprintf(line + n, rest(), ",%.17g,%.17g,%.17g,%.17g", sm->arc_lo_mm, sm->arc_hi_mm, sm->chord_lo_mm,
                         sm->chord_mm);
    else
      n += std::snprintf(line + n, rest(), ",,,,");
    const bool fallback = m.by_fallback || (sm && sm->by_fallback), wide = m.by_wide || (sm && sm->by_wide);
    const char* tier = m.state == SampleState::kBetweenPasses ? "" : step_tier_name(fallback, wide);
    std::snprintf(line + n, rest(), ",%s\n", tier);
    out.stream() << line;
  }
  out.commit();
}

/// Moves listed one a line in the summary, at most (a CAM program has thousands: its JSON has them).
constexpr std::size_t kSummaryMoves = 20;

void print_stream_summary(std::ostream& out, const RecordedRun& r, const RunPlan& plan) {
  const auto& segments = plan.files[0].segments;
  char line[512];
  for (const auto& s : r.segments) {
    if (r.segments.size() > kSummaryMoves) break;
    std::snprintf(line, sizeof line,
                  "%s segment %zu: samples %zu-%zu, contour max %.4f um, RMS %.4f um; uncovered %.4g mm "
                  "at the start, %.4g mm at the end\n",
                  segments[s.segment].data.name.c_str(), s.segment + 1, s.first + 1, s.last + 1, s.contour_max_mm * 1e3,
                  s.contour_rms_mm * 1e3, s.start_gap_mm, s.end_gap_mm);
    out << line;
  }
  std::snprintf(line, sizeof line,
                "%s: %zu samples: %zu on the path, %zu between passes, %zu off it; %zu of %zu moves ran; contour "
                "max %.4f um, RMS %.4f um\n",
                r.stream_path.c_str(), r.samples, r.match.on_path, r.match.between_passes, r.match.off_path,
                r.segments.size(), segments.size(), r.contour_max_mm * 1e3, r.contour_rms_mm * 1e3);
  out << line;
  const ProgramFigures& p = r.program;
  if (!p.corners.empty()) {
    const auto worst = std::max_element(p.corners.begin(), p.corners.end(), [](const auto& a, const auto& b) {
      const auto ratio = [](const CornerFigure& c) {
        return c.tolerance_mm && *c.tolerance_mm > 0 ? c.deviation_mm / *c.tolerance_mm : -1.0;
      };
      return std::make_pair(ratio(a), a.deviation_mm) < std::make_pair(ratio(b), b.deviation_mm);
    });
    std::snprintf(line, sizeof line,
                  "corners: %zu; the blend furthest off the path, after line %zu (%.4g deg): %.6g mm", p.corners.size(),
                  worst->line, worst->turn_deg, worst->deviation_mm);
    out << line;
    if (worst->tolerance_mm) {
      std::snprintf(line, sizeof line, " against G64 P %.6g mm%s", *worst->tolerance_mm, worst->over ? " (OVER)" : "");
      out << line;
    }
    out << "\n";
  }
  for (const auto& f : p.axes) {
    std::snprintf(line, sizeof line,
                  "axis %c: velocity max %.6g mm/s, acceleration max %.6g mm/s^2, jerk max %.6g mm/s^3\n", f.axis,
                  f.velocity_max_mm_s, f.accel_max_mm_s2, f.jerk_max_mm_s3);
    out << line;
  }
  double time = 0, bound = 0;
  for (const auto& s : p.passes) time += s.time_s, bound += s.bound_s;
  if (!p.passes.empty()) {
    std::snprintf(line, sizeof line, "time over %zu pass(es): %.6g s against %.6g s at F (%.4f x)\n", p.passes.size(),
                  time, bound, bound > 0 ? time / bound : 0.0);
    out << line;
  }
}

std::vector<std::string> stream_failures(const RecordedRun& r, std::optional<double> max_contour_error_mm) {
  std::vector<std::string> out = r.faults;
  out.insert(out.end(), r.program.faults.begin(), r.program.faults.end());
  char line[256];
  for (const auto& s : r.segments) out.insert(out.end(), s.faults.begin(), s.faults.end());
  if (max_contour_error_mm && r.contour_max_mm > *max_contour_error_mm) {
    std::snprintf(line, sizeof line, "contour error %g mm exceeds --max-contour-error %g mm", r.contour_max_mm,
                  *max_contour_error_mm);
    out.push_back(line);
  }
  return out;
}

}  // namespace nurbs_verify
