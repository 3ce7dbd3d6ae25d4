#include "nurbs_verify/path_joints.hpp"

#include <algorithm>
#include <cmath>

namespace nurbs_verify {
namespace {

using Point = std::array<double, 3>;
constexpr double kPi = 3.14159265358979323846;

Point point(const nurbs::Vec3<double>& v) { return {v.x, v.y, v.z}; }
Point minus(const Point& a, const Point& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Point& a, const Point& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Point& a) { return std::sqrt(dot(a, a)); }

}  // namespace

bool joined(const nurbs_io::LoadedCurve& a, const nurbs_io::LoadedCurve& b) {
  return norm(minus(point(a.data.control_points.back()), point(b.data.control_points.front()))) <= kJoinedEndsMm;
}

std::array<double, 3> move_tangent(const nurbs_io::LoadedCurve& m, bool at_end) {
  const auto& p = m.data.control_points;
  const std::size_t n = p.size();
  for (std::size_t k = 1; k < n; ++k) {
    const Point d = at_end ? minus(point(p[n - 1]), point(p[n - 1 - k])) : minus(point(p[k]), point(p[0]));
    if (norm(d) > 0) return d;
  }
  return {0, 0, 0};
}

double turn_between(const nurbs_io::LoadedCurve& a, const nurbs_io::LoadedCurve& b) {
  if (!joined(a, b)) return 0;
  const Point t0 = move_tangent(a, true), t1 = move_tangent(b, false);
  const double n = norm(t0) * norm(t1);
  return n > 0 ? std::acos(std::clamp(dot(t0, t1) / n, -1.0, 1.0)) : 0.0;
}

std::optional<double> blend_tolerance(const nurbs_io::PathControl& a, const nurbs_io::PathControl& b) {
  if (a.mode != nurbs_io::PathMode::kBlend || b.mode != nurbs_io::PathMode::kBlend) return 0.0;
  if (a.tolerance_mm && b.tolerance_mm) return std::min(*a.tolerance_mm, *b.tolerance_mm);
  return a.tolerance_mm ? a.tolerance_mm : b.tolerance_mm;
}

double naive_cam_tolerance(const nurbs_io::PathControl& c) {
  if (c.mode != nurbs_io::PathMode::kBlend) return 0;
  return c.naive_cam_mm ? *c.naive_cam_mm : c.tolerance_mm.value_or(0.0);
}

bool mergeable_junction(const nurbs_io::Toolpath& program, std::size_t j) {
  const auto& segs = program.segments;
  if (j + 1 >= segs.size()) return false;
  const nurbs_io::LoadedCurve &a = segs[j], &b = segs[j + 1];
  if (a.move != nurbs_io::MoveKind::kLine || b.move != nurbs_io::MoveKind::kLine || !joined(a, b)) return false;
  const double q = std::min(naive_cam_tolerance(a.path_control), naive_cam_tolerance(b.path_control));
  if (!(q > 0)) return false;
  const Point s = point(a.data.control_points.front()), p = point(a.data.control_points.back()),
              e = point(b.data.control_points.back());
  const Point se = minus(e, s), sp = minus(p, s);
  const double len2 = dot(se, se);
  const double t = len2 > 0 ? std::clamp(dot(sp, se) / len2, 0.0, 1.0) : 0.0;
  return norm(minus(sp, {se[0] * t, se[1] * t, se[2] * t})) <= q;
}

bool near_mergeable_junction(const nurbs_io::Toolpath& program, std::size_t j) {
  return (j > 0 && mergeable_junction(program, j - 1)) || mergeable_junction(program, j) ||
         mergeable_junction(program, j + 1);
}

double blend_reach_at(double turn_rad, double tolerance_mm) {
  const double theta = (kPi - turn_rad) / 2;
  const double gap = 1 - std::sin(theta);
  return gap > 0 ? std::cos(theta) * tolerance_mm / gap : INFINITY;
}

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
    // LinuxCNC's tcFindBlendTolerance: a blend cuts a corner by at most a quarter of the shorter
    // move (kBlendLengthRatio), by P where that is less.
    const double cut = std::min(tol ? *tol : INFINITY, kBlendLengthRatio * shorter);
    const double reach = std::min(shorter, blend_reach_at(turn, cut));
    out[i].end_mm = out[i + 1].start_mm = reach;
    out[i].end_cut_mm = out[i + 1].start_cut_mm = cut;
  }
  return out;
}

}  // namespace nurbs_verify
