#include "nurbs_verify/program_figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "nurbs_io/curve_file.hpp"
#include "nurbs_io/read_file.hpp"
#include "nurbs_verify/recorded.hpp"
#include "nurbs_verify/stream_path.hpp"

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

/// Distance from q to the segment [a, b].
double distance_to_chord(const Point& q, const Point& a, const Point& b) {
  const Point ab = minus(b, a), aq = minus(q, a);
  const double len2 = dot(ab, ab);
  const double t = len2 > 0 ? std::clamp(dot(aq, ab) / len2, 0.0, 1.0) : 0.0;
  return norm(minus(aq, {ab[0] * t, ab[1] * t, ab[2] * t}));
}

std::string where(const nurbs_io::PositionStream& stream, std::size_t k) {
  std::string s = "sample " + std::to_string(k + 1);
  if (stream.samples[k].line) s += " (line " + std::to_string(*stream.samples[k].line) + ")";
  return s;
}

/// Each sample's progress along the path, running maximum (non-decreasing over the stream: a
/// corner's samples are found by bisection).
std::vector<double> running_progress(const StreamPath& path, const StreamMatch& match) {
  std::vector<double> out(match.samples.size());
  double top = -INFINITY;
  for (std::size_t k = 0; k < out.size(); ++k) {
    const SampleMatch& m = match.samples[k];
    if (m.state == SampleState::kOnPath) {
      const PathMove& move = path.moves()[m.move];
      top = std::max(top, move.s_begin_mm + m.fraction * move.length_mm);
    }
    out[k] = top;
  }
  return out;
}

double progress_of(const StreamPath& path, const SampleMatch& m) {
  const PathMove& move = path.moves()[m.move];
  return move.s_begin_mm + m.fraction * move.length_mm;
}

