#include "nurbs_verify/certified_helix.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

#include "foot_places.hpp"
#include "nurbs_verify/certified_chord.hpp"
#include "nurbs_verify/certified_helix_piece.hpp"
#include "nurbs_verify/certified_model.hpp"
#include "nurbs_verify/certified_trig.hpp"

namespace nurbs_verify {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
/// Parts the step's length may be cut into (eight times more each round) before it is left open.
constexpr int kHelixLengthMaxParts = 512;

/// A plane vector (the helix's first two axes), enclosed.
struct Planar {
  Interval x, y;
};
Interval cross(const Planar& p, const Planar& q) { return p.x * q.y - p.y * q.x; }
Interval dot(const Planar& p, const Planar& q) { return p.x * q.x + p.y * q.y; }
Interval norm(const Planar& p) { return sqrt(boost::numeric::square(p.x) + boost::numeric::square(p.y)); }

const Interval& component(const IntervalVec3& v, int i) { return i == 0 ? v.x : i == 1 ? v.y : v.z; }
Interval& component(IntervalVec3& v, int i) { return i == 0 ? v.x : i == 1 ? v.y : v.z; }

Enclosure enclose(const Interval& i) { return {i.lower(), i.upper()}; }

/// The length of the turn from 0 to dphi: |H'| = g(phi) = sqrt((r_a + r' phi)^2 + r'^2 + n'^2) is
/// convex, so over each part of a cut into n, |h| g(mid) <= length <= |h| (g(ends)) / 2.
Enclosure turn_length(const Interval& r_a, const Interval& dr, const Interval& dn, const Interval& dphi) {
  const Interval c2 = boost::numeric::square(dr) + boost::numeric::square(dn);
  const auto g = [&](const Interval& phi) { return sqrt(boost::numeric::square(r_a + dr * phi) + c2); };
  Enclosure out{kNaN, kNaN};
  for (int parts = 1; parts <= kHelixLengthMaxParts; parts *= 8) {
    const Interval h = dphi / Interval(double(parts)), width = abs(h);
    Interval lo(0.0), hi(0.0);
    Interval g_prev = g(Interval(0.0));
    for (int i = 0; i < parts; ++i) {
      const Interval g_next = g(h * Interval(double(i + 1)));
      lo += width * g(h * Interval(i + 0.5));
      hi += width * (g_prev + g_next) / Interval(2.0);
      g_prev = g_next;
    }
    out = {lo.lower(), hi.upper()};
    if (decides_length(out)) break;
  }
  return out;
}

}  // namespace

// ---- HelixPiece ----

HelixPiece::HelixPiece(double a, double b, const Interval& radius, const Interval& radius_per_rad,
                       const Interval& rise_per_rad, const Interval& dphi)
    : a_(a),
      b_(b),
      radius_(radius),
      radius_per_rad_(radius_per_rad),
      rise_per_rad_(rise_per_rad),
      per_u_(dphi / (Interval(b) - Interval(a))) {}

CertifiedPoint HelixPiece::evaluate(double lo, double hi, int derivatives, bool with_point) const {
  // The branch and bound asks for one point several times (its vertex: a probe, a point bound, a
  // form's centre): the last two answers are kept, each with the point and both derivatives.
  for (const Cached& c : cache_)
    if (c.lo == lo && c.hi == hi) return c.at;
  const Interval phi = (Interval(lo, hi) - Interval(a_)) * per_u_;
  const SinCos t = sin_cos(phi);
  const Interval r = radius_ + radius_per_rad_ * phi;
  const Interval k2 = boost::numeric::square(per_u_);
  CertifiedPoint out{{radius_per_rad_ * phi - r * t.vers, r * t.sin, rise_per_rad_ * phi},
                     {per_u_ * (radius_per_rad_ * t.cos - r * t.sin), per_u_ * (radius_per_rad_ * t.sin + r * t.cos),
                      per_u_ * rise_per_rad_},
                     {k2 * (Interval(-2.0) * radius_per_rad_ * t.sin - r * t.cos),
                      k2 * (Interval(2.0) * radius_per_rad_ * t.cos - r * t.sin), Interval(0.0)}};
  cache_[next_] = {lo, hi, out};
  next_ = 1 - next_;
  (void)derivatives, (void)with_point;  // all of them, at the cost of one sine and versine
  return out;
}

