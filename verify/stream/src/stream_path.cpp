#include "nurbs_verify/stream_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include "nurbs_verify/certified_foot.hpp"
#include "nurbs_verify/foot_point.hpp"

namespace nurbs_verify {
namespace {

using Point = std::array<double, 3>;
constexpr double kPi = 3.14159265358979323846;
/// An arc's sweep from which on its ends are one point (within a double's rounding of 2 pi).
constexpr double kWholeTurnRad = 2 * kPi * (1 - 1e-12);

Point vec_point(const nurbs::Vec3<double>& v) { return {v.x, v.y, v.z}; }
double distance(const Point& a, const Point& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

double get(const Point& p, int axis) { return p[static_cast<std::size_t>(axis)]; }

/// The arc's closed form, where its end lies on its start's circle (else none: a spiral).
std::optional<PlanarArc> closed_arc(const nurbs_io::LoadedCurve& m) {
  if (m.move != nurbs_io::MoveKind::kArc || !m.arc || m.arc->rise_mm != 0) return std::nullopt;
  const nurbs_io::ArcGeometry& g = *m.arc;
  PlanarArc a;
  a.centre = vec_point(g.centre);
  a.axes = nurbs_io::plane_axes(g.plane);
  a.radius_mm = g.radius_mm;
  a.sweep_rad = g.sweep_rad;
  a.from = vec_point(g.from);
  a.to = vec_point(g.to);
  const auto radius_of = [&](const Point& p) {
    return std::hypot(get(p, a.axes[0]) - get(a.centre, a.axes[0]), get(p, a.axes[1]) - get(a.centre, a.axes[1]));
  };
  // A whole circle's ends are one point: its NURBS's search tells them apart by continuity.
  if (!(std::abs(a.sweep_rad) < kWholeTurnRad) ||
      !(std::abs(radius_of(a.to) - a.radius_mm) <= kArcEndOnCircleRelTol * a.radius_mm) ||
      get(a.to, a.axes[2]) != get(a.from, a.axes[2]))
    return std::nullopt;
  a.start_angle_rad =
      std::atan2(get(a.from, a.axes[1]) - get(a.centre, a.axes[1]), get(a.from, a.axes[0]) - get(a.centre, a.axes[0]));
  return a;
}

}  // namespace

/// A move's reference, and for a NURBS or helix its nearest-point search and progress scale.
struct StreamPath::Curve {
  Curve(const nurbs_io::LoadedCurve& seg, ReferenceTier tier) : ref(make_reference(seg)) {
    if (tier != ReferenceTier::kCertified) return;
    helix = make_certified_helix(seg);
    if (helix) return;
    certified_curve.emplace(make_certified(seg.data));
    certified.emplace(*certified_curve);
  }
  ReferenceCurve ref;
  std::optional<CertifiedCurve> certified_curve;
  std::optional<CertifiedFootFinder> certified;
  std::optional<CertifiedHelix> helix;  ///< a helix's certified tier, its own foot search
  std::once_flag mp50_built;
  std::optional<FootPointFinder> mp50;
  std::vector<double> u_table, s_table;  ///< the progress scale: arc length (mm) at parameters

