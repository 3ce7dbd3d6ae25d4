#include "nurbs_verify/stream_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "nurbs_io/output_file.hpp"

namespace nurbs_verify {
namespace {

nlohmann::json coverage_json(const RecordedSegment& s) {
  return {{"matched_by", s.matched_by},  {"first_sample", s.first + 1}, {"last_sample", s.last + 1},
          {"u_first", s.u_foot.front()}, {"u_last", s.u_foot.back()},   {"start_gap_mm", s.start_gap_mm},
          {"end_gap_mm", s.end_gap_mm},  {"failures", s.faults}};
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

void add_stream_json(nlohmann::json& doc, const RunPlan& plan, const RecordedRun& r, const std::string& trace) {
  double contour_max = 0, contour_sq = 0;
  std::size_t counted = 0;
  for (std::size_t i = 0; i < r.segments.size(); ++i) {
    const RecordedSegment& s = r.segments[i];
    nlohmann::json& j = doc["runs"][i];
    j["coverage"] = coverage_json(s);
    j["samples_outside_curves"] = r.samples_outside;
    if (!trace.empty()) j["trace_file"] = trace;
    contour_max = std::max(contour_max, s.contour_max_mm);
    contour_sq += s.contour_rms_mm * s.contour_rms_mm * static_cast<double>(s.contour_mm.size());
    counted += s.contour_mm.size();
  }
  doc["recorded"] = {{"stream_file", r.stream_path},
                     {"samples", r.samples},
                     {"period_s", plan.stream->stream.period_s},
                     {"segments_in_program", plan.files[0].segments.size()},
                     {"segments_matched", r.segments.size()},
                     {"samples_outside_curves", r.samples_outside},
                     {"contour_error_max_mm", contour_max},
                     {"contour_error_rms_mm", counted ? std::sqrt(contour_sq / static_cast<double>(counted)) : 0.0},
                     {"failures", recorded_failures(r)}};
  doc["recorded"]["program"] = program_json(r.program);
}

void write_stream_trace(const std::string& path, const nurbs_io::PositionStream& stream, const RecordedRun& r) {
  nurbs_io::OutputFile out(path, "--trace");
  std::vector<const RecordedSegment*> at(stream.samples.size(), nullptr);
  for (const auto& s : r.segments)
    for (std::size_t k = s.first; k <= s.last; ++k) at[k] = &s;
  out.stream() << "k,x,y,z,u_foot,contour_mm,arc_mm,chord_mm,feed_mm_s,segment\n";
  char line[512];
  for (std::size_t k = 0; k < stream.samples.size(); ++k) {
    const auto& q = stream.samples[k];
    const RecordedSegment* s = at[k];
    int n = std::snprintf(line, sizeof line, "%zu,%.17g,%.17g,%.17g,", k, q.x, q.y, q.z);
    if (!s) {
      std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), ",,,,,0\n");
    } else if (k == s->first) {
      std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), "%.17g,%.17g,,,,%zu\n", s->u_foot[0],
                    s->contour_mm[0], s->segment + 1);
    } else {
      const std::size_t i = k - s->first;
      const StepMeasure& m = s->run.measures[i - 1];
      std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), "%.17g,%.17g,%.17g,%.17g,%.17g,%zu\n",
                    s->u_foot[i], s->contour_mm[i], m.arc_mm, m.chord_mm, m.arc_mm / stream.period_s, s->segment + 1);
    }
    out.stream() << line;
  }
  out.commit();
}

void print_stream_summary(std::ostream& out, const RecordedRun& r, const RunPlan& plan) {
  const auto& segments = plan.files[0].segments;
  char line[512];
  for (const auto& s : r.segments) {
    std::snprintf(line, sizeof line,
                  "%s segment %zu: samples %zu-%zu (by %s), contour max %.4f um, RMS %.4f um; uncovered %.4g mm "
                  "at the start, %.4g mm at the end\n",
                  segments[s.segment].data.name.c_str(), s.segment + 1, s.first + 1, s.last + 1, s.matched_by,
                  s.contour_max_mm * 1e3, s.contour_rms_mm * 1e3, s.start_gap_mm, s.end_gap_mm);
    out << line;
  }
  std::snprintf(line, sizeof line, "%s: %zu samples, %zu outside every move; %zu of %zu moves matched\n",
                r.stream_path.c_str(), r.samples, r.samples_outside, r.segments.size(), segments.size());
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
  for (const auto& s : r.segments) {
    out.insert(out.end(), s.faults.begin(), s.faults.end());
    if (max_contour_error_mm && s.contour_max_mm > *max_contour_error_mm) {
      std::snprintf(line, sizeof line, "segment %zu: contour error %g mm exceeds --max-contour-error %g mm",
                    s.segment + 1, s.contour_max_mm, *max_contour_error_mm);
      out.push_back(line);
    }
  }
  return out;
}

}  // namespace nurbs_verify
