#include "nurbs_verify/program_figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "nurbs_verify/recorded.hpp"

namespace nurbs_verify {
namespace {

using Point = std::array<double, 3>;

Point point(const nurbs::Vec3<double>& v) { return {v.x, v.y, v.z}; }
Point point(const nurbs_io::StreamSample& s) { return {s.x, s.y, s.z}; }
Point minus(const Point& a, const Point& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Point& a, const Point& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Point& a) { return std::sqrt(dot(a, a)); }

std::string format(const char* spec, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, spec, v);
  return buf;
}

/// A clamped curve's tangent at its end (or start) points along its last (first) two distinct
/// control points (P&T eq. 4.9): no evaluation needed.
Point end_direction(const std::vector<nurbs::Vec3<double>>& p, bool at_end) {
  const std::size_t n = p.size();
  for (std::size_t k = 1; k < n; ++k) {
    const Point d = at_end ? minus(point(p[n - 1]), point(p[n - 1 - k])) : minus(point(p[k]), point(p[0]));
    if (norm(d) > 0) return d;
  }
  return {0, 0, 0};
}

/// Distance from q to the segment [a, b].
double distance_to_chord(const Point& q, const Point& a, const Point& b) {
  const Point ab = minus(b, a), aq = minus(q, a);
  const double len2 = dot(ab, ab);
  const double t = len2 > 0 ? std::clamp(dot(aq, ab) / len2, 0.0, 1.0) : 0.0;
  return norm(minus(aq, {ab[0] * t, ab[1] * t, ab[2] * t}));
}

/// The blend tolerance where move a ends and b begins, as LinuxCNC's planner takes it
/// (tc.c, tcFindBlendTolerance): the smaller of the two moves' tolerances; exact path or stop: 0.
std::optional<double> blend_tolerance(const nurbs_io::PathControl& a, const nurbs_io::PathControl& b) {
  if (a.mode != nurbs_io::PathMode::kBlend || b.mode != nurbs_io::PathMode::kBlend) return 0.0;
  if (a.tolerance_mm && b.tolerance_mm) return std::min(*a.tolerance_mm, *b.tolerance_mm);
  return a.tolerance_mm ? a.tolerance_mm : b.tolerance_mm;
}

bool joined(const nurbs_io::LoadedCurve& a, const nurbs_io::LoadedCurve& b) {
  return norm(minus(point(a.data.control_points.back()), point(b.data.control_points.front()))) <= kJoinedEndsMm;
}

/// The corner's turn between move a's end and move b's start, rad (0 where they are not joined).
double turn_between(const nurbs_io::LoadedCurve& a, const nurbs_io::LoadedCurve& b) {
  if (!joined(a, b)) return 0;
  const Point t0 = end_direction(a.data.control_points, true), t1 = end_direction(b.data.control_points, false);
  return std::acos(std::clamp(dot(t0, t1) / (norm(t0) * norm(t1)), -1.0, 1.0));
}

/// The angle of (a, b) about the origin measured from `start` the way `sweep` turns, in [0, 2 pi).
double turned(double a, double b, double start, double sweep) {
  const double turn = 2 * 3.14159265358979323846;
  double d = std::fmod((sweep >= 0 ? 1 : -1) * (std::atan2(b, a) - start), turn);
  return d < 0 ? d + turn : d;
}

/// Distance from q to a move where it has a closed form (a line; a planar arc), else nothing.
std::optional<double> distance_to_move(const Point& q, const nurbs_io::LoadedCurve& m) {
  if (m.move == nurbs_io::MoveKind::kLine)
    return distance_to_chord(q, point(m.data.control_points.front()), point(m.data.control_points.back()));
  if (m.move != nurbs_io::MoveKind::kArc || !m.arc) return std::nullopt;
  const nurbs_io::ArcGeometry& g = *m.arc;
  const std::size_t a = g.plane == nurbs_io::ArcPlane::kZX ? 2 : g.plane == nurbs_io::ArcPlane::kYZ ? 1 : 0;
  const std::size_t b = g.plane == nurbs_io::ArcPlane::kZX ? 0 : g.plane == nurbs_io::ArcPlane::kYZ ? 2 : 1;
  const std::size_t n = 3 - a - b;
  const Point c = point(g.centre), from = point(g.from);
  const double start = std::atan2(from[b] - c[b], from[a] - c[a]);
  const double qa = q[a] - c[a], qb = q[b] - c[b];
  if (std::abs(g.sweep_rad) >= 2 * 3.14159265358979323846 ||
      turned(qa, qb, start, g.sweep_rad) <= std::abs(g.sweep_rad))
    return std::hypot(std::hypot(qa, qb) - g.radius_mm, q[n] - from[n]);
  return std::min(norm(minus(q, from)), norm(minus(q, point(m.data.control_points.back()))));
}

std::string where(const nurbs_io::PositionStream& stream, std::size_t k) {
  std::string s = "sample " + std::to_string(k + 1);
  if (stream.samples[k].line) s += " (line " + std::to_string(*stream.samples[k].line) + ")";
  return s;
}

void measure_corners(const nurbs_io::Toolpath& program, const nurbs_io::PositionStream& stream,
                     const std::vector<const RecordedSegment*>& matched, const std::vector<BlendReach>& reach,
                     ProgramFigures& out) {
  const auto& segs = program.segments;
  for (std::size_t i = 0; i + 1 < segs.size(); ++i) {
    if (!matched[i] || !matched[i + 1]) continue;
    const double turn = turn_between(segs[i], segs[i + 1]);
    if (!(turn > kCornerMinTurnRad)) continue;
    CornerFigure c;
    c.segment = i;
    c.line = segs[i].last_line;
    c.turn_deg = turn * 180 / 3.14159265358979323846;
    c.point = point(segs[i].data.control_points.back());
    c.tolerance_mm = blend_tolerance(segs[i].path_control, segs[i + 1].path_control);
    // The blend: the samples within twice its reach of the corner (kCornerWindowMinMm at least),
    // each at its distance from the programmed path there (the nearer of the two moves; a NURBS
    // move's own contour error where the sample ran it). Its largest is held to P.
    const RecordedSegment& ra = *matched[i];
    const RecordedSegment& rb = *matched[i + 1];
    const double window = std::max(kCornerWindowMinMm, 2 * std::max(reach[i].end_mm, reach[i + 1].start_mm));
    c.closest_mm = INFINITY;
    for (std::size_t k = ra.first; k <= rb.last; ++k) {
      const Point q = point(stream.samples[k]);
      if (k + 1 <= rb.last)
        c.closest_mm = std::min(c.closest_mm, distance_to_chord(c.point, q, point(stream.samples[k + 1])));
      if (norm(minus(q, c.point)) > window) continue;
      const auto own = [&](const RecordedSegment& r, const nurbs_io::LoadedCurve& m) {
        if (const auto d = distance_to_move(q, m)) return *d;
        return k >= r.first && k <= r.last ? r.contour_mm[k - r.first] : INFINITY;
      };
      const double d = std::min(own(ra, segs[i]), own(rb, segs[i + 1]));
      if (std::isfinite(d) && d >= c.deviation_mm) c.deviation_mm = d, c.nearest_sample = k;
    }
    c.over = c.tolerance_mm && c.deviation_mm > *c.tolerance_mm + kCornerDeviationSlackMm;
    if (c.over)
      out.faults.push_back("line " + std::to_string(c.line) + ": the blend at its end (" + format("%.4g", c.turn_deg) +
                           " deg corner) lies " + format("%.6g mm", c.deviation_mm) +
                           " off the path, over its tolerance " + format("%.6g mm", *c.tolerance_mm) +
                           " (G64 P; ratio " +
                           format("%.3f", *c.tolerance_mm > 0 ? c.deviation_mm / *c.tolerance_mm : INFINITY) +
                           "), at " + where(stream, c.nearest_sample));
    out.corners.push_back(c);
  }
}

void measure_axes(const nurbs_io::PositionStream& stream, const AxisLimits& limits, ProgramFigures& out) {
  const auto& s = stream.samples;
  const double T = stream.period_s;
  for (int a = 0; a < 3; ++a) {
    AxisFigure& f = out.axes[static_cast<std::size_t>(a)];
    f.axis = static_cast<char>('X' + a);
    const auto x = [&](std::size_t k) { return point(s[k])[static_cast<std::size_t>(a)]; };
    for (std::size_t k = 1; k < s.size(); ++k) {
      // Backward differences of the commanded positions, each at the sample it ends on.
      const double v = std::abs(x(k) - x(k - 1)) / T;
      if (v > f.velocity_max_mm_s) f.velocity_max_mm_s = v, f.velocity_at = k;
      if (k < 2) continue;
      const double acc = std::abs(x(k) - 2 * x(k - 1) + x(k - 2)) / (T * T);
      if (acc > f.accel_max_mm_s2) f.accel_max_mm_s2 = acc, f.accel_at = k;
      if (k < 3) continue;
      const double jerk = std::abs(x(k) - 3 * x(k - 1) + 3 * x(k - 2) - x(k - 3)) / (T * T * T);
      if (jerk > f.jerk_max_mm_s3) f.jerk_max_mm_s3 = jerk, f.jerk_at = k;
    }
    const auto check = [&](const std::optional<double>& limit, double value, std::size_t at, const char* what,
                           const char* unit) {
      if (limit && value > *limit * (1 + kAxisLimitSlack))
        out.faults.push_back(std::string("axis ") + f.axis + ": " + what + " " + format("%.6g", value) + " " + unit +
                             " over its limit " + format("%.6g", *limit) + " (" + limits.source + "), at " +
                             where(stream, at));
    };
    check(limits.velocity_mm_s[static_cast<std::size_t>(a)], f.velocity_max_mm_s, f.velocity_at, "velocity", "mm/s");
    check(limits.accel_mm_s2[static_cast<std::size_t>(a)], f.accel_max_mm_s2, f.accel_at, "acceleration", "mm/s^2");
    check(limits.jerk_mm_s3[static_cast<std::size_t>(a)], f.jerk_max_mm_s3, f.jerk_at, "jerk", "mm/s^3");
  }
}

void measure_passes(const nurbs_io::Toolpath& program, const nurbs_io::PositionStream& stream,
                    const std::vector<const RecordedSegment*>& matched, double accel, ProgramFigures& out) {
  const auto& segs = program.segments;
  const auto feed_of = [&](std::size_t i) { return matched[i]->run.config.feed_mm_s; };
  std::optional<PassFigure> pass;
  double first_feed = 0, first_length = 0, last_feed = 0, last_length = 0;
  const auto close = [&] {
    if (!pass) return;
    // Rest to F over F^2 / (2 A) costs F / (2 A) more than at F; likewise the stop. Only where
    // the stream starts (ends) the pass from rest: its step there at most 2 A T^2 (a pass a
    // rapid blends into starts at speed).
    const double T = stream.period_s;
    const auto slow = [&](std::size_t k, std::size_t next) {
      return next >= stream.samples.size() ||
             norm(minus(point(stream.samples[next]), point(stream.samples[k]))) <= 2 * accel * T * T;
    };
    const std::size_t first = matched[pass->first_segment]->first, last = matched[pass->last_segment]->last;
    if (accel > 0 && (first == 0 || slow(first - 1, first)) && slow(last, last + 1) &&
        first_length >= first_feed * first_feed / accel && last_length >= last_feed * last_feed / accel)
      pass->bound_s += first_feed / (2 * accel) + last_feed / (2 * accel);
    if (pass->time_s < pass->bound_s - stream.period_s)
      out.faults.push_back("moves " + std::to_string(pass->first_segment + 1) + "-" +
                           std::to_string(pass->last_segment + 1) + ": the stream took " +
                           format("%.6g s", pass->time_s) + ", less than " + format("%.6g s", pass->bound_s) +
                           " at their F: it ran faster than F");
    out.passes.push_back(*pass);
    pass.reset();
  };
  for (std::size_t i = 0; i < segs.size(); ++i) {
    if (!matched[i]) {
      close();
      continue;
    }
    const RecordedSegment& r = *matched[i];
    if (pass && !(matched[i - 1] && joined(segs[i - 1], segs[i]))) close();
    // The stream's own path over the move (its polyline, never longer than what it travelled),
    // in a pass from where the move before it ended: the samples between them (a blend the
    // stream's lines leave to neither) count, and those two moves share count once
    // (Recorded.ALoopsMovesOnOneLineAreSplitByGeometry).
    const std::size_t from = pass ? matched[pass->last_segment]->last : r.first;
    double length = 0;
    for (std::size_t k = from; k < r.last; ++k)
      length += norm(minus(point(stream.samples[k + 1]), point(stream.samples[k])));
    if (!pass) {
      pass.emplace();
      pass->first_segment = i;
      first_feed = feed_of(i), first_length = length;
    }
    pass->last_segment = i;
    pass->length_mm += length;
    pass->bound_s += length / feed_of(i);
    pass->time_s = static_cast<double>(r.last - matched[pass->first_segment]->first) * stream.period_s;
    last_feed = feed_of(i), last_length = length;
  }
  close();
}

}  // namespace