std::array<IntervalVec3, kCertifiedMaxDegree + 1> HelixPiece::hull(double lo, double hi) const {
  const IntervalVec3 box = evaluate(lo, hi, 0).c;
  std::array<IntervalVec3, kCertifiedMaxDegree + 1> corners;
  for (int i = 0; i < 8; ++i) {
    const auto end = [&](const Interval& v, int bit) { return Interval((i >> bit) & 1 ? v.upper() : v.lower()); };
    corners[static_cast<std::size_t>(i)] = {end(box.x, 0), end(box.y, 1), end(box.z, 2)};
  }
  return corners;
}

// ---- CertifiedHelix ----

/// A step's start, enclosed: the fit's points at a and b about the origin O (a double near
/// C_fit(a)), the helix's angle, radius and normal coordinate at a, the step's angle.
struct CertifiedHelix::Frame {
  std::array<double, 3> origin;
  CertifiedPoint fit_a, fit_b;  ///< C_fit - O and its derivatives at a; C_fit - O at b
  Planar at_a, move;            ///< C_fit(a) - centre and C_fit(b) - C_fit(a) in the plane
  Interval radius, normal;      ///< r and the normal coordinate at a, mm
  Interval dphi;                ///< the angle from a to b, rad (signed as the sweep)
  Interval rate;                ///< the fit's angle's rate at a, rad/u
  bool monotone = false;        ///< the fit's angle proven to move one way over [a, b]
};

CertifiedHelix::CertifiedHelix(const HelixNumbers& n, CertifiedCurve fit)
    : fit_(std::move(fit)), axes_(n.axes), centre_(n.centre) {
  const IntervalRounding upward;
  const auto ia = static_cast<std::size_t>(axes_[0]), ib = static_cast<std::size_t>(axes_[1]),
             in = static_cast<std::size_t>(axes_[2]);
  const Planar from{Interval(n.from[ia]) - Interval(n.centre[ia]), Interval(n.from[ib]) - Interval(n.centre[ib])};
  const Planar to{Interval(n.to[ia]) - Interval(n.centre[ia]), Interval(n.to[ib]) - Interval(n.centre[ib])};
  start_angle_ = angle_of(from.x, from.y);
  // The sweep: the ends' angle apart, on the turn the program's sweep says.
  const Interval turn = Interval(2.0) * pi_interval(), between = angle_of(dot(from, to), cross(from, to));
  sweep_ = between + turn * Interval(std::round((n.sweep_rad - median(between)) / median(turn)));
  start_radius_ = norm(from);
  radius_rise_ = norm(to) - start_radius_;
  start_normal_ = Interval(n.from[in]);
  normal_rise_ = Interval(n.to[in]) - start_normal_;
  radius_per_rad_ = radius_rise_ / sweep_;
  normal_per_rad_ = normal_rise_ / sweep_;
  start_angle_mid_ = median(start_angle_);
  sweep_mid_ = median(sweep_);
}

Interval CertifiedHelix::angle_on_turn(const Interval& representative, double u) const {
  const double fraction = (u - fit_.u_begin()) / (fit_.u_end() - fit_.u_begin());
  const Interval turn = Interval(2.0) * pi_interval();
  const double expected = start_angle_mid_ + sweep_mid_ * fraction;
  return representative + turn * Interval(std::round((expected - median(representative)) / median(turn)));
}