/// Every corner's blend: the samples whose feet lie within its window along the path, each at
/// its distance to the path (the union of the moves there), its largest held to the blend
/// tolerance; `in_window` marks the samples a corner judged.
void measure_corners(const StreamPath& path, const nurbs_io::PositionStream& stream, const StreamMatch& match,
                     const std::vector<double>& progress, const std::vector<double>& feed, std::vector<bool>& in_window,
                     ProgramFigures& out) {
  const auto& segs = path.program().segments;
  const std::vector<BlendReach> reach = blend_reach(path.program());
  for (std::size_t i = 0; i + 1 < segs.size(); ++i) {
    const double turn = turn_between(segs[i], segs[i + 1]);
    if (!(turn > kCornerMinTurnRad)) continue;
    CornerFigure c;
    c.segment = i;
    c.line = segs[i].last_line;
    c.turn_deg = turn * 180 / 3.14159265358979323846;
    c.point = point(segs[i].data.control_points.back());
    c.tolerance_mm = blend_tolerance(segs[i].path_control, segs[i + 1].path_control);
    if (c.tolerance_mm && *c.tolerance_mm > 0 && near_mergeable_junction(path.program(), i))
      *c.tolerance_mm +=
          std::min(naive_cam_tolerance(segs[i].path_control), naive_cam_tolerance(segs[i + 1].path_control));
    const double at = path.moves()[i + 1].s_begin_mm;
    const double shorter = std::min(path.moves()[i].length_mm, path.moves()[i + 1].length_mm);
    // The window: twice the blend's reach (a period's travel at least), widened to twice the
    // reach of a round blend as deep as the deepest sample found (tan(t/2) / (1 - cos(t/2)) its
    // depth along a leg), which a blend deeper than promised needs (StreamMatch.ABlendOverP...).
    double window = std::max({kCornerWindowMinMm, 2 * std::max(reach[i].end_mm, reach[i + 1].start_mm),
                              std::max(feed[i], feed[i + 1]) * stream.period_s});
    // At least the last sample before the corner and the first after it (a sharp corner's deep
    // blend keeps its feet far from it).
    const auto after = std::lower_bound(progress.begin(), progress.end(), at);
    if (after != progress.end()) window = std::max(window, *after - at);
    if (after != progress.begin() && std::isfinite(*(after - 1))) window = std::max(window, at - *(after - 1));
    window = std::min(window, std::max(kCornerWindowMinMm, 2 * shorter));
    bool seen = false;
    for (int widen = 0; widen < kCornerWindowWidenings; ++widen) {
      seen = false;
      c.deviation_mm = 0;
      c.closest_mm = INFINITY;
      const auto first = std::lower_bound(progress.begin(), progress.end(), at - window);
      for (auto k = static_cast<std::size_t>(first - progress.begin());
           k < progress.size() && progress[k] <= at + window; ++k) {
        const SampleMatch& m = match.samples[k];
        if (m.state != SampleState::kOnPath || std::abs(progress_of(path, m) - at) > window) continue;
        seen = true;
        in_window[k] = true;
        const Point q = point(stream.samples[k]);
        if (k + 1 < stream.samples.size())
          c.closest_mm = std::min(c.closest_mm, distance_to_chord(c.point, q, point(stream.samples[k + 1])));
        if (m.distance.hi >= c.deviation_mm) c.deviation_mm = m.distance.hi, c.nearest_sample = k;
      }
      const double round = c.deviation_mm * std::tan(turn / 2) / (1 - std::cos(turn / 2));
      const double wider = std::min(2 * round, 2 * shorter);
      if (!(wider > window)) break;
      window = wider;
    }
    if (!seen) continue;  // no sample near it: the stream's coverage says why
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

/// Samples away from every corner farther from the path than their move's tolerance (G64 P, Q;
/// G61's 0): one line for each run of them.
void measure_tolerance(const StreamPath& path, const nurbs_io::PositionStream& stream, const StreamMatch& match,
                       const std::vector<bool>& in_window, ProgramFigures& out) {
  std::optional<std::size_t> first, worst;
  double worst_mm = 0, worst_tol = 0;
  const auto flush = [&](std::size_t last) {
    if (!first) return;
    const std::size_t move = match.samples[*worst].move;
    out.faults.push_back((*first == last ? "sample " + std::to_string(last + 1)
                                         : "samples " + std::to_string(*first + 1) + "-" + std::to_string(last + 1)) +
                         ": the stream lies up to " + format("%.6g mm", worst_mm) + " off the path, over " +
                         move_label(path, move) + "'s tolerance " + format("%.6g mm", worst_tol) + ", at " +
                         where(stream, *worst));
    first.reset();
    worst_mm = 0;
  };
  for (std::size_t k = 0; k < match.samples.size(); ++k) {
    const SampleMatch& m = match.samples[k];
    const std::optional<double>& tol = path.moves()[m.move].tolerance_mm;
    const bool over =
        m.state == SampleState::kOnPath && !in_window[k] && tol && m.distance.lo > *tol + kCornerDeviationSlackMm;
    if (!over) {
      flush(k ? k - 1 : 0);
      continue;
    }
    if (!first) first = k;
    if (m.distance.lo > worst_mm) worst_mm = m.distance.lo, worst = k, worst_tol = *tol;
  }
  flush(match.samples.size() - 1);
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

/// Each pass the stream ran against the time at F: its own polyline over the pass, each step at
/// the F of the move its sample lies on (a blend's shortcut is no faster than F).
void measure_passes(const StreamPath& path, const nurbs_io::PositionStream& stream, const StreamMatch& match,
                    const std::vector<double>& feed, double accel, ProgramFigures& out) {
  const double T = stream.period_s;
  const auto& s = stream.samples;
  for (std::size_t p = 0; p < path.passes().size(); ++p) {
    const PassCoverage& c = match.passes[p];
    if (!c.first_sample || !c.last_sample || *c.last_sample <= *c.first_sample) continue;
    const std::size_t first = *c.first_sample, last = *c.last_sample;
    PassFigure f;
    f.first_segment = path.passes()[p].first;
    f.last_segment = path.passes()[p].last;
    for (std::size_t k = first; k < last; ++k) {
      const double step = norm(minus(point(s[k + 1]), point(s[k])));
      f.length_mm += step;
      f.bound_s += step / feed[match.samples[k].move];
    }
    f.time_s = static_cast<double>(last - first) * T;
    // Rest to F over F^2 / (2 A) costs F / (2 A) more than at F; likewise the stop. Only where
    // the stream starts (ends) the pass from rest: its step there at most 2 A T^2 (a pass a
    // rapid blends into starts at speed).
    const auto slow = [&](std::size_t k, std::size_t next) {
      return next >= s.size() || norm(minus(point(s[next]), point(s[k]))) <= 2 * accel * T * T;
    };
    const double f0 = feed[match.samples[first].move], f1 = feed[match.samples[last].move];
    if (accel > 0 && (first == 0 || slow(first - 1, first)) && slow(last, last + 1) &&
        f.length_mm >= (f0 * f0 + f1 * f1) / (2 * accel))
      f.bound_s += f0 / (2 * accel) + f1 / (2 * accel);
    if (f.time_s < f.bound_s - T)
      out.faults.push_back("moves " + std::to_string(f.first_segment + 1) + "-" + std::to_string(f.last_segment + 1) +
                           ": the stream took " + format("%.6g s", f.time_s) + ", less than " +
                           format("%.6g s", f.bound_s) + " at their F: it ran faster than F");
    out.passes.push_back(f);
  }
}

}  // namespace

bool AxisLimits::any() const {
  for (std::size_t a = 0; a < 3; ++a)
    if (velocity_mm_s[a] || accel_mm_s2[a] || jerk_mm_s3[a]) return true;
  return false;
}

AxisLimits read_ini_axis_limits(const std::string& path) {
  // Read as every input is (a regular file, under a size cap): a FIFO blocked for ever and
  // /dev/zero filled 2 GB (RecordedProgram.AnIniThatIsNoRegularFileIsRefused).
  std::istringstream in;
  try {
    in.str(nurbs_io::read_file_limited(path, kMaxIniBytes, "the INI file"));
  } catch (const nurbs_io::CurveFileError& e) {
    throw AxisLimitsError(e.what());
  }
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

/// A figure that is not finite measures nothing (a sample of 1e300 in a rapid gives an axis an
/// infinite jerk): each one is a fault, whether or not a limit was given
/// (RecordedProgram.FiguresThatAreNotFiniteFail).
void fault_non_finite(ProgramFigures& out) {
  const auto check = [&](double v, const std::string& what) {
    if (!std::isfinite(v)) out.faults.push_back(what + " is " + format("%g", v) + ": not a measurement");
  };
  for (const AxisFigure& f : out.axes) {
    const std::string axis = std::string("axis ") + f.axis + ": ";
    check(f.velocity_max_mm_s, axis + "velocity at sample " + std::to_string(f.velocity_at + 1));
    check(f.accel_max_mm_s2, axis + "acceleration at sample " + std::to_string(f.accel_at + 1));
    check(f.jerk_max_mm_s3, axis + "jerk at sample " + std::to_string(f.jerk_at + 1));
  }
  for (const CornerFigure& c : out.corners) {
    check(c.deviation_mm, "line " + std::to_string(c.line) + ": the blend's deviation");
    check(c.closest_mm, "line " + std::to_string(c.line) + ": the stream's distance from the corner");
  }
  for (const PassFigure& p : out.passes) {
    const std::string pass = "moves " + std::to_string(p.first_segment + 1) + "-" + std::to_string(p.last_segment + 1);
    check(p.length_mm, pass + ": the stream's length");
    check(p.time_s, pass + ": the stream's time");
    check(p.bound_s, pass + ": the time bound");
  }
}

ProgramFigures measure_program(const StreamPath& path, const nurbs_io::PositionStream& stream, const RecordedRun& run,
                               const AxisLimits& limits, double accel_mm_s2) {
  ProgramFigures out;
  out.limits = limits;
  const std::vector<double>& feed = run.feed_mm_s;
  const std::vector<double> progress = running_progress(path, run.match);
  std::vector<bool> in_window(run.match.samples.size(), false);
  measure_corners(path, stream, run.match, progress, feed, in_window, out);
  measure_tolerance(path, stream, run.match, in_window, out);
  measure_axes(stream, limits, out);
  measure_passes(path, stream, run.match, feed, accel_mm_s2, out);
  fault_non_finite(out);
  return out;
}

}  // namespace nurbs_verify