  const FootPointFinder& fifty_digit() {
    std::call_once(mp50_built, [&] { mp50.emplace(ref); });
    return *mp50;
  }
};

StreamPath::StreamPath(const nurbs_io::Toolpath& program, ReferenceTier tier)
    : program_(program), tier_(tier), curves_(program.segments.size()) {
  const auto& segs = program.segments;
  const std::vector<BlendReach> reach = blend_reach(program);
  double s = 0;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const nurbs_io::LoadedCurve& seg = segs[i];
    PathMove m;
    const auto& cp = seg.data.control_points;
    m.start = vec_point(cp.front());
    m.end = vec_point(cp.back());
    m.u_begin = seg.data.knots[static_cast<std::size_t>(seg.data.degree)];
    m.u_end = seg.data.knots[seg.data.knots.size() - 1 - static_cast<std::size_t>(seg.data.degree)];
    m.box_min = m.box_max = m.start;
    for (const auto& p : cp)
      for (std::size_t a = 0; a < 3; ++a) {
        m.box_min[a] = std::min(m.box_min[a], vec_point(p)[a] - seg.fit_distance_mm);
        m.box_max[a] = std::max(m.box_max[a], vec_point(p)[a] + seg.fit_distance_mm);
      }
    if (seg.move == nurbs_io::MoveKind::kLine && cp.size() == 2 && seg.data.degree == 1) {
      m.geometry = MoveGeometry::kLine;
      m.length_mm = distance(m.start, m.end);
    } else if (const auto arc = closed_arc(seg)) {
      m.geometry = MoveGeometry::kArc;
      m.arc = *arc;
      m.length_mm = arc->radius_mm * std::abs(arc->sweep_rad);
    } else {
      m.geometry = MoveGeometry::kCurve;
      prepare(i);
      m.length_mm = curves_[i]->s_table.back();
    }
    // Its pass: a new one where it does not start where the move before it ended.
    if (i == 0 || !joined(segs[i - 1], seg)) passes_.push_back({i, i, s, s, 0, 0});
    m.pass = passes_.size() - 1;
    m.s_begin_mm = s;
    s += m.length_mm;
    passes_.back().last = i;
    passes_.back().s_end_mm = s;
    // What its path control promises (tolerance) and lets a blend without P reach (on_path_mm).
    const nurbs_io::PathControl& pc = seg.path_control;
    const bool mergeable = (i > 0 && mergeable_junction(program, i - 1)) || mergeable_junction(program, i);
    if (pc.mode != nurbs_io::PathMode::kBlend)
      m.tolerance_mm = 0.0;
    else if (pc.tolerance_mm)
      m.tolerance_mm = *pc.tolerance_mm + (mergeable ? naive_cam_tolerance(pc) : 0.0);
    const auto free_blend = [&](std::size_t a, std::size_t b) {
      return !blend_tolerance(segs[a].path_control, segs[b].path_control);
    };
    if (i > 0 && free_blend(i - 1, i))
      m.free_blend_start_mm = reach[i].start_mm, m.free_cut_start_mm = reach[i].start_cut_mm;
    if (i + 1 < segs.size() && free_blend(i, i + 1))
      m.free_blend_end_mm = reach[i].end_mm, m.free_cut_end_mm = reach[i].end_cut_mm;
    moves_.push_back(m);
  }
  // A pass's ends meet rapids, which a blend may join: the reach of a blend with the straight
  // rapid to the next pass (from the one before), at the pass's G64 P (its last move's length without P).
  for (std::size_t p = 0; p < passes_.size(); ++p) {
    PathPass& pass = passes_[p];
    if (p + 1 < passes_.size() && program.segments[pass.last].first_line)
      pass.end_reach_mm = rapid_blend_reach(pass.last, moves_[passes_[p + 1].first].start, true);
    if (p > 0 && program.segments[pass.first].first_line)
      pass.start_reach_mm = rapid_blend_reach(pass.first, moves_[passes_[p - 1].last].end, false);
  }
}

StreamPath::~StreamPath() = default;

double StreamPath::rapid_blend_reach(std::size_t i, const std::array<double, 3>& other, bool at_end) const {
  const nurbs_io::PathControl& pc = program_.segments[i].path_control;
  const Point& end = at_end ? moves_[i].end : moves_[i].start;
  if (pc.mode != nurbs_io::PathMode::kBlend || distance(end, other) <= kJoinedEndsMm) return 0;
  const double length = moves_[i].length_mm;
  // A quarter of the shorter of the move and the rapid (taken straight) at most.
  const double cut = std::min(pc.tolerance_mm ? *pc.tolerance_mm : INFINITY,
                              kBlendLengthRatio * std::min(length, distance(end, other)));
  const Point rapid = at_end ? Point{other[0] - end[0], other[1] - end[1], other[2] - end[2]}
                             : Point{end[0] - other[0], end[1] - other[1], end[2] - other[2]};
  const Point tangent = move_tangent(program_.segments[i], at_end);
  const double nr = std::hypot(rapid[0], rapid[1], rapid[2]), nt = std::hypot(tangent[0], tangent[1], tangent[2]);
  const double cosine = (rapid[0] * tangent[0] + rapid[1] * tangent[1] + rapid[2] * tangent[2]) / (nr * nt);
  const double turn = nt > 0 ? std::acos(std::clamp(cosine, -1.0, 1.0)) : kPi / 2;
  return std::min(length, blend_reach_at(turn, cut));
}

void StreamPath::prepare(std::size_t i) const {
  if (curves_[i]) return;
  const nurbs_io::LoadedCurve& seg = program_.segments[i];
  auto c = std::make_unique<Curve>(seg, tier_);
  if (i >= moves_.size() || moves_[i].geometry == MoveGeometry::kCurve) {
    // The progress scale: the polyline through kCurveProgressPointsPerSpan points a span, in
    // doubles where the certified tier has the curve (a helix's fit: within its bound of it).
    const auto& bp = c->ref.breakpoints();
    const CertifiedCurve* fit = c->helix ? &c->helix->fit() : c->certified_curve ? &*c->certified_curve : nullptr;
    Point previous{};
    double s = 0;
    for (std::size_t k = 0; k + 1 < bp.size(); ++k)
      for (int j = k == 0 ? 0 : 1; j <= kCurveProgressPointsPerSpan; ++j) {
        const Real u = bp[k] + (bp[k + 1] - bp[k]) * j / kCurveProgressPointsPerSpan;
        Point q;
        if (fit) {
          const IntervalRounding upward;
          q = fit->point_near(u.convert_to<double>());
        } else {
          const RealVec3 p = c->ref.point(u);
          q = {p.x.convert_to<double>(), p.y.convert_to<double>(), p.z.convert_to<double>()};
        }
        if (!c->u_table.empty()) s += distance(previous, q);
        c->u_table.push_back(u.convert_to<double>());
        c->s_table.push_back(s);
        previous = q;
      }
  }
  curves_[i] = std::move(c);
}

const ReferenceCurve& StreamPath::reference(std::size_t i) const {
  prepare(i);
  return curves_[i]->ref;
}

double StreamPath::progress_mm(const PathFoot& f) const {
  const PathMove& m = moves_[f.move];
  return m.s_begin_mm + f.fraction * m.length_mm;
}

double StreamPath::on_path_mm(const PathFoot& f) const {
  const PathMove& m = moves_[f.move];
  const double from_start = f.fraction * m.length_mm, to_end = (1 - f.fraction) * m.length_mm;
  return kOffPathMm + m.tolerance_mm.value_or(0.0) +
         std::max(from_start <= m.free_blend_start_mm ? m.free_cut_start_mm : 0.0,
                  to_end <= m.free_blend_end_mm ? m.free_cut_end_mm : 0.0);
}

double StreamPath::box_distance(std::size_t i, const std::array<double, 3>& q) const {
  const PathMove& m = moves_[i];
  double sq = 0;
  for (std::size_t a = 0; a < 3; ++a) {
    const double d = std::max({m.box_min[a] - q[a], 0.0, q[a] - m.box_max[a]});
    sq += d * d;
  }
  return std::sqrt(sq);
}

double StreamPath::arc_u(std::size_t i, double fraction) const {
  const PathMove& m = moves_[i];
  const auto& knots = program_.segments[i].data.knots;
  const std::size_t pieces = (knots.size() - 4) / 2;
  const double at = std::clamp(fraction, 0.0, 1.0) * static_cast<double>(pieces);
  const std::size_t k = std::min(pieces - 1, static_cast<std::size_t>(at));
  const double theta = std::abs(m.arc.sweep_rad) / static_cast<double>(pieces) / 2;  // the piece's half angle
  const double psi = (2 * (at - static_cast<double>(k)) - 1) * theta;
  const double t = (std::tan(psi / 2) / std::tan(theta / 2) + 1) / 2;
  const double a = knots[2 + 2 * k], b = knots[3 + 2 * k];
  return std::clamp(a + t * (b - a), a, b);
}

std::array<double, 3> StreamPath::point(std::size_t i, double fraction) const {
  const PathMove& m = moves_[i];
  if (m.geometry == MoveGeometry::kLine) {
    return {m.start[0] + fraction * (m.end[0] - m.start[0]), m.start[1] + fraction * (m.end[1] - m.start[1]),
            m.start[2] + fraction * (m.end[2] - m.start[2])};
  }
  if (m.geometry == MoveGeometry::kArc) {
    const double angle = m.arc.start_angle_rad + fraction * m.arc.sweep_rad;
    Point p = m.arc.from;
    p[static_cast<std::size_t>(m.arc.axes[0])] = get(m.arc.centre, m.arc.axes[0]) + m.arc.radius_mm * std::cos(angle);
    p[static_cast<std::size_t>(m.arc.axes[1])] = get(m.arc.centre, m.arc.axes[1]) + m.arc.radius_mm * std::sin(angle);
    return p;
  }
  prepare(i);
  const Curve& c = *curves_[i];
  const double s = std::clamp(fraction, 0.0, 1.0) * c.s_table.back();
  const auto it = std::lower_bound(c.s_table.begin(), c.s_table.end(), s);
  const std::size_t k =
      std::clamp<std::size_t>(static_cast<std::size_t>(it - c.s_table.begin()), 1, c.s_table.size() - 1);
  const double ds = c.s_table[k] - c.s_table[k - 1];
  const double u = c.u_table[k - 1] + (ds > 0 ? (s - c.s_table[k - 1]) / ds : 0) * (c.u_table[k] - c.u_table[k - 1]);
  const RealVec3 p = c.ref.point(Real(u));
  return {p.x.convert_to<double>(), p.y.convert_to<double>(), p.z.convert_to<double>()};
}

PathFoot StreamPath::foot(std::size_t i, const std::array<double, 3>& q, double hint) const {
  const PathMove& m = moves_[i];
  PathFoot f;
  f.move = i;
  if (m.geometry == MoveGeometry::kLine) {
    const MoveFoot lf = line_foot(m.start, m.end, q);
    f.fraction = lf.fraction;
    f.u = m.u_begin + lf.fraction * (m.u_end - m.u_begin);
    f.distance = lf.distance;
    return f;
  }
  if (m.geometry == MoveGeometry::kArc) {
    const MoveFoot af = arc_foot(m.arc, q);
    f.fraction = af.fraction;
    f.u = arc_u(i, af.fraction);
    f.distance = af.distance;
    return f;
  }
  prepare(i);
  Curve& c = *curves_[i];
  // Of the places the curve passes q as closely (a closed curve's ends), the one nearest the hint.
  struct Tie {
    double u;
    Enclosure d;
  };
  std::vector<Tie> ties;
  if (c.certified || c.helix) {
    const auto decides = [](const std::vector<CertifiedFoot>& places) {
      return !places.empty() && std::all_of(places.begin(), places.end(),
                                            [](const CertifiedFoot& p) { return decides_error(p.distance); });
    };
    auto places = c.helix ? c.helix->closest_ties(q, kFootTieMm) : c.certified->closest_ties(q, kFootTieMm, hint);
    if (!decides(places) && c.certified) {  // the same search in the wide arithmetic
      auto wide = c.certified->closest_ties(q, kFootTieMm, hint, IntervalPrecision::kWide);
      if (decides(wide)) places = std::move(wide), f.by_wide = true;
    }
    bool keep = decides(places);
    std::vector<FootPoint> mp50;
    if (!keep) {
      mp50 = c.fifty_digit().closest_ties(q);
      // Its closest point closer than the 50-digit search's, which can miss the global minimum
      // (CertifiedTier.SeededRandomCurvesFeetHoldTheFiftyDigitDistance): kept.
      keep = !places.empty() && Real(places.front().distance.hi) < mp50.front().distance;
    }
    if (keep) {
      for (const auto& p : places) ties.push_back({p.u, p.distance});
    } else {
      f.by_fallback = true, f.by_wide = false;
      for (const auto& p : mp50) {
        const double d = p.distance.convert_to<double>();
        ties.push_back({p.u.convert_to<double>(), {d, d}});
      }
    }
  } else {
    for (const auto& p : c.fifty_digit().closest_ties(q)) {
      const double d = p.distance.convert_to<double>();
      ties.push_back({p.u.convert_to<double>(), {d, d}});
    }
  }
  // Without a hint (the stream enters the move), the place nearest the move's start.
  const Tie* pick = &ties.front();
  for (const auto& t : ties)
    if (std::isfinite(hint) ? std::abs(t.u - hint) < std::abs(pick->u - hint) : t.u < pick->u) pick = &t;
  f.u = pick->u;
  f.distance = pick->d;
  const auto it = std::lower_bound(c.u_table.begin(), c.u_table.end(), f.u);
  const std::size_t k =
      std::clamp<std::size_t>(static_cast<std::size_t>(it - c.u_table.begin()), 1, c.u_table.size() - 1);
  const double du = c.u_table[k] - c.u_table[k - 1];
  const double s = c.s_table[k - 1] + (du > 0 ? (f.u - c.u_table[k - 1]) / du : 0) * (c.s_table[k] - c.s_table[k - 1]);
  f.fraction = c.s_table.back() > 0 ? std::clamp(s / c.s_table.back(), 0.0, 1.0) : 0.0;
  return f;
}

}  // namespace nurbs_verify