CertifiedHelix::Frame CertifiedHelix::frame(double a, double b) const {
  Frame f;
  f.origin = fit_.point_near(a);
  const int ia = axes_[0], ib = axes_[1];
  f.fit_a = fit_.evaluate(fit_.span_of(a), a, a, f.origin);
  f.fit_b = fit_.evaluate(fit_.span_of(b), b, b, f.origin);
  const Interval oa =
      Interval(f.origin[static_cast<std::size_t>(ia)]) - Interval(centre_[static_cast<std::size_t>(ia)]);
  const Interval ob =
      Interval(f.origin[static_cast<std::size_t>(ib)]) - Interval(centre_[static_cast<std::size_t>(ib)]);
  f.at_a = {component(f.fit_a.c, ia) + oa, component(f.fit_a.c, ib) + ob};
  f.rate = cross(f.at_a, Planar{component(f.fit_a.d1, ia), component(f.fit_a.d1, ib)}) / dot(f.at_a, f.at_a);
  f.move = {component(f.fit_b.c, ia) - component(f.fit_a.c, ia), component(f.fit_b.c, ib) - component(f.fit_a.c, ib)};
  const Interval angle_a = angle_on_turn(angle_of(f.at_a.x, f.at_a.y), a);
  // The step's own angle, from a's radius and the move: precise however small the step; on the
  // turn the fit's parameter says (the fit's angle is within a fraction of a turn of its share).
  const Interval turned = angle_of(dot(f.at_a, f.at_a) + dot(f.at_a, f.move), cross(f.at_a, f.move));
  const Interval turn = Interval(2.0) * pi_interval();
  const double expected = sweep_mid_ * (b - a) / (fit_.u_end() - fit_.u_begin());
  f.dphi = turned + turn * Interval(std::round((expected - median(turned)) / median(turn)));
  const Interval fraction = (angle_a - start_angle_) / sweep_;
  f.radius = start_radius_ + radius_rise_ * fraction;
  f.normal = start_normal_ + normal_rise_ * fraction;
  // The fit's angle moves one way over every span of the step: (C_fit - centre) x C_fit' of the sweep's sign.
  std::vector<double> cuts{a};
  for (double k : fit_.breakpoints_inside(a, b)) cuts.push_back(k);
  cuts.push_back(b);
  f.monotone = true;
  for (std::size_t i = 0; i + 1 < cuts.size() && f.monotone; ++i) {
    const CertifiedPoint box = fit_.evaluate(fit_.span_of(cuts[i]), cuts[i], cuts[i + 1], f.origin);
    const Interval turning = cross(Planar{component(box.c, ia) + oa, component(box.c, ib) + ob},
                                   Planar{component(box.d1, ia), component(box.d1, ib)});
    f.monotone = sweep_mid_ > 0 ? turning.lower() > 0 : turning.upper() < 0;
  }
  return f;
}

namespace {

/// |C'(a)| and |C'(a) x C''(a)| of the helix in the fit's parameter: the helix's own in the angle
/// (at phi = 0: H' = (r', r_a, n'), H' x H'' = (-2 r' n', -r_a n', 2 r'^2 + r_a^2)) times the fit's
/// angle's rate, (C_fit - centre) x C_fit' / |C_fit - centre|^2, to the first and third power.
void helix_speed_and_bend(const Interval& r, const Interval& dr, const Interval& dn, const Interval& rate,
                          Enclosure& speed, Enclosure& bend) {
  const Interval w = abs(rate);
  const IntervalVec3 tangent{dr, r, dn};
  const IntervalVec3 binormal{Interval(-2.0) * dr * dn, -(r * dn), Interval(2.0) * dr * dr + r * r};
  speed = enclose(norm(tangent) * w);
  bend = enclose(norm(binormal) * w * w * w);
}

}  // namespace

