#include "nurbs_verify/run_output.hpp"

#include <sys/utsname.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iomanip>

#include "nurbs_io/cpu_info.hpp"
#include "nurbs_plugin/host.hpp"
#include "nurbs_verify/arc_length.hpp"
#include "nurbs_verify/certified_chord.hpp"
#include "nurbs_verify/chord_error.hpp"
#include "nurbs_verify/run_gates.hpp"

namespace nurbs_verify {
namespace {

/// A tolerance as typed (%g: 5e-13, not std::to_string's 0.000000).
std::string as_typed(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

nlohmann::json run_context() {
  utsname u{};
  uname(&u);
  return {
      {"tool", "nurbs-verify"},
      {"version", NURBS_VERSION},
      {"commit", NURBS_GIT_COMMIT},
      {"compiler", NURBS_COMPILER},
      {"build_type", NURBS_BUILD_TYPE},
      {"flags", NURBS_CXX_FLAGS},
      {"cpu", nurbs_io::cpu_info().model},
      {"machine", u.machine},
      {"host", u.nodename},
      {"date_utc", utc_now()},
      {"reference",
       {{"certified",
         {{"number_type", "double intervals, outward rounding (Boost.Interval)"},
          {"arc_length",
           "Taylor series of |C'| to order 7 about each piece's midpoint, order-8 Lagrange remainder "
           "enclosed over the piece, halved to 1e-13 relative"},
          {"chord_error", "branch and bound over the step, boxes to " + as_typed(kCertifiedChordWidthMm) +
                              " mm, at most " + std::to_string(kCertifiedChordMaxBoxes) + " boxes"}}},
        {"mp50",
         {{"number_type", "cpp_bin_float_50"},
          {"digits", std::numeric_limits<Real>::digits10},
          {"arc_length", "adaptive Gauss-Kronrod G15/K31, split at knots, relative tolerance 1e-40"},
          {"chord_error", "roots of <C-Q, C'> bracketed at " + std::to_string(kChordBracketSamples) +
                              " samples per smooth piece, TOMS 748, knots as candidates, CGAL squared_distance"}}}}}};
}

/// A plug-in as a run names it: its file and SHA-256, and what its run showed besides periods.
nlohmann::json plugin_json(const nurbs_plugin::Plugin& p, const PluginFacts& facts) {
  nlohmann::json j = {{"file", p.path()}, {"name", p.name()}, {"sha256", p.sha256()}};
  j["step_allocations"] = facts.step_allocations ? nlohmann::json(*facts.step_allocations) : nlohmann::json(nullptr);
  nlohmann::json messages = nlohmann::json::array();
  for (const auto& [period, text] : facts.messages) messages.push_back({{"period", period}, {"text", text}});
  j["messages"] = messages;
  j["message_count"] = facts.message_count;
  j["printed_lines"] = facts.printed_lines;
  j["printed"] = facts.printed;
  return j;
}

nlohmann::json run_to_json(const VerifiedRun& run) {
  const RunMetrics& m = run.metrics;
  const RunConfig& c = run.config;
  nlohmann::json j;
  j["curve"] = run.curve_name;
  j["curve_file"] = run.curve_path;
  if (run.fit_distance_mm > 0) j["fit_distance_mm"] = run.fit_distance_mm;  // a helix run as its fit
  j["variant"] = source_name(c.source);
  if (const nurbs_plugin::Plugin* p = source_plugin(c.source))
    j["plugin"] = plugin_json(*p, run.plugin_facts.value_or(PluginFacts{}));
  const bool recorded = std::holds_alternative<RecordedSource>(c.source);
  if (recorded) j["stream_file"] = std::get<RecordedSource>(c.source).stream_path;
  j["scalar"] = scalar_name(source_scalar(c.source));
  j["feed_mm_s"] = c.feed_mm_s;
  j["period_s"] = c.period_s;
  j["chord_tol_mm"] = c.chord_tol_mm ? nlohmann::json(*c.chord_tol_mm) : nlohmann::json(nullptr);
  j["reference_tier"] = reference_tier_name(c.reference);
  j["steps_by_fallback"] = m.steps_by_fallback;  // certified runs: steps the 50-digit tier measured
  j["arc_length_by_fallback"] = m.arc_length_by_fallback;
  j["steps_by_wide"] = m.steps_by_wide;  // certified runs: steps decided only in the wide (MPFR) intervals
  j["arc_length_by_wide"] = m.arc_length_by_wide;
  j["steps"] = m.steps;
  j["duration_s"] = m.duration_s;
  // Each enclosed figure: the key (an error's upper end, a length's midpoint) and the ends beside it.
  j["arc_length_mm"] = m.arc_length_mm;
  j["arc_length_mm_lo"] = m.arc_length_lo_mm;
  j["arc_length_mm_hi"] = m.arc_length_hi_mm;
  j["chord_error_max_mm"] = m.chord_error_max_mm;
  j["chord_error_max_mm_lo"] = m.chord_error_max_lo_mm;
  j["chord_error_max_mm_hi"] = m.chord_error_max_mm;
  j["chord_error_max_step"] = m.chord_error_max_step;  // the step (0-based) where it is, and its parameter
  j["chord_error_max_at_u"] = m.chord_error_max_at_u;
  j["chord_error_rms_mm"] = m.chord_error_rms_mm;
  j["steps_over_tol"] = m.steps_over_tol ? nlohmann::json(*m.steps_over_tol) : nlohmann::json(nullptr);
  j["steps_undecided"] = m.steps_undecided ? nlohmann::json(*m.steps_undecided) : nlohmann::json(nullptr);
  j["feed_fluctuation_max"] = m.feed_fluctuation_max;
  j["feed_fluctuation_max_lo"] = m.feed_fluctuation_max_lo;
  j["feed_fluctuation_max_hi"] = m.feed_fluctuation_max;
  j["feed_fluctuation_rms"] = m.feed_fluctuation_rms;
  j["feed_min_mm_s"] = m.feed_min_mm_s;
  j["actual_feed_min_mm_s"] = m.actual_feed_min_mm_s;
  j["end_error_mm"] = m.end_error_mm;
  j["end_parameter_error"] = m.end_parameter_error;
  if (recorded) {  // a sample's distance from the curve: there is no commanded C(u) to evaluate
    j["contour_error_max_mm"] = m.contour_error_max_mm;
    j["contour_error_max_mm_lo"] = m.contour_error_max_lo_mm;
    j["contour_error_max_mm_hi"] = m.contour_error_max_hi_mm;
    j["contour_error_rms_mm"] = m.contour_error_rms_mm;
    j["feet_by_fallback"] = m.feet_by_fallback;  // certified runs: samples whose foot is the 50-digit search's
    j["feet_by_wide"] = m.feet_by_wide;
  } else {
    j["eval_error_max_mm"] = m.eval_error_max_mm;
    j["eval_error_max_mm_lo"] = m.eval_error_max_lo_mm;
    j["eval_error_max_mm_hi"] = m.eval_error_max_mm;
  }
  j["chord_estimate_max_mm"] = m.chord_estimate_max_mm;
  j["last_step_fraction"] = m.last_step_fraction;
  j["safeguarded_steps"] = m.safeguarded_steps;
  j["arc_length_quadrature_error_mm"] = m.arc_quadrature_error_mm;
  j["accel_max_mm_s2"] = m.accel_max_mm_s2;
  j["jerk_max_mm_s3"] = m.jerk_max_mm_s3;
  j["normal_accel_max_mm_s2"] = m.normal_accel_max_mm_s2;
  j["actual_feed_max_mm_s"] = m.actual_feed_max_mm_s;
  j["start_feed_mm_s"] = m.start_feed_mm_s;
  j["end_feed_mm_s"] = m.end_feed_mm_s;
  // lookahead's time against its bounds; a recorded stream's when --accel was given.
  if (measures_time_bounds(c)) {
    j["motion_limits"] = {{"accel_mm_s2", c.max_accel_mm_s2},
                          {"jerk_mm_s3", c.max_jerk_mm_s3},
                          {"normal_accel_mm_s2", c.normal_accel_mm_s2},
                          {"start_feed_mm_s", c.start_feed_mm_s},
                          {"end_feed_mm_s", c.end_feed_mm_s}};
    j["time_bound_s"] = m.time_bound_s;
    j["time_over_bound"] = m.time_bound_s > 0 ? m.duration_s / m.time_bound_s - 1 : 0.0;
    j["time_bound_jerk_s"] = m.time_bound_jerk_s;
    j["time_over_jerk_bound"] = m.time_bound_jerk_s > 0 ? m.duration_s / m.time_bound_jerk_s - 1 : 0.0;
  }
  j["execution_rate"] = m.execution_rate;
  j["end_residual_mm"] = m.end_residual_mm;
  j["knot_crossing_steps"] = m.knot_crossing_steps;
  j["knot_crossing_chord_error_max_mm"] =
      m.knot_crossing_steps ? nlohmann::json(m.knot_crossing_chord_error_max_mm) : nlohmann::json(nullptr);
  j["knot_crossing_feed_fluctuation_max"] =
      m.knot_crossing_steps ? nlohmann::json(m.knot_crossing_feed_fluctuation_max) : nlohmann::json(nullptr);
  return j;
}

namespace {

void collect_non_finite(const nlohmann::json& j, const std::string& path, std::vector<std::string>& out) {
  if (j.is_number_float() && !std::isfinite(j.get<double>())) {
    char value[32];
    std::snprintf(value, sizeof value, "%g", j.get<double>());
    out.push_back("metric " + path + " is " + value);
  } else if (j.is_object()) {
    for (const auto& [key, item] : j.items()) collect_non_finite(item, path.empty() ? key : path + "." + key, out);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) collect_non_finite(j[i], path + "[" + std::to_string(i) + "]", out);
  }
}

}  // namespace

std::vector<std::string> non_finite_figures(const nlohmann::json& doc) {
  std::vector<std::string> out;
  collect_non_finite(doc, "", out);
  return out;
}

void write_trace(std::ostream& out, const VerifiedRun& run, std::size_t segment, bool header) {
  // arc_mm is the middle of [arc_mm_lo, arc_mm_hi]; chord_mm is chord_mm_hi, the proven bound.
  if (header)
    out << "k,u_start,u_end,x,y,z,feed_mm_s,arc_mm,chord_mm,segment,arc_mm_lo,arc_mm_hi,chord_mm_lo,chord_mm_hi,"
           "tier\n";
  char line[768];
  for (std::size_t k = 0; k < run.periods.size(); ++k) {
    const CommandedPeriod& p = run.periods[k];
    const StepMeasure& s = run.measures[k];
    std::snprintf(line, sizeof line,
                  "%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%zu,%.17g,%.17g,%.17g,%.17g,%s\n", k, p.u_start,
                  p.u_end, p.position.x, p.position.y, p.position.z, p.feed, s.arc_mm, s.chord_mm, segment, s.arc_lo_mm,
                  s.arc_hi_mm, s.chord_lo_mm, s.chord_mm, step_tier_name(s.by_fallback, s.by_wide));
    out << line;
  }
}

void write_geometry(std::ostream& out, const ReferenceCurve& curve, int samples) {
  std::vector<Real> us;
  for (int i = 0; i <= samples; ++i) us.push_back(curve.u_begin() + (curve.u_end() - curve.u_begin()) * i / samples);
  for (const Real& k : curve.breakpoints()) us.push_back(k);
  std::sort(us.begin(), us.end());
  us.erase(std::unique(us.begin(), us.end()), us.end());
  out << "u,x,y,z,curvature_per_mm,speed_mm_per_u\n";
  char line[256];
  for (const Real& u : us) {
    const RealDerivatives d = curve.derivatives(u);
    const auto [speed, bend] = speed_and_bend(d);
    const Real kappa = speed > 0 ? bend / (speed * speed * speed) : Real(0);
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", u.convert_to<double>(),
                  d.c.x.convert_to<double>(), d.c.y.convert_to<double>(), d.c.z.convert_to<double>(),
                  kappa.convert_to<double>(), speed.convert_to<double>());
    out << line;
  }
}

void print_table(std::ostream& out, const std::vector<VerifiedRun>& runs) {
  char line[512];
  std::size_t width = 14;  // the curve column fits the longest name, up to 28 characters
  for (const auto& r : runs) width = std::max(width, std::min<std::size_t>(r.curve_name.size(), 28));
  const int w = static_cast<int>(width);
  std::snprintf(line, sizeof line, "%-*s %-14s %-6s %8s %8s %8s %10s %10s %7s %10s %10s %9s %9s\n", w, "curve",
                "variant", "scalar", "feed", "T", "e_max", "chord_max", "chord_rms", "over", "fluct_max", "fluct_rms",
                "feed_min", "duration");
  out << line;
  std::snprintf(line, sizeof line, "%-*s %-14s %-6s %8s %8s %8s %10s %10s %7s %10s %10s %9s %9s\n", w, "", "", "",
                "mm/s", "ms", "um", "um", "um", "steps", "", "", "mm/s", "s");
  out << line;
  for (const auto& r : runs) {
    const RunMetrics& m = r.metrics;
    const std::string tol = r.config.chord_tol_mm ? std::to_string(*r.config.chord_tol_mm * 1e3).substr(0, 6) : "-";
    const std::string over = m.steps_over_tol ? std::to_string(*m.steps_over_tol) : "-";
    std::snprintf(line, sizeof line, "%-*s %-14s %-6s %8g %8g %8s %10.4f %10.4f %7s %10.3e %10.3e %9.3f %9.3f\n", w,
                  r.curve_name.substr(0, width).c_str(), source_name(r.config.source).c_str(),
                  scalar_name(source_scalar(r.config.source)), r.config.feed_mm_s, r.config.period_s * 1e3, tol.c_str(),
                  m.chord_error_max_mm * 1e3, m.chord_error_rms_mm * 1e3, over.c_str(), m.feed_fluctuation_max,
                  m.feed_fluctuation_rms, m.feed_min_mm_s, m.duration_s);
    out << line;
  }
}

void print_motion(std::ostream& out, const std::vector<VerifiedRun>& runs) {
  char line[512];
  for (const auto& r : runs) {
    if (!plans_under_motion_limits(r.config.source)) continue;
    const RunMetrics& m = r.metrics;
    const RunConfig& c = r.config;
    std::snprintf(line, sizeof line,
                  "%s %s %g mm/s: time %.4f s, bound %.4f s (%+.1f %%), jerk-limited bound %.4f s (%+.1f %%); "
                  "accel max %.1f / %.6g, jerk max %.6g / "
                  "%.6g, normal accel max %.1f%s; feeds start %.3f, end %.3f mm/s: %s\n",
                  r.curve_name.c_str(), source_name(c.source).c_str(), c.feed_mm_s, m.duration_s, m.time_bound_s,
                  m.time_bound_s > 0 ? 100 * (m.duration_s / m.time_bound_s - 1) : 0.0, m.time_bound_jerk_s,
                  m.time_bound_jerk_s > 0 ? 100 * (m.duration_s / m.time_bound_jerk_s - 1) : 0.0, m.accel_max_mm_s2,
                  c.max_accel_mm_s2, m.jerk_max_mm_s3, c.max_jerk_mm_s3, m.normal_accel_max_mm_s2,
                  c.normal_accel_mm_s2 > 0 ? (" / " + std::to_string(c.normal_accel_mm_s2)).c_str() : "",
                  m.start_feed_mm_s, m.end_feed_mm_s, motion_failures(r).empty() ? "every check holds" : "FAILED");
    out << line;
  }
}

void print_markdown(std::ostream& out, const std::vector<VerifiedRun>& runs) {
  out << "| curve | variant | scalar | feed (mm/s) | T (ms) | e_max (um) | max chord (um) | RMS chord (um) | "
         "steps over tol | max feed fluct. | RMS feed fluct. | min feed (mm/s) | duration (s) | steps |\n"
      << "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  char line[512];
  for (const auto& r : runs) {
    const RunMetrics& m = r.metrics;
    const std::string tol = r.config.chord_tol_mm ? std::to_string(*r.config.chord_tol_mm * 1e3).substr(0, 6) : "-";
    const std::string over = m.steps_over_tol ? std::to_string(*m.steps_over_tol) : "-";
    std::snprintf(line, sizeof line,
                  "| %s | %s | %s | %g | %g | %s | %.4f | %.4f | %s | %.3e | %.3e | %.3f | %.3f | %zu |\n",
                  r.curve_name.c_str(), source_name(r.config.source).c_str(),
                  scalar_name(source_scalar(r.config.source)), r.config.feed_mm_s, r.config.period_s * 1e3, tol.c_str(),
                  m.chord_error_max_mm * 1e3, m.chord_error_rms_mm * 1e3, over.c_str(), m.feed_fluctuation_max,
                  m.feed_fluctuation_rms, m.feed_min_mm_s, m.duration_s, m.steps);
    out << line;
  }
  const auto ctx = run_context();
  out << "\nMeasured by nurbs-verify " << ctx["version"].get<std::string>() << " (commit "
      << ctx["commit"].get<std::string>() << ", " << ctx["compiler"].get<std::string>() << ", "
      << ctx["build_type"].get<std::string>() << ") on " << ctx["cpu"].get<std::string>() << ", "
      << ctx["date_utc"].get<std::string>() << ". Reference: 50-digit arithmetic; arc length by Gauss-Kronrod, "
      << "chord error by root finding with CGAL distances.\n";
}

}  // namespace nurbs_verify