std::vector<BlendReach> blend_reach(const nurbs_io::Toolpath& program) {
  const auto& segs = program.segments;
  std::vector<BlendReach> out(segs.size());
  for (std::size_t i = 0; i + 1 < segs.size(); ++i) {
    const double turn = turn_between(segs[i], segs[i + 1]);
    if (!(turn > kCornerMinTurnRad)) continue;
    const std::optional<double> tol = blend_tolerance(segs[i].path_control, segs[i + 1].path_control);
    if (tol && *tol == 0) continue;
    const double shorter = std::min(nurbs_io::control_polygon_length(segs[i].data.control_points),
                                    nurbs_io::control_polygon_length(segs[i + 1].data.control_points));
    const double theta = (3.14159265358979323846 - turn) / 2;
    const double reach = tol ? std::min(shorter, std::cos(theta) * *tol / (1 - std::sin(theta))) : shorter;
    out[i].end_mm = reach;
    out[i + 1].start_mm = reach;
  }
  return out;
}

bool AxisLimits::any() const {
  for (std::size_t a = 0; a < 3; ++a)
    if (velocity_mm_s[a] || accel_mm_s2[a] || jerk_mm_s3[a]) return true;
  return false;
}

AxisLimits read_ini_axis_limits(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw AxisLimitsError(path + ": cannot read the INI file");
  AxisLimits limits;
  limits.source = path;
  std::string line, section;
  double scale = 1;
  std::size_t number = 0;
  struct Found {
    int axis;
    int kind;
    double value;
    std::size_t line;
  };
  std::vector<Found> found;
  while (std::getline(in, line)) {
    if (++number > 100000 || line.size() > 4096)
      throw AxisLimitsError(path + ":" + std::to_string(number) + ": not an INI file");
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#' || line[first] == ';') continue;
    line = line.substr(first, line.find_last_not_of(" \t\r") - first + 1);
    if (line[0] == '[') {
      section = line.substr(1, line.find(']') - 1);
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    std::string key = line.substr(0, eq), value = line.substr(eq + 1);
    key = key.substr(0, key.find_last_not_of(" \t") + 1);
    value = value.substr(std::min(value.size(), value.find_first_not_of(" \t")));
    const auto bad = [&] {
      throw AxisLimitsError(path + ":" + std::to_string(number) + ": [" + section + "] " + key + " = '" + value +
                            "' is not a positive number");
    };
    if (section == "TRAJ" && key == "LINEAR_UNITS") {
      if (value == "inch" || value == "in") scale = 25.4;
      continue;
    }
    if (section.size() != 6 || section.rfind("AXIS_", 0) != 0) continue;
    const int axis = section[5] - 'X';
    if (axis < 0 || axis > 2) continue;
    const int kind = key == "MAX_VELOCITY" ? 0 : key == "MAX_ACCELERATION" ? 1 : key == "MAX_JERK" ? 2 : -1;
    if (kind < 0) continue;
    std::istringstream parse(value);
    double v = 0;
    if (!(parse >> v) || !(parse >> std::ws).eof() || !std::isfinite(v) || !(v > 0)) bad();
    found.push_back({axis, kind, v, number});
  }
  for (const Found& f : found) {
    auto& slot = f.kind == 0 ? limits.velocity_mm_s : f.kind == 1 ? limits.accel_mm_s2 : limits.jerk_mm_s3;
    slot[static_cast<std::size_t>(f.axis)] = f.value * scale;
  }
  if (!limits.any())
    throw AxisLimitsError(path + ": no [AXIS_X], [AXIS_Y] or [AXIS_Z] MAX_VELOCITY or MAX_ACCELERATION");
  return limits;
}

ProgramFigures measure_program(const nurbs_io::Toolpath& program, const nurbs_io::PositionStream& stream,
                               const RecordedRun& run, const std::vector<BlendReach>& reach, const AxisLimits& limits,
                               double accel_mm_s2) {
  ProgramFigures out;
  out.limits = limits;
  std::vector<const RecordedSegment*> matched(program.segments.size(), nullptr);
  for (const auto& r : run.segments) matched[r.segment] = &r;
  measure_corners(program, stream, matched, reach, out);
  measure_axes(stream, limits, out);
  measure_passes(program, stream, matched, accel_mm_s2, out);
  return out;
}

}  // namespace nurbs_verify