CertifiedStep CertifiedHelix::step(double a, double b, const std::array<double, 3>& position) const {
  const IntervalRounding upward;
  const Frame f = frame(a, b);
  const int ia = axes_[0], ib = axes_[1], in = axes_[2];
  CertifiedStep out;
  helix_speed_and_bend(f.radius, radius_per_rad_, normal_per_rad_, f.rate, out.speed, out.bend);
  // Where the step ends on the helix, about O: C_fit(b) moved along its radius onto r(b).
  const Planar at_b{f.at_a.x + f.move.x, f.at_a.y + f.move.y};
  const Interval rho_b = norm(at_b), r_b = f.radius + radius_per_rad_ * f.dphi;
  const Interval scale = (r_b - rho_b) / rho_b;
  IntervalVec3 end;
  component(end, ia) = component(f.fit_b.c, ia) + at_b.x * scale;
  component(end, ib) = component(f.fit_b.c, ib) + at_b.y * scale;
  component(end, in) = f.normal + normal_per_rad_ * f.dphi - Interval(f.origin[static_cast<std::size_t>(in)]);
  out.eval_error_mm = enclose(norm(relative_to(position, f.origin) - end));
  if (!(a < b)) {  // no step: no length, no chord error
    out.arc_mm = out.chord_mm = {0, 0};
    out.chord_at_u = a;
    return out;
  }
  if (!f.monotone) {
    out.arc_mm = out.chord_mm = {kNaN, kNaN};
    return out;
  }
  out.arc_mm = turn_length(f.radius, radius_per_rad_, normal_per_rad_, f.dphi);
  const HelixPiece piece(a, b, f.radius, radius_per_rad_, normal_per_rad_, f.dphi);
  const CertifiedChordError chord =
      certified_helix_chord_error(piece, piece.evaluate(a, a, 0).c, piece.evaluate(b, b, 0).c, true);
  out.chord_mm = {chord.lo, chord.hi};
  out.chord_at_u = chord.at_u;
  return out;
}

CertifiedSampleStep CertifiedHelix::sample_step(double a, double b, const std::array<double, 3>& A,
                                                const std::array<double, 3>& B) const {
  const IntervalRounding upward;
  const Frame f = frame(a, b);
  const int ia = axes_[0], ib = axes_[1], in = axes_[2];
  CertifiedSampleStep out;
  helix_speed_and_bend(f.radius, radius_per_rad_, normal_per_rad_, f.rate, out.speed, out.bend);
  if (a < b && !f.monotone) {
    out.arc_mm = out.chord_mm = {kNaN, kNaN};
    return out;
  }
  // The samples in the step's frame: about H(angle_a), turned by -angle_a (cos, sin = C_fit(a)'s direction).
  const Interval rho_a = norm(f.at_a), cos_a = f.at_a.x / rho_a, sin_a = f.at_a.y / rho_a;
  const Interval scale = (f.radius - rho_a) / rho_a;
  const Interval start_a = component(f.fit_a.c, ia) + f.at_a.x * scale,
                 start_b = component(f.fit_a.c, ib) + f.at_a.y * scale;  // H(angle_a) - O in the plane
  const auto local = [&](const std::array<double, 3>& q) {
    const IntervalVec3 v = relative_to(q, f.origin);
    const Interval x = component(v, ia) - start_a, y = component(v, ib) - start_b;
    return IntervalVec3{x * cos_a + y * sin_a, y * cos_a - x * sin_a,
                        Interval(q[static_cast<std::size_t>(in)]) - f.normal};
  };
  // One foot (a stalled stream): the point H(angle_a), a piece that does not turn.
  const bool moves = a < b;
  out.arc_mm = moves ? turn_length(f.radius, radius_per_rad_, normal_per_rad_, f.dphi) : Enclosure{0, 0};
  const HelixPiece piece(a, moves ? b : std::nextafter(a, kInf), f.radius, radius_per_rad_, normal_per_rad_,
                         moves ? f.dphi : Interval(0.0));
  const CertifiedChordError chord = certified_helix_chord_error(piece, local(A), local(B), false);
  out.chord_mm = {chord.lo, chord.hi};
  out.chord_at_u = chord.at_u;
  return out;
}

