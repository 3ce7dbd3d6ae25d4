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
  std::snprintf(line, sizeof line, "%s: %zu samples, %zu outside every NURBS segment; %zu of %zu segments matched\n",
                r.stream_path.c_str(), r.samples, r.samples_outside, r.segments.size(), segments.size());
  out << line;
}

std::vector<std::string> stream_failures(const RecordedRun& r, std::optional<double> max_contour_error_mm) {
  std::vector<std::string> out = r.faults;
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
