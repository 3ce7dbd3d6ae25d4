#include "nurbs_verify/run_gates.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "nurbs_verify/gates.hpp"
#include "nurbs_verify/run_output.hpp"

namespace nurbs_verify {
namespace {

/// Appends "what got unit (limit L)" to out unless ok.
void check(std::vector<std::string>& out, bool ok, const std::string& what, double got, double limit,
           const char* unit) {
  if (ok) return;
  char line[256];
  std::snprintf(line, sizeof line, "%s %.6g %s (limit %.6g)", what.c_str(), got, unit, limit);
  out.push_back(line);
}

}  // namespace

std::vector<std::string> motion_failures(const VerifiedRun& r) {
  using namespace gates;
  const RunMetrics& m = r.metrics;
  const RunConfig& c = r.config;
  std::vector<std::string> out;
  // Each limit the run was planned under (a planner plug-in may keep some only: the others are 0).
  const double accel_limit = kAccelLimitFactor * c.max_accel_mm_s2;
  if (c.max_accel_mm_s2 > 0)
    check(out, m.accel_max_mm_s2 <= accel_limit, "tangential acceleration", m.accel_max_mm_s2, accel_limit, "mm/s^2");
  const double jerk_limit = kJerkLimitFactor * c.max_jerk_mm_s3;
  if (c.max_jerk_mm_s3 > 0) check(out, m.jerk_max_mm_s3 <= jerk_limit, "jerk", m.jerk_max_mm_s3, jerk_limit, "mm/s^3");
  if (c.chord_tol_mm)
    check(out, m.chord_error_max_mm <= *c.chord_tol_mm, "chord error", m.chord_error_max_mm, *c.chord_tol_mm, "mm");
  check(out, m.actual_feed_max_mm_s <= c.feed_mm_s * (1 + kFeedLimitRelTol), "feed", m.actual_feed_max_mm_s,
        c.feed_mm_s, "mm/s");
  if (c.normal_accel_mm_s2 > 0) {
    const double normal_limit = kNormalAccelLimitFactor * c.normal_accel_mm_s2;
    check(out, m.normal_accel_max_mm_s2 <= normal_limit, "normal acceleration", m.normal_accel_max_mm_s2, normal_limit,
          "mm/s^2");
  }
  // A period's mean feed differs from the feed at its start by at most A T / 2.
  const double slack = c.max_accel_mm_s2 * c.period_s;
  check(out, std::abs(m.start_feed_mm_s - c.start_feed_mm_s) <= slack, "start feed", m.start_feed_mm_s,
        c.start_feed_mm_s, "mm/s");
  check(out, std::abs(m.end_feed_mm_s - c.end_feed_mm_s) <= slack, "end feed", m.end_feed_mm_s, c.end_feed_mm_s,
        "mm/s");
  check(out, m.end_parameter_error == 0, "end parameter off u_end by", m.end_parameter_error, 0, "");
  check(out, m.end_error_mm <= kEndPositionTolMm, "end position off C(u_end) by", m.end_error_mm, kEndPositionTolMm,
        "mm");
  return out;
}

void note_period_faults(std::size_t k, const CommandedPeriod& p, const StepMeasure& s, double period_s,
                        std::vector<PeriodFault>& faults) {
  const auto noted = [&](PeriodRule rule) {
    return std::any_of(faults.begin(), faults.end(), [rule](const PeriodFault& f) { return f.rule == rule; });
  };
  char line[256];
  if (!(std::isfinite(p.u_end) && std::isfinite(p.position.x) && std::isfinite(p.position.y) &&
        std::isfinite(p.position.z) && std::isfinite(p.feed)) &&
      !noted(PeriodRule::kFinite)) {
    std::snprintf(line, sizeof line, "period %zu: non-finite value (u %g, position %g %g %g mm, feed %g mm/s)", k,
                  p.u_end, p.position.x, p.position.y, p.position.z, p.feed);
    faults.push_back({PeriodRule::kFinite, line});
  }
  const double planned = p.feed * period_s;
  if (s.arc_mm > gates::kMaxStepArcFactor * planned && !noted(PeriodRule::kArcWithinFeed)) {
    std::snprintf(line, sizeof line, "period %zu covers %.6g mm, %.3g x its V T of %.6g mm (limit %g x)", k, s.arc_mm,
                  s.arc_mm / planned, planned, gates::kMaxStepArcFactor);
    faults.push_back({PeriodRule::kArcWithinFeed, line});
  }
}

/// A source that commands parameters ends its run on the curve's end, in a LAST period: a run
/// that ends short (or never moves) has not run the curve, whatever its periods measure.
void note_end(const VerifiedRun& r, std::vector<std::string>& out) {
  if (std::holds_alternative<RecordedSource>(r.config.source)) return;  // a stream has its coverage rule
  const RunMetrics& m = r.metrics;
  if (m.steps == 0) {
    out.emplace_back("no period: the run never moved");
    return;
  }
  const double tol = source_scalar(r.config.source) == CoreScalar::kFloat
                         ? gates::kFloatEndParameterRelTol * std::max(1.0, std::abs(m.last_u) + m.end_parameter_error)
                         : 0.0;
  if (m.ends_with_last && m.end_parameter_error <= tol) return;
  char line[256];
  std::snprintf(line, sizeof line,
                "the run stops short of the curve's end (its last period %s at u = %.17g, %.3g from u_end): %.6g mm "
                "of %.6g mm untravelled",
                m.ends_with_last ? "says LAST" : "is not LAST", m.last_u, m.end_parameter_error, m.end_residual_mm,
                m.arc_length_mm);
  out.emplace_back(line);
}

std::vector<std::string> integrity_failures(const VerifiedRun& r) {
  std::vector<std::string> out;
  for (const auto& f : r.period_faults) out.push_back(f.what);
  note_end(r, out);
  for (auto& figure : non_finite_figures(run_to_json(r))) out.push_back(std::move(figure));  // every figure written
  return out;
}

std::vector<std::string> run_failures(const VerifiedRun& r, const GateLimits& limits) {
  const RunMetrics& m = r.metrics;
  std::vector<std::string> out = integrity_failures(r);
  char line[256];
  if (limits.max_chord_error_mm && m.chord_error_max_mm > *limits.max_chord_error_mm) {
    std::snprintf(line, sizeof line, "chord error %g mm exceeds --max-chord-error %g mm", m.chord_error_max_mm,
                  *limits.max_chord_error_mm);
    out.push_back(line);
  }
  if (plans_under_motion_limits(r.config.source))
    for (auto& failure : motion_failures(r)) out.push_back(std::move(failure));
  // A helix's plug-in evaluates the fit it was given, which lies up to its bound off the helix.
  const double position_tol = gates::kPluginPositionTolMm + r.fit_distance_mm;
  if (source_plugin(r.config.source) && m.eval_error_max_mm > position_tol) {
    std::snprintf(line, sizeof line, "commanded position off C(u) by %g mm (limit %g mm)", m.eval_error_max_mm,
                  position_tol);
    out.push_back(line);
  }
  if (limits.max_feed_fluctuation && m.feed_fluctuation_max > *limits.max_feed_fluctuation) {
    std::snprintf(line, sizeof line, "feed fluctuation %g exceeds --max-feed-fluctuation %g", m.feed_fluctuation_max,
                  *limits.max_feed_fluctuation);
    out.push_back(line);
  }
  return out;
}

std::string describe_run(const VerifiedRun& r) {
  char feed[32];  // as typed (100, 1e+300), not to_string's six decimals of every digit
  std::snprintf(feed, sizeof feed, "%g", r.config.feed_mm_s);
  return r.curve_name + " " + source_name(r.config.source) + " " + scalar_name(source_scalar(r.config.source)) +
         " at " + feed + " mm/s";
}

}  // namespace nurbs_verify
