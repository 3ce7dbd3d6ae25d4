#include "recorded_cli.hpp"
#include "nurbs_io/list_options.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "nurbs_io/output_file.hpp"
#include "nurbs_verify/plan_output.hpp"
#include "nurbs_verify/recorded.hpp"
#include "nurbs_verify/run_output.hpp"

namespace nurbs_verify {
namespace {

constexpr int kExitFailed = 1;
constexpr int kExitBadInput = 2;

struct RecordedOptions {
  std::string curve_file, stream_file, format, json_out, trace_out, markdown_out;
  std::vector<std::string> columns;
  std::optional<double> period_s, feed_mm_s, chord_tol_mm, accel, jerk, max_chord, max_contour, coverage_tol;
  unsigned threads = 0;
  bool quiet = false;
};

void require_positive(const std::optional<double>& v, const char* option, const char* unit) {
  if (v && !(std::isfinite(*v) && *v > 0))
    throw PlanError(std::string(option) + ": value " + std::to_string(*v) + " must be a finite number > 0 (" + unit +
                    ")");
}

void add_options(CLI::App& app, RecordedOptions& o) {
  app.add_option("--curve", o.curve_file,
                 "The program the stream was to follow: curve JSON, G-code (G5.2, G6.2, G06.2) or DXF; every NURBS "
                 "segment is matched with its samples")
      ->required();
  app.add_option("--recorded", o.stream_file,
                 "The position stream: CSV with a header (x,y,z; optional t in s and line = program line), or a "
                 "table without one read through --columns (halsampler's)")
      ->required();
  app.add_option("--format", o.format, "Read --curve as json, gcode or dxf, whatever its extension");
  app.add_option("--columns", o.columns,
                 "Names of the stream's columns when it has no header, e.g. tag,x,y,z,v,line,type (x, y, z, t, line "
                 "are read; other names are skipped)")
      ->delimiter(',');
  app.add_option("--period", o.period_s, "Servo period T of the stream, s (else from its t column)");
  app.add_option("--feed", o.feed_mm_s, "Commanded feed V, mm/s (else each segment's F word)");
  app.add_option("--chord-tol", o.chord_tol_mm, "Chord tolerance, mm: counts the steps over it");
  app.add_option("--accel", o.accel, "A_max, mm/s^2: the machining time against the time-optimal bound under it");
  app.add_option("--jerk", o.jerk, "J_max, mm/s^3: with --accel, also the jerk-limited time bound");
  app.add_option("--coverage-tol", o.coverage_tol,
                 "Arc of each segment's start and end the stream may leave uncovered, mm (default 2 periods at the "
                 "feed; a controller that blends moves leaves the curve early)");
  app.add_option("--max-chord-error", o.max_chord, "Exit 1 if any step's chord error exceeds this, mm");
  app.add_option("--max-contour-error", o.max_contour, "Exit 1 if any sample's contour error exceeds this, mm");
  app.add_option("--json", o.json_out, "Write the metrics as JSON to this file");
  app.add_option("--trace", o.trace_out,
                 "Write a per-sample CSV (k,x,y,z,u_foot,contour_mm,arc_mm,chord_mm,feed_mm_s,segment; segment 0 and "
                 "empty measures outside every segment)");
  app.add_option("--markdown", o.markdown_out, "Write the table as Markdown to this file");
  app.add_option("--threads", o.threads, "Threads measuring samples (default: all hardware threads)")
      ->check(CLI::Range(0u, 1024u));
  app.add_flag("--quiet", o.quiet, "No table on stdout");
}

void check(const RecordedOptions& o) {
  require_positive(o.period_s, "--period", "s");
  require_positive(o.feed_mm_s, "--feed", "mm/s");
  require_positive(o.chord_tol_mm, "--chord-tol", "mm");
  require_positive(o.accel, "--accel", "mm/s^2");
  require_positive(o.jerk, "--jerk", "mm/s^3");
  require_positive(o.max_chord, "--max-chord-error", "mm");
  require_positive(o.max_contour, "--max-contour-error", "mm");
  require_positive(o.coverage_tol, "--coverage-tol", "mm");
  if (o.jerk && !o.accel) throw PlanError("--jerk needs --accel (the jerk-limited time bound is under both)");
}

/// The program as a plan of one file whose matched segments are its runs, so the JSON and the
/// tables are the ones every run writes.
struct RecordedPlan {
  RunPlan plan;
  std::vector<PlannedRun> runs;
};

RecordedPlan as_plan(const nurbs_io::Toolpath& program, const RecordedRun& recorded) {
  RecordedPlan p;
  p.plan.files.push_back({program.path, program.segments});
  for (const auto& seg : recorded.segments) p.runs.push_back({{0, seg.segment}, seg.run});
  return p;
}

nlohmann::json coverage_json(const RecordedSegment& s) {
  return {{"matched_by", s.matched_by},  {"first_sample", s.first + 1}, {"last_sample", s.last + 1},
          {"u_first", s.u_foot.front()}, {"u_last", s.u_foot.back()},   {"start_gap_mm", s.start_gap_mm},
          {"end_gap_mm", s.end_gap_mm},  {"failures", s.faults}};
}

nlohmann::json recorded_json(const RecordedPlan& p, const RecordedRun& r, const nurbs_io::PositionStream& stream,
                             const std::string& trace_out) {
  const OutputNames names(p.plan, "", "");
  nlohmann::json doc = results_json(p.plan, p.runs, names);
  double contour_max = 0, contour_sq = 0;
  std::size_t counted = 0;
  for (std::size_t i = 0; i < r.segments.size(); ++i) {
    const RecordedSegment& s = r.segments[i];
    nlohmann::json& j = p.runs.size() == 1 ? doc : doc["runs"][i];
    j["stream_file"] = r.stream_path;
    j["contour_error_max_mm"] = s.contour_max_mm;
    j["contour_error_rms_mm"] = s.contour_rms_mm;
    j["coverage"] = coverage_json(s);
    j["samples_outside_curves"] = r.samples_outside;
    if (!trace_out.empty()) j["trace_file"] = trace_out;
    contour_max = std::max(contour_max, s.contour_max_mm);
    contour_sq += s.contour_rms_mm * s.contour_rms_mm * static_cast<double>(s.contour_mm.size());
    counted += s.contour_mm.size();
  }
  doc["recorded"] = {{"stream_file", r.stream_path},
                     {"samples", r.samples},
                     {"period_s", stream.period_s},
                     {"segments_in_program", p.plan.files[0].segments.size()},
                     {"segments_matched", r.segments.size()},
                     {"samples_outside_curves", r.samples_outside},
                     {"contour_error_max_mm", contour_max},
                     {"contour_error_rms_mm", counted ? std::sqrt(contour_sq / static_cast<double>(counted)) : 0.0},
                     {"failures", recorded_failures(r)}};
  return doc;
}

void write_recorded_trace(const std::string& path, const nurbs_io::PositionStream& stream, const RecordedRun& r) {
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

void print_summary(std::ostream& out, const RecordedRun& r, const nurbs_io::Toolpath& program) {
  char line[512];
  for (const auto& s : r.segments) {
    std::snprintf(line, sizeof line,
                  "%s segment %zu: samples %zu-%zu (by %s), contour max %.4f um, RMS %.4f um; uncovered %.4g mm "
                  "at the start, %.4g mm at the end\n",
                  program.segments[s.segment].data.name.c_str(), s.segment + 1, s.first + 1, s.last + 1, s.matched_by,
                  s.contour_max_mm * 1e3, s.contour_rms_mm * 1e3, s.start_gap_mm, s.end_gap_mm);
    out << line;
  }
  std::snprintf(line, sizeof line, "%s: %zu samples, %zu outside every NURBS segment; %zu of %zu segments matched\n",
                r.stream_path.c_str(), r.samples, r.samples_outside, r.segments.size(), program.segments.size());
  out << line;
}

/// Exit 1 with one line on stderr per failure: coverage, period faults, the --max-* gates.
int gate(const RecordedRun& r, const RecordedOptions& o) {
  std::vector<std::string> failures = recorded_failures(r);
  char line[256];
  for (const auto& s : r.segments) {
    if (o.max_chord && s.run.metrics.chord_error_max_mm > *o.max_chord) {
      std::snprintf(line, sizeof line, "segment %zu: chord error %g mm exceeds --max-chord-error %g mm", s.segment + 1,
                    s.run.metrics.chord_error_max_mm, *o.max_chord);
      failures.push_back(line);
    }
    if (o.max_contour && s.contour_max_mm > *o.max_contour) {
      std::snprintf(line, sizeof line, "segment %zu: contour error %g mm exceeds --max-contour-error %g mm",
                    s.segment + 1, s.contour_max_mm, *o.max_contour);
      failures.push_back(line);
    }
  }
  for (const auto& f : failures) std::cerr << "nurbs-verify: FAIL " << r.stream_path << ": " << f << "\n";
  return failures.empty() ? 0 : kExitFailed;
}

int run(const RecordedOptions& o) {
  std::optional<nurbs_io::ToolpathFormat> format;
  if (!o.format.empty()) {
    format = nurbs_io::parse_toolpath_format(o.format);
    if (!format) throw PlanError("--format: unknown format '" + o.format + "' (json, gcode, dxf)");
  }
  std::vector<std::pair<std::string, std::string>> outputs;
  if (!o.json_out.empty()) outputs.emplace_back("--json", o.json_out);
  if (!o.trace_out.empty()) outputs.emplace_back("--trace", o.trace_out);
  if (!o.markdown_out.empty()) outputs.emplace_back("--markdown", o.markdown_out);
  nurbs_io::refuse_collisions(outputs, {o.curve_file, o.stream_file});
  const nurbs_io::Toolpath program = nurbs_io::load_toolpath(o.curve_file, format);
  const nurbs_io::PositionStream stream = nurbs_io::read_position_stream(o.stream_file, {o.columns, o.period_s});
  RecordedSettings settings{o.feed_mm_s, o.chord_tol_mm, o.accel.value_or(0), o.jerk.value_or(0), o.coverage_tol};
  const RecordedRun recorded = verify_recorded(program, stream, settings, o.threads);
  const RecordedPlan plan = as_plan(program, recorded);
  std::vector<VerifiedRun> runs;
  for (const auto& r : plan.runs) runs.push_back(r.run);
  if (!o.quiet) {
    print_table(std::cout, runs);
    print_motion(std::cout, runs);
    print_summary(std::cout, recorded, program);
  }
  if (!o.markdown_out.empty()) {
    std::ostringstream md;
    print_markdown(md, runs);
    nurbs_io::write_file(o.markdown_out, md.str(), "--markdown");
  }
  if (!o.trace_out.empty()) write_recorded_trace(o.trace_out, stream, recorded);
  if (!o.json_out.empty())
    nurbs_io::write_file(o.json_out,
                         recorded_json(plan, recorded, stream, o.trace_out)
                                 .dump(1, ' ', false, nlohmann::json::error_handler_t::replace) +
                             "\n",
                         "--json");
  return gate(recorded, o);
}

}  // namespace

bool is_recorded_call(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--recorded") == 0 || std::strncmp(argv[i], "--recorded=", 11) == 0) return true;
  return false;
}

int recorded_main(int argc, char** argv) {
  CLI::App app{
      "nurbs-verify --recorded: measure a controller's recorded position stream against the program it was to\n"
      "follow, with the 50-digit reference: per sample the foot point and contour error, per step the arc, the\n"
      "feed and the chord error of the segment between the samples. Exit codes: 0 pass, 1 a segment not covered,\n"
      "run backwards or a --max-* gate failed, 2 bad input."};
  app.get_formatter()->column_width(34);
  RecordedOptions o;
  add_options(app, o);
  try {
    nurbs_io::refuse_empty_list_items(app, argc, argv);
    app.parse(argc, argv);
    check(o);
    return run(o);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "nurbs-verify: " << e.what() << " (see --help)\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {  // PlanError, StreamError, RecordedError
    std::cerr << "nurbs-verify: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const nurbs_io::CurveFileError& e) {
    std::cerr << "nurbs-verify: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const nurbs_io::OutputError& e) {
    std::cerr << "nurbs-verify: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "nurbs-verify: run failed: " << e.what() << "\n";
    return kExitFailed;
  }
}

}  // namespace nurbs_verify