Enclosure CertifiedHelix::length() const {
  const IntervalRounding upward;
  return turn_length(start_radius_, radius_per_rad_, normal_per_rad_, sweep_);
}

}  // namespace nurbs_verify

// ---- the closest point ----

namespace nurbs_verify {
namespace {

/// Boxes one position's search on a helix evaluates: the bound on its work.
constexpr std::size_t kHelixFootMaxBoxes = 1024;
/// The widest box of the first cut, in angle, rad: within a turn's reduction of beta, where the
/// sine's series serves, and narrow enough that its natural extension prunes most of the turn.
constexpr double kHelixFootBoxRad = 0.5;
constexpr int kHelixFootNewtonSteps = 4;

struct FootBox {
  double lo, hi;
  double lower = 0;  ///< the distance is at least this over the box, mm
  bool evaluated = false;
  double probe = 0, probe_hi = kInf;  ///< a point of the box and an upper bound of its distance
  double start = kNaN;                ///< where Newton starts, if inside
  double parent_gap = kInf;           ///< its parent's probe_hi - lower
  bool operator<(const FootBox& o) const { return lower > o.lower; }  // a min-heap on the lower bound
};

/// A box whose gap (probe_hi - lower) is under kFootStalledGapMm and which cutting its parent
/// narrowed by less than kFootStalledGapShare is at doubles' rounding floor (far from the origin a
/// radius rounds to 1e-13 mm): it is settled as it is, not cut on (every cut of it lies within the
/// tie and was kept: 1,024 boxes of one place). Its width then says whether it decides.
constexpr double kFootStalledGapMm = 1e-11;
constexpr double kFootStalledGapShare = 0.75;

}  // namespace

double CertifiedHelix::u_at_fraction(double f) const {
  const double u0 = fit_.u_begin(), u1 = fit_.u_end(), target = start_angle_mid_ + sweep_mid_ * f;
  const auto ia = static_cast<std::size_t>(axes_[0]), ib = static_cast<std::size_t>(axes_[1]);
  constexpr double turn = 6.283185307179586;
  double u = u0 + f * (u1 - u0);
  for (int step = 0; step < kHelixFootNewtonSteps; ++step) {
    const auto o = fit_.point_near(u);
    const CertifiedPoint at = fit_.evaluate(fit_.span_of(u), u, u, o);
    const double x = o[ia] - centre_[ia] + median(component(at.c, static_cast<int>(ia))),
                 y = o[ib] - centre_[ib] + median(component(at.c, static_cast<int>(ib)));
    const double dx = median(component(at.d1, static_cast<int>(ia))),
                 dy = median(component(at.d1, static_cast<int>(ib)));
    double angle = std::atan2(y, x);
    angle += turn * std::round((target - angle) / turn);
    const double rate = (x * dy - y * dx) / (x * x + y * y);
    if (!(rate != 0)) break;
    const double next = std::clamp(u - (angle - target) / rate, u0, u1);
    if (next == u) break;
    u = next;
  }
  return u;
}

std::vector<CertifiedFoot> CertifiedHelix::closest_ties(const std::array<double, 3>& q, double tie_mm) const {
  const IntervalRounding upward;
  const auto ia = static_cast<std::size_t>(axes_[0]), ib = static_cast<std::size_t>(axes_[1]),
             in = static_cast<std::size_t>(axes_[2]);
  const Interval qx = Interval(q[ia]) - Interval(centre_[ia]), qy = Interval(q[ib]) - Interval(centre_[ib]);
  const Interval rho = norm(Planar{qx, qy}), nq(q[in]);
  if (!(rho.lower() > 0)) return {};
  const Interval pi = pi_interval(), psi = angle_of(qx, qy), turn = Interval(2.0) * pi;
  if (!(psi.upper() - psi.lower() < 1)) return {};
  const double turn_mid = median(turn);
  const Interval& sweep = sweep_;
  // beta at fraction(s) F, reduced by whole turns to about (-pi, pi].
  const auto beta_of = [&](const Interval& f) {
    const Interval beta = start_angle_ + sweep * f - psi;
    return beta - turn * Interval(std::round(median(beta) / turn_mid));
  };
  struct Terms {
    Interval r, n, sin, cos, half2;  ///< r, n, sin beta, cos beta, sin^2(beta / 2)
  };
  const auto terms_at = [&](const Interval& f, bool trig) {
    Terms t;
    const Interval beta = beta_of(f);
    t.r = start_radius_ + radius_rise_ * f;
    t.n = start_normal_ + normal_rise_ * f;
    if (trig) {
      const SinCos sc = sin_cos(beta);
      t.sin = sc.sin, t.cos = sc.cos;
      t.half2 = sc.vers / Interval(2.0);
    } else if (beta.lower() <= 0 && beta.upper() >= 0) {  // a lower bound of sin^2(beta / 2) over the box
      t.half2 = Interval(0.0, 1.0);
    } else if (beta.lower() >= -pi.lower() && beta.upper() <= pi.lower()) {
      // Jordan's inequality, |sin t| >= 2 |t| / pi for |t| <= pi / 2, at the end nearer 0.
      const double nearest = std::min(std::abs(beta.lower()), std::abs(beta.upper()));
      t.half2 = Interval(boost::numeric::square(Interval(nearest) / pi).lower(), 1.0);
    } else {  // sin^2 is unimodal on each side of 0 within the turn: its ends' values
      const Interval a = boost::numeric::square(sin_of(beta.lower() / 2)),
                     b = boost::numeric::square(sin_of(beta.upper() / 2));
      t.half2 = Interval(std::min(a.lower(), b.lower()), 1.0);
    }
    return t;
  };
  const Interval four(4.0), two(2.0);
  // |H - q|^2 and its first two derivatives in f.
  const auto value = [&](const Terms& t) {
    return boost::numeric::square(t.r - rho) + four * t.r * rho * t.half2 + boost::numeric::square(t.n - nq);
  };
  const auto slope = [&](const Terms& t) {
    return two * (t.r - rho) * radius_rise_ + four * radius_rise_ * rho * t.half2 + two * t.r * rho * sweep * t.sin +
           two * (t.n - nq) * normal_rise_;
  };
  const auto bend = [&](const Terms& t) {
    return two * boost::numeric::square(radius_rise_) + four * radius_rise_ * rho * sweep * t.sin +
           two * t.r * rho * boost::numeric::square(sweep) * t.cos + two * boost::numeric::square(normal_rise_);
  };
  const auto root = [](const Interval& h) { return sqrt(boost::numeric::max(h, Interval(0.0))); };

  struct Mid {  // the enclosures' midpoints, for Newton's probes
    double angle, sweep, psi, radius, radius_rise, normal, normal_rise, rho, nq;
  };
  const Mid mid{median(start_angle_),  sweep_mid_,           median(psi),
                median(start_radius_), median(radius_rise_), median(start_normal_),
                median(normal_rise_),  median(rho),          q[in]};
  std::size_t boxes = 0;
  double best = kInf;
  std::priority_queue<FootBox> open;
  const int first = std::max(1, static_cast<int>(std::ceil(std::abs(sweep_mid_) / kHelixFootBoxRad)));
  // The first cut's boxes bounded by their natural extension alone (no trigonometry over a
  // box), so that the one nearest q is searched first and the others are dropped unsearched.
  for (int i = 0; i < first; ++i) {
    const double lo = double(i) / first, hi = i + 1 == first ? 1.0 : double(i + 1) / first;
    open.push(FootBox{lo, hi, root(value(terms_at(Interval(lo, hi), false))).lower()});
  }
  const auto evaluate = [&](FootBox& b) {
    ++boxes;
    b.evaluated = true;
    const Interval box(b.lo, b.hi);
    const Terms over = terms_at(box, false);
    b.lower = std::max(b.lower, root(value(over)).lower());
    if (b.lower > best + tie_mm) return;  // far from the best point
    const Terms over_trig = terms_at(box, true);
    const Interval h2 = bend(over_trig);
    // The probe: Newton on h' in doubles (a probe need only be near the foot), then enclosed.
    double f = b.start > b.lo && b.start < b.hi ? b.start : b.lo + (b.hi - b.lo) / 2;
    for (int step = 0; step < kHelixFootNewtonSteps; ++step) {
      const double beta = mid.angle + mid.sweep * f - mid.psi, r = mid.radius + mid.radius_rise * f,
                   n = mid.normal + mid.normal_rise * f, sn = std::sin(beta), cs = std::cos(beta);
      const double slope_f = 2 * (r - mid.rho) * mid.radius_rise + 2 * mid.radius_rise * mid.rho * (1 - cs) +
                             2 * r * mid.rho * mid.sweep * sn + 2 * (n - mid.nq) * mid.normal_rise;
      const double bend_f = 2 * mid.radius_rise * mid.radius_rise + 4 * mid.radius_rise * mid.rho * mid.sweep * sn +
                            2 * r * mid.rho * mid.sweep * mid.sweep * cs + 2 * mid.normal_rise * mid.normal_rise;
      const double next = f - slope_f / bend_f;
      if (!(bend_f > 0 && next > b.lo && next < b.hi) || next == f) break;
      f = next;
    }
    const Terms at = terms_at(Interval(f), true);
    b.probe = f;
    Interval d_probe = root(value(at));
    double lower = b.lower;
    for (const double e : {f, b.lo, b.hi}) {  // the second-order forms about the probe and the ends
      const Terms te = e == f ? at : terms_at(Interval(e), true);
      const Interval from_e((Interval(b.lo) - Interval(e)).lower(), (Interval(b.hi) - Interval(e)).upper());
      const double e_lower = -second_order_upper(Interval(-value(te)), Interval(-slope(te)), Interval(-h2), from_e);
      if (e_lower > 0) lower = std::max(lower, sqrt(Interval(e_lower)).lower());
      if (const Interval d_e = root(value(te)); e != f && d_e.upper() <= d_probe.upper()) b.probe = e, d_probe = d_e;
    }
    b.probe_hi = d_probe.upper();
    best = std::min(best, b.probe_hi);
    b.lower = std::max(b.lower, std::min(lower, d_probe.lower()));
  };
  std::vector<FootBox> settled;
  while (!open.empty() && boxes < kHelixFootMaxBoxes) {
    FootBox top = open.top();
    if (top.lower > best + tie_mm) break;
    open.pop();
    if (!top.evaluated) {
      evaluate(top);
      open.push(top);
      continue;
    }
    const double m = top.lo + (top.hi - top.lo) / 2, gap = top.probe_hi - top.lower;
    if (gap <= kCertifiedFootWidthMm || !(m > top.lo && m < top.hi) ||
        (gap <= kFootStalledGapMm && gap >= kFootStalledGapShare * top.parent_gap)) {
      settled.push_back(top);
      continue;
    }
    const double p = top.probe, reach = (top.hi - top.lo) / 32;
    std::vector<std::pair<double, double>> parts;
    if (p - reach > top.lo && p + reach < top.hi)
      parts = {{top.lo, p - reach}, {p - reach, p + reach}, {p + reach, top.hi}};
    else
      parts = {{top.lo, m}, {m, top.hi}};
    for (const auto& [lo, hi] : parts) {
      FootBox child{lo, hi, top.lower};
      child.start = top.probe;
      child.parent_gap = gap;
      evaluate(child);
      if (child.lower <= best + tie_mm) open.push(child);
    }
  }
  if (!open.empty() && open.top().lower <= best + tie_mm) return {};  // the budget's end, undecided
  std::vector<CertifiedFoot> places = places_of(std::move(settled), best, tie_mm, boxes);
  for (auto& p : places) p.u = u_at_fraction(p.u);  // fractions to the fit's parameter
  return places;
}

}  // namespace nurbs_verify
