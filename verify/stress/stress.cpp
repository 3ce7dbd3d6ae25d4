#include "stress.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <sstream>

#include "nurbs/batched.hpp"
#include "nurbs_plugin/call_watch.hpp"
#include "nurbs_plugin/host.hpp"
#include "nurbs_verify/certified_arc_bracket.hpp"
#include "nurbs_verify/certified_arc_length.hpp"
#include "nurbs_verify/gates.hpp"
#include "nurbs_verify/measurement.hpp"

namespace nurbs_stress {

namespace gates = nurbs_verify::gates;
namespace {

// Portable draws from mt19937_64 (whose output the standard fixes).
class Rng {
 public:
  Rng(std::uint64_t seed, std::uint64_t index)
      : g_(seed * 0x9E3779B97F4A7C15ull ^ ((index + 1) * 0xBF58476D1CE4E5B9ull)) {}
  double u01() { return static_cast<double>(g_() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * u01(); }
  double log_uniform(double a, double b) { return a * std::pow(b / a, u01()); }
  int integer(int lo, int hi) { return lo + static_cast<int>(g_() % static_cast<std::uint64_t>(hi - lo + 1)); }
  bool chance(double p) { return u01() < p; }

 private:
  std::mt19937_64 g_;
};

/// Clamped knots: interior values with multiplicities up to p, span lengths up to 1e6 apart.
void draw_knots(Rng& r, int p, int count, nurbs_io::CurveData& d, std::ostringstream& planted) {
  std::vector<double> spans;
  std::vector<int> mult;
  int remaining = count - 1 - p;
  while (remaining > 0) {
    int m = 1;
    if (p >= 2 && remaining >= 2 && r.chance(0.2)) m = r.integer(2, std::min(p, remaining));
    if (m > 1) planted << "knot multiplicity " << m << "; ";
    spans.push_back(r.log_uniform(1.0, 1e6));
    mult.push_back(m);
    remaining -= m;
  }
  spans.push_back(r.log_uniform(1.0, 1e6));
  double total = 0;
  for (double s : spans) total += s;
  const double u0 = r.uniform(-10, 10), ulen = r.log_uniform(1e-2, 1e2);
  for (int i = 0; i <= p; ++i) d.knots.push_back(u0);
  double acc = 0;
  for (std::size_t i = 0; i + 1 < spans.size(); ++i) {
    acc += spans[i];
    const double k = u0 + ulen * (acc / total);
    for (int j = 0; j < mult[i]; ++j) d.knots.push_back(k);
  }
  for (int i = 0; i <= p; ++i) d.knots.push_back(u0 + ulen);
  // Rounding can merge neighbouring knots of very different spans into one value of
  // multiplicity above p; merge them back below p by nudging is not exact, so redraw
  // the duplicates' spacing uniformly instead (rare).
  for (std::size_t i = static_cast<std::size_t>(p) + 1; i + 1 < d.knots.size() - static_cast<std::size_t>(p); ++i) {
    std::size_t run = 1;
    while (i + run < d.knots.size() && d.knots[i + run] == d.knots[i]) ++run;
    if (run > static_cast<std::size_t>(p) && d.knots[i] != d.knots.back() && d.knots[i] != d.knots.front()) {
      const std::size_t first = static_cast<std::size_t>(p) + 1,
                        last = d.knots.size() - static_cast<std::size_t>(p) - 1;
      for (std::size_t k = first; k < last; ++k)
        d.knots[k] = u0 + ulen * static_cast<double>(k - first + 1) / static_cast<double>(last - first + 1);
      planted << "knots respaced; ";
      break;
    }
  }
}

/// Weights 1e-3..1e3 (60 % of cases), else all 1.
void draw_weights(Rng& r, int count, nurbs_io::CurveData& d, std::ostringstream& planted) {
  if (r.chance(0.6)) {
    for (int i = 0; i < count; ++i) d.weights.push_back(r.log_uniform(1e-3, 1e3));
    planted << "weights 1e-3..1e3; ";
  } else {
    d.weights.assign(static_cast<std::size_t>(count), 1.0);
  }
}

/// Control points a micrometre to a metre apart, with repeated, doubling-back, collinear and
/// stationary runs planted.
void draw_control_points(Rng& r, int p, int count, bool three_d, nurbs_io::CurveData& d, std::ostringstream& planted) {
  const double size = r.log_uniform(1e-3, 1e3);  // mm: a micrometre to a metre
  auto random_step = [&] {
    nurbs::Vec3<double> v(r.uniform(-1, 1), r.uniform(-1, 1), three_d ? r.uniform(-1, 1) : 0.0);
    return v * (size * r.uniform(0.05, 1.0));
  };
  d.control_points.emplace_back(r.uniform(-1, 1) * size, r.uniform(-1, 1) * size,
                                three_d ? r.uniform(-1, 1) * size : 0);
  while (static_cast<int>(d.control_points.size()) < count) {
    const nurbs::Vec3<double> last = d.control_points.back();  // a copy: push_back reallocates
    const std::size_t n = d.control_points.size();
    const double pick = r.u01();
    if (pick < 0.08) {
      d.control_points.push_back(last);
      planted << "repeated point; ";
    } else if (pick < 0.13 && n >= 2) {
      d.control_points.push_back(d.control_points[n - 2]);
      planted << "doubles back; ";
    } else if (pick < 0.20 && n >= 2) {
      d.control_points.push_back(last + (last - d.control_points[n - 2]) * r.uniform(0.1, 2.0));
      planted << "collinear run; ";
    } else if (pick < 0.23) {
      const int run = std::min(p + 1, count - static_cast<int>(n));
      for (int i = 0; i < run; ++i) d.control_points.push_back(last);
      planted << "stationary run of " << run << "; ";
    } else {
      d.control_points.push_back(last + random_step());
    }
  }
}

/// Feed, period and tolerance, then kept to kMaxEstimatedPeriods: faster feed, then longer
/// period, then a smaller curve.
void draw_run_settings(Rng& r, StressCase& c, std::ostringstream& planted) {
  auto& d = c.curve;
  c.feed_mm_s = r.log_uniform(1, 1000);
  c.period_s = r.log_uniform(31.25e-6, 4e-3);
  c.chord_tol_mm = r.log_uniform(1e-4, 1e-1);
  c.polygon_length_mm = nurbs_io::control_polygon_length(d.control_points);
  auto estimate = [&] { return c.polygon_length_mm / (c.feed_mm_s * c.period_s); };
  if (estimate() > kMaxEstimatedPeriods)
    c.feed_mm_s = std::min(1000.0, c.polygon_length_mm / (c.period_s * kMaxEstimatedPeriods));
  if (estimate() > kMaxEstimatedPeriods)
    c.period_s = std::min(4e-3, c.polygon_length_mm / (c.feed_mm_s * kMaxEstimatedPeriods));
  if (estimate() > kMaxEstimatedPeriods) {
    const double shrink = kMaxEstimatedPeriods / estimate();
    for (auto& q : d.control_points) q = q * shrink;
    c.polygon_length_mm = nurbs_io::control_polygon_length(d.control_points);
    planted << "shrunk x" << shrink << "; ";
  }
}

/// lookahead's bounds, drawn last so the rest of a case is what it was before lookahead.
void draw_motion_limits(Rng& r, StressCase& c) {
  // Kept within what the case's size allows, so its motion stays within a few times
  // L / (V T) periods (only the ratios V^2 / (A L) and A^2 / (J V) shape a plan): reaching V
  // takes at most ~10 L / V, and the jerk phase at most ~10 times the acceleration phase.
  c.max_accel =
      std::max(r.log_uniform(10, 1e5), 0.1 * c.feed_mm_s * c.feed_mm_s / std::max(c.polygon_length_mm, 1e-12));
  c.max_jerk = std::max(r.log_uniform(1e2, 1e8), 0.1 * c.max_accel * c.max_accel / c.feed_mm_s);
  c.normal_accel = r.u01() < 0.5 ? 0.0 : r.log_uniform(10, 1e5);
  c.start_feed = r.u01() < 0.5 ? 0.0 : c.feed_mm_s * r.u01();
  c.end_feed = r.u01() < 0.5 ? 0.0 : c.feed_mm_s * r.u01();
}

/// One interior weight raised by 1e3..1e8 (5 % of cases), drawn from a stream of its own so
/// that every other draw, and the cases of earlier runs without it, stay as they were.
void plant_heavy_weight(std::uint64_t seed, std::uint64_t index, nurbs_io::CurveData& d, std::ostringstream& planted) {
  Rng r(seed ^ 0x68656176797765ull, index);  // "heavywe"
  if (d.weights.size() < 3 || !r.chance(0.05)) return;
  const auto i = static_cast<std::size_t>(r.integer(1, static_cast<int>(d.weights.size()) - 2));
  const double factor = r.log_uniform(1e3, 1e8);
  d.weights[i] *= factor;
  std::ostringstream os;
  os.precision(3);
  os << "weight " << i << " x " << factor << "; ";
  planted << os.str();
}

/// A curl companion's control points: a random walk in the unit cube (a plane in half the
/// cases) with runs of equal points, each run's first weight light and the next point's heavy.
void draw_curl_points(Rng& r, int p, int count, bool three_d, nurbs_io::CurveData& d, std::ostringstream& planted) {
  auto random_point = [&] {
    return nurbs::Vec3<double>(r.uniform(-1, 1), r.uniform(-1, 1), three_d ? r.uniform(-1, 1) : 0.0);
  };
  d.control_points.push_back(random_point());
  d.weights.push_back(r.log_uniform(kCurlWeightMin, kCurlWeightMax));
  while (static_cast<int>(d.control_points.size()) < count) {
    const int room = count - static_cast<int>(d.control_points.size());
    if (room >= 2 && r.chance(0.3)) {
      const int run = std::min(r.integer(1, p), room - 1);
      d.weights.back() = r.log_uniform(kCurlWeightMin, 0.3);
      for (int i = 0; i < run; ++i) {
        d.control_points.push_back(d.control_points.back());
        d.weights.push_back(r.log_uniform(kCurlWeightMin, kCurlWeightMax));
      }
      d.control_points.push_back(random_point());
      d.weights.push_back(r.log_uniform(3, kCurlWeightMax));
      planted << "run of " << run + 1 << " equal points beside light and heavy weights; ";
    } else {
      d.control_points.push_back(random_point());
      d.weights.push_back(r.log_uniform(kCurlWeightMin, kCurlWeightMax));
    }
  }
}

}  // namespace

StressCase make_curl_case(std::uint64_t seed, std::uint64_t index) {
  Rng r(seed ^ 0x6375726c636c73ull, index);  // "curlcls": a stream of its own
  StressCase c;
  c.seed = seed;
  c.index = index;
  auto& d = c.curve;
  d.units = "mm";
  const int p = r.chance(0.7) ? r.integer(1, 3) : r.integer(4, 6);  // low degrees first
  d.degree = p;
  const bool three_d = r.chance(0.5);
  d.planar = !three_d;
  const int count = r.integer(p + 1, kCurlMaxPoints);
  std::ostringstream planted;
  planted << "curl companion; ";
  draw_knots(r, p, count, d, planted);
  draw_curl_points(r, p, count, three_d, d, planted);
  c.feed_mm_s = r.log_uniform(50, 500);
  c.period_s = r.log_uniform(125e-6, 1e-3);
  c.chord_tol_mm = r.log_uniform(1e-4, 1e-3);
  // A whole curve a few periods long: its polygon scaled to 0.5..50 V T.
  const double target = c.feed_mm_s * c.period_s * r.log_uniform(0.5, 50);
  const double scale = target / nurbs_io::control_polygon_length(d.control_points);
  for (auto& q : d.control_points) q = q * scale;
  c.polygon_length_mm = nurbs_io::control_polygon_length(d.control_points);
  draw_motion_limits(r, c);
  d.name = "stress-" + std::to_string(seed) + "-" + std::to_string(index) + "-curl";
  d.source = "nurbs-stress --seed " + std::to_string(seed) + " --case " + std::to_string(index) + " (curl companion)";
  c.degeneracies = planted.str();
  return c;
}

StressCase make_case(std::uint64_t seed, std::uint64_t index) {
  Rng r(seed, index);
  StressCase c;
  c.seed = seed;
  c.index = index;
  auto& d = c.curve;
  d.units = "mm";
  const int p = r.integer(1, 7);
  d.degree = p;
  const bool three_d = r.chance(0.5);
  d.planar = !three_d;
  const int count = p + 1 + r.integer(0, 3 * p + 6);  // n + 1 control points
  std::ostringstream planted;
  draw_knots(r, p, count, d, planted);
  draw_weights(r, count, d, planted);
  draw_control_points(r, p, count, three_d, d, planted);
  draw_run_settings(r, c, planted);
  draw_motion_limits(r, c);
  plant_heavy_weight(seed, index, d, planted);
  d.name = "stress-" + std::to_string(seed) + "-" + std::to_string(index);
  d.source = "nurbs-stress --seed " + std::to_string(seed) + " --case " + std::to_string(index);
  c.degeneracies = planted.str();
  return c;
}

std::string describe(const StressCase& c) {
  std::ostringstream os;
  os.precision(6);
  os << "seed " << c.seed << " case " << c.index << ": degree " << c.curve.degree << ", "
     << c.curve.control_points.size() << " points" << (c.curve.planar ? " (2-D)" : " (3-D)") << ", polygon "
     << c.polygon_length_mm << " mm, feed " << c.feed_mm_s << " mm/s, T " << c.period_s * 1e6 << " us, e_max "
     << c.chord_tol_mm * 1e3 << " um" << (c.degeneracies.empty() ? "" : "; " + c.degeneracies);
  os.precision(17);
  os << " lookahead: --accel " << c.max_accel << " --jerk " << c.max_jerk << " --normal-accel " << c.normal_accel
     << " --start-feed " << c.start_feed << " --end-feed " << c.end_feed;
  return os.str();
}

namespace {

struct RunRecord {
  std::vector<double> u;
  std::size_t periods = 0;
  bool ok = true;
  double arc_per_feed_period = 0;      ///< largest arc / (V_k T) of a held period (certified upper end)
  double periods_per_stall_bound = 0;  ///< periods / the stall bound (plain runs)
  std::size_t allocations = 0;         ///< heap allocations of the calling thread in the periods
};

/// A period's arc judged by the certified reference (docs/reference.md; it shares no code with
/// the core's bound): first between its pieces' chords and control polygons
/// (CertifiedArcBracket: halved up to gates::kStressArcMaxPieces pieces, nothing allocated);
/// where that is over the limit or cannot decide, met with the Taylor models' enclosure
/// (certified_arc_length, at most gates::kStressCertifiedArcPiecesPerSpan pieces a span), then
/// with the wide arithmetic's. The Taylor tiers' allocations are not the interpolator's, so they
/// are counted apart.
struct ArcJudge {
  ArcJudge(const nurbs_io::CurveData& curve, std::size_t (*allocations)())
      : certified(nurbs_verify::make_certified(curve)),
        bracket(certified, static_cast<std::size_t>(gates::kStressArcMaxPieces)),
        allocations(allocations) {}
  ArcJudge(const ArcJudge&) = delete;  // the bracket refers to `certified`
  ArcJudge& operator=(const ArcJudge&) = delete;
  nurbs_verify::CertifiedCurve certified;
  nurbs_verify::CertifiedArcBracket bracket;
  std::size_t (*allocations)();
  std::size_t certified_allocations = 0;

  /// `arc` over [a, b] met with the Taylor models' enclosure (`widened`: and the wide
  /// arithmetic's), their allocations set apart.
  nurbs_verify::Enclosure certified_arc(double a, double b, const nurbs_verify::Enclosure& arc, bool widened) {
    const std::size_t before = allocations ? allocations() : 0;
    const nurbs_verify::CertifiedLength l =
        widened ? nurbs_verify::certified_arc_length_widened(certified, a, b)
                : nurbs_verify::certified_arc_length(certified, a, b, gates::kStressCertifiedArcPiecesPerSpan);
    if (allocations) certified_allocations += allocations() - before;
    return nurbs_verify::meet(arc, {l.lo, l.hi});
  }
};

/// The arc of a period against `limit` (what is still over it, or straddles it, counts as over).
struct ArcVerdict {
  nurbs_verify::Enclosure arc;
  bool over = false;
};
ArcVerdict arc_against(ArcJudge& judge, double a, double b, double limit, double tighten_above) {
  // An enclosure over `tighten_above` (the core's promise, kMaxPeriodArcFactor V_k T) is
  // narrowed on to kStressArcResolution, so that the figure reported is the arc, not a polygon
  // that over-states it.
  const auto open = [&](const nurbs_verify::Enclosure& arc) {
    if (arc.hi > limit) return !(arc.lo > limit);
    return arc.hi > tighten_above && arc.hi - arc.lo > gates::kStressArcResolution * arc.hi;
  };
  ArcVerdict v;
  v.arc = judge.bracket.against(a, b, limit, tighten_above, gates::kStressArcResolution);
  for (const bool widened : {false, true})
    if (open(v.arc)) v.arc = judge.certified_arc(a, b, v.arc, widened);
  v.over = v.arc.hi > limit;
  return v;
}

/// What is wrong with one period (empty: nothing): a NaN or infinity, u not strictly
/// increasing, a feed outside (0, commanded] (a planned motion may stand at rest), an arc over
/// gates::kMaxStepArcFactor x V_k T but for a one-ulp step, as nurbs-verify holds every run; a
/// planned motion only where its feed is its mean over the period (`mean_feed`: a plug-in's,
/// plugin.h's one meaning). `arc` gets the period's arc bound, mm (0 where it was not measured).
std::string period_fault(const nurbs::Period<double>& p, std::size_t n, double u_prev, double feed, double T,
                         bool planned, bool mean_feed, ArcJudge& judge, double& arc) {
  arc = 0;
  if (!std::isfinite(p.position.x) || !std::isfinite(p.position.y) || !std::isfinite(p.position.z) ||
      !std::isfinite(p.feed) || !std::isfinite(p.u_end))
    return "non-finite value in period " + std::to_string(n);
  if (!(p.u_end > u_prev)) {
    std::ostringstream os;
    os.precision(17);
    os << "u not strictly increasing in period " << n << ": " << u_prev << " -> " << p.u_end;
    return os.str();
  }
  if (p.feed > feed * (1 + gates::kStressFeedRelTol) || !(p.feed > 0 || (planned && p.feed == 0)))
    return "feed " + std::to_string(p.feed) + " mm/s outside (0, commanded " + std::to_string(feed) + "] in period " +
           std::to_string(n);
  // Excused only where nothing shorter exists: u_end the next double after u_start, or after a
  // stretch where the curve stands still (stationary spans skipped first) (a flag on a longer
  // step is a claim, not a fact: Stress.APluginsFlagsAndPlansAreHeldToTheArcRule,
  // StressRegression.AStandstillThenOneUlpIsOneUlp).
  const double before_end = std::nextafter(p.u_end, -std::numeric_limits<double>::infinity());
  const bool one_ulp =
      (p.flags & nurbs::kFlagParameterResolution) != 0 &&
      (before_end == u_prev ||
       (before_end > u_prev &&
        !arc_against(judge, u_prev, before_end, gates::kStressStandstillArcMm, gates::kStressStandstillArcMm).over));
  // A planned motion's feed is held only where it is the period's mean (a plug-in's, plugin.h):
  // the built-in lookahead's is not, and a period at rest is an empty curve's.
  if (one_ulp || (planned && (!mean_feed || p.feed == 0))) return "";
  const double nominal = p.feed * T;
  const ArcVerdict v =
      arc_against(judge, u_prev, p.u_end, gates::kMaxStepArcFactor * nominal, nurbs::kMaxPeriodArcFactor * nominal);
  arc = v.arc.hi;
  if (v.over) {
    std::ostringstream os;
    os.precision(6);
    os << "period " << n << " covers an arc of " << v.arc.lo << " to " << v.arc.hi << " mm, " << v.arc.lo / nominal
       << " x its V T (limit " << gates::kMaxStepArcFactor << ")";
    return os.str();
  }
  return "";
}

static_assert(NURBS_PLUGIN_FLAG_PARAMETER_RESOLUTION == nurbs::kFlagParameterResolution,
              "a plug-in's one-ulp step is excused like a built-in's");

template <class MakeStep>
RunRecord check_run(const StressCase& c, const nurbs::NurbsCurve<double>& curve, const std::string& name,
                    MakeStep&& step, std::size_t (*allocations)(), std::vector<Failure>& out,
                    double planned_periods = 0, bool mean_feed = false) {
  RunRecord rec;
  auto fail = [&](const std::string& what) {
    if (rec.ok) out.push_back({name, what});
    rec.ok = false;
  };
  const double feed = c.feed_mm_s, T = c.period_s;
  // A hard cap, so that a stall fails instead of hanging (gates::kStallCapFactor). A planned
  // motion (lookahead) may legitimately take longer (low A_max and J_max): its cap is its
  // plan's periods, with the same margin.
  const double plain_cap = gates::kStallCapFactor * c.polygon_length_mm / (feed * T);
  if (planned_periods > gates::kPlanCapFactor * plain_cap + gates::kPlanCapSlack) {
    fail("plan of " + std::to_string(planned_periods) + " periods, more than " + std::to_string(gates::kPlanCapFactor) +
         " x the stall cap + " + std::to_string(gates::kPlanCapSlack));
    return rec;
  }
  const std::size_t cap = static_cast<std::size_t>(std::max(plain_cap, 2.0 * planned_periods)) +
                          static_cast<std::size_t>(gates::kStallCapSlack);
  double u_prev = curve.u_begin(), v_min = feed;
  ArcJudge judge(c.curve, allocations);
  const auto& last_point = c.curve.control_points.back();
  struct Worst {
    double a = 0, b = 0, nominal = 0;
  } worst;  // the period of the largest arc bound / (V_k T): its figure certified after the run
  rec.u.reserve(std::min<std::size_t>(cap, 1u << 20));
  const std::size_t reserved = rec.u.capacity();
  const std::size_t allocs_before = allocations ? allocations() : 0;  // after the reserve
  std::size_t n = 0;
  nurbs::Period<double> p;
  for (;;) {
    if (n == cap) {
      fail("stall: " + std::to_string(n) + " periods without reaching u_end (u = " + std::to_string(u_prev) + ")");
      return rec;
    }
    p = step();
    ++n;
    if (rec.u.size() < reserved) rec.u.push_back(p.u_end);
    // A planned motion starts and may end at rest: its feed may be 0 there (an empty curve).
    double arc = 0;
    if (const std::string fault = period_fault(p, n, u_prev, feed, T, planned_periods > 0, mean_feed, judge, arc);
        !fault.empty()) {
      fail(fault);
      return rec;
    }
    if (arc / (p.feed * T) > rec.arc_per_feed_period) {
      rec.arc_per_feed_period = arc / (p.feed * T);
      worst = {u_prev, p.u_end, p.feed * T};
    }
    v_min = std::min(v_min, p.feed);
    u_prev = p.u_end;
    if (p.status != nurbs::StepStatus::kFull) break;
  }
  rec.periods = n;
  if (allocations) rec.allocations = allocations() - allocs_before - judge.certified_allocations;
  if (worst.nominal > 0)
    rec.arc_per_feed_period =
        judge.certified_arc(worst.a, worst.b, {0, rec.arc_per_feed_period * worst.nominal}, false).hi / worst.nominal;
  if (p.status != nurbs::StepStatus::kLast || p.u_end != curve.u_end()) fail("the last period does not end at u_end");
  const double end_error = nurbs::norm(p.position - last_point);
  if (!(end_error <= gates::kEndPositionTolMm))
    fail("end " + std::to_string(end_error) + " mm from the last control point (limit " +
         std::to_string(gates::kEndPositionTolMm) + ")");
  // L / (V_min T) periods if every period covered V T of a curve as long as its control
  // polygon, with the margins of gates::kStallBoundFactor.
  const double spans = static_cast<double>(c.curve.control_points.size()) - c.curve.degree;
  const double bound = gates::kStallBoundFactor * c.polygon_length_mm / (v_min * T) +
                       gates::kStallBoundPerSpan * spans + gates::kStallBoundSlack;
  if (planned_periods == 0) rec.periods_per_stall_bound = static_cast<double>(n) / bound;
  if (planned_periods == 0 && static_cast<double>(n) > bound)
    fail("stall: " + std::to_string(n) + " periods, above 3 L / (V_min T) + 2 spans + 8 = " + std::to_string(bound));
  return rec;
}

/// A planner plug-in's periods, as check_run holds a planned motion to them: its plan is its own,
/// so it may take as many as the longest plan lookahead's would be allowed (gates::kPlanCapFactor).
double planner_allowance(const StressCase& c) {
  const double plain_cap = gates::kStallCapFactor * c.polygon_length_mm / (c.feed_mm_s * c.period_s);  // check_run's
  return gates::kPlanCapFactor * plain_cap + gates::kPlanCapSlack;
}

/// "N heap allocations in K periods" as the run's failure, when it allocated.
void fail_on_allocations(const std::string& name, const RunRecord& rec, std::vector<Failure>& out) {
  if (rec.allocations != 0)
    out.push_back(
        {name, std::to_string(rec.allocations) + " heap allocations in " + std::to_string(rec.periods) + " periods"});
}

/// The case's run settings, lookahead's bounds included.
nurbs::InterpolationSettings<double> settings_of(const StressCase& c) {
  nurbs::InterpolationSettings<double> s{c.feed_mm_s, c.period_s, c.chord_tol_mm};
  s.max_accel = c.max_accel;
  s.max_jerk = c.max_jerk;
  s.normal_accel = c.normal_accel;
  s.start_feed = c.start_feed;
  s.end_feed = c.end_feed;
  return s;
}

/// The variant's interpolator; a start or end feed lookahead cannot keep on this curve (too
/// fast for its length or its limit there) is refused, rightly, and the case runs it from rest.
std::unique_ptr<nurbs::Interpolator<double>> make_for_case(nurbs::Variant v, const nurbs::NurbsCurve<double>& curve,
                                                           const nurbs::InterpolationSettings<double>& s) {
  try {
    return nurbs::make_interpolator(v, curve, s);
  } catch (const nurbs::InfeasibleMotion&) {
    auto rest = s;
    rest.start_feed = rest.end_feed = 0;
    return nurbs::make_interpolator(v, curve, rest);
  }
}

/// lookahead follows its plan period by period: no more periods than its duration allows.
void check_plan_followed(const StressCase& c, const nurbs::FeedProfile<double>& plan, const RunRecord& rec,
                         std::vector<Failure>& out) {
  const double allowed = std::ceil(plan.duration / c.period_s) + gates::kPlanPeriodSlack;
  if (static_cast<double>(rec.periods) > allowed)
    out.push_back({"lookahead", std::to_string(rec.periods) + " periods for a plan of " +
                                    std::to_string(plan.duration) + " s (" + std::to_string(allowed) + " allowed)"});
}

/// A run's figures folded into the sweep's (nothing when not asked for).
void fold_run(StressFigures* figures, const StressCase& c, const std::string& variant, const RunRecord& rec) {
  if (!figures) return;
  ++figures->runs;
  figures->periods += rec.periods;
  figures->arc_per_feed_period.fold(rec.arc_per_feed_period, c.index, variant);
  figures->periods_per_stall_bound.fold(rec.periods_per_stall_bound, c.index, variant);
}

/// chord-limited's u, period by period, up to the stall cap (the batched lane's twin).
std::vector<double> chord_limited_track(const nurbs::NurbsCurve<double>& curve,
                                        const nurbs::InterpolationSettings<double>& s) {
  auto interp = nurbs::make_interpolator(nurbs::Variant::kChordLimited, curve, s);
  std::vector<double> u;
  for (std::size_t k = 0;
       k < static_cast<std::size_t>(gates::kStallCapFactor * kMaxEstimatedPeriods + gates::kStallCapSlack); ++k) {
    const auto p = interp->step();
    u.push_back(p.u_end);
    if (p.status != nurbs::StepStatus::kFull) break;
  }
  return u;
}

/// The batched lane, checked like any run and then against its scalar twin's u.
void check_batched(const StressCase& c, const nurbs::NurbsCurve<double>& curve,
                   const nurbs::InterpolationSettings<double>& s, const std::vector<double>& twin,
                   std::size_t (*allocations)(), std::vector<Failure>& out, StressFigures* figures) {
  nurbs::BatchedChordLimited batch({{&curve, s}});
  const RunRecord rec = check_run(
      c, curve, "batched",
      [&] {
        batch.step();
        return batch.period(0);
      },
      allocations, out);
  fail_on_allocations("batched", rec, out);
  fold_run(figures, c, "batched", rec);
  if (!rec.ok) return;
  if (rec.u.size() != twin.size()) {
    out.push_back({"batched", "lane ran " + std::to_string(rec.u.size()) + " periods, its scalar twin " +
                                  std::to_string(twin.size())});
    return;
  }
  for (std::size_t k = 0; k < twin.size(); ++k)
    if (rec.u[k] != twin[k]) {
      std::ostringstream os;
      os.precision(17);
      os << "lane differs from its scalar twin in period " << k + 1 << ": u " << rec.u[k] << " vs " << twin[k];
      out.push_back({"batched", os.str()});
      return;
    }
}

}  // namespace

void Worst::fold(double v, std::uint64_t index, const std::string& name) {
  const bool better =
      variant.empty() || v > value || (v == value && (index < case_index || (index == case_index && name < variant)));
  if (!better) return;
  value = v;
  case_index = index;
  variant = name;
}

std::vector<Failure> check_case(const StressCase& c, const std::vector<nurbs::Variant>& variants, bool batched,
                                std::size_t (*allocations)(), StressFigures* figures) {
  std::vector<Failure> out;
  std::optional<nurbs::NurbsCurve<double>> built;
  try {
    built.emplace(c.curve.degree, c.curve.knots, c.curve.control_points, c.curve.weights);
  } catch (const std::exception& e) {
    out.push_back({"generator", std::string("invalid curve: ") + e.what()});
    return out;
  }
  const nurbs::NurbsCurve<double>& curve = *built;
  const nurbs::InterpolationSettings<double> s = settings_of(c);
  std::optional<std::vector<double>> chord_limited_u;
  for (nurbs::Variant v : variants) {
    std::unique_ptr<nurbs::Interpolator<double>> interp;
    try {
      interp = make_for_case(v, curve, s);
    } catch (const std::exception& e) {
      out.push_back({nurbs::variant_name(v), std::string("setup threw: ") + e.what()});
      continue;
    }
    const nurbs::FeedProfile<double>* plan =
        v == nurbs::Variant::kLookahead ? &static_cast<const nurbs::LookaheadInterpolator<double>&>(*interp).profile()
                                        : nullptr;
    const RunRecord rec = check_run(
        c, curve, nurbs::variant_name(v), [&] { return interp->step(); }, allocations, out,
        plan ? std::max(1.0, plan->duration / c.period_s) : 0.0);
    fail_on_allocations(nurbs::variant_name(v), rec, out);  // the core's contract: a period never allocates
    fold_run(figures, c, nurbs::variant_name(v), rec);
    if (plan && rec.ok) check_plan_followed(c, *plan, rec, out);
    if (v == nurbs::Variant::kChordLimited && rec.ok) chord_limited_u = rec.u;
  }
  if (batched) {
    if (!chord_limited_u) chord_limited_u = chord_limited_track(curve, s);
    check_batched(c, curve, s, *chord_limited_u, allocations, out, figures);
  }
  return out;
}

std::vector<Failure> check_plugin_case(const StressCase& c, const nurbs_plugin::Plugin& plugin,
                                       nurbs_plugin::CallWatch* watch, std::size_t (*allocations)(),
                                       StressFigures* figures, AllocationVerdict verdict) {
  std::vector<Failure> out;
  const nurbs::NurbsCurve<double> curve(c.curve.degree, c.curve.knots, c.curve.control_points, c.curve.weights);
  const char* who = plugin.name().c_str();
  const auto watched = [&](const char* call, std::size_t period, auto&& f) {
    if (watch) watch->begin(who, call, period);
    f();
    if (watch) watch->end();
  };
  // A planner gets the case's lookahead bounds (those it keeps: given_settings); a start or end
  // feed it refuses as infeasible runs from rest, as lookahead's does (make_for_case).
  nurbs_plugin_settings settings{c.feed_mm_s, c.period_s, c.chord_tol_mm, 0, 0, 0, 0, 0};
  if (plugin.is_planner())
    settings = {c.feed_mm_s, c.period_s,     c.chord_tol_mm, c.max_accel,
                c.max_jerk,  c.normal_accel, c.start_feed,   c.end_feed};
  std::optional<nurbs_plugin::PluginInstance> instance;
  for (bool from_rest : {false, true}) {
    if (from_rest) settings.start_feed_mm_s = settings.end_feed_mm_s = 0;
    try {
      watched("create()", nurbs_plugin::CallWatch::kNoPeriod, [&] { instance.emplace(plugin, c.curve, settings); });
      break;
    } catch (const nurbs_plugin::PluginError& e) {
      if (watch) watch->end();
      const bool at_rest = settings.start_feed_mm_s == 0 && settings.end_feed_mm_s == 0;
      if (!plugin.is_planner() || at_rest || from_rest) {
        out.push_back({plugin.name(), e.what()});
        return out;
      }
    }
  }
  std::size_t n = 0;
  // A planner keeps its start feed and its acceleration: its periods' mean feeds start within
  // A T of the start feed and change by at most A T a period (nurbs-verify's start feed and
  // acceleration rules, from the feeds it reports: Stress.APluginsFlagsAndPlansAreHeldToTheArcRule).
  std::optional<double> feed_before;
  std::string planner_fault;
  const nurbs_plugin_settings kept = nurbs_plugin::given_settings(plugin, settings);  // what it keeps
  const double ramp = gates::kAccelLimitFactor * kept.max_accel_mm_s2 * c.period_s;
  const auto hold_planner = [&](double feed) {
    if (!plugin.is_planner() || kept.max_accel_mm_s2 <= 0 || !planner_fault.empty() || !std::isfinite(feed)) return;
    const double from = feed_before.value_or(kept.start_feed_mm_s);
    if (std::abs(feed - from) > ramp + gates::kStressFeedRelTol * c.feed_mm_s) {
      std::ostringstream os;
      os.precision(6);
      os << "period " << n << ": feed " << feed << " mm/s after " << from << " mm/s"
         << (feed_before ? "" : " (the start feed)") << ", a change over A T = " << ramp << " mm/s";
      planner_fault = os.str();
    }
    feed_before = feed;
  };
  const RunRecord rec = check_run(
      c, curve, plugin.name(),
      [&] {
        nurbs_plugin_period q{};
        int rc = 0;
        watched("step()", n, [&] { rc = instance->step(q); });
        ++n;
        if (rc != 0) {
          const std::string said = nurbs_plugin::plugin_text(q.message, sizeof q.message);
          out.push_back({plugin.name(), "step() returned " + std::to_string(rc) + " in period " + std::to_string(n) +
                                            (said.empty() ? "" : ": " + said)});
        }
        nurbs::Period<double> p;
        p.u_start = q.u_start;
        p.u_end = rc == 0 ? q.u_end : std::numeric_limits<double>::quiet_NaN();
        p.position = {q.position[0], q.position[1], q.position[2]};
        p.feed = q.feed_mm_s;
        p.status = q.status == NURBS_PLUGIN_LAST       ? nurbs::StepStatus::kLast
                   : q.status == NURBS_PLUGIN_FINISHED ? nurbs::StepStatus::kFinished
                                                       : nurbs::StepStatus::kFull;
        p.flags = q.flags;  // NURBS_PLUGIN_FLAG_* bits mean what the built-ins' do
        if (p.status == nurbs::StepStatus::kFull) hold_planner(p.feed);  // the last period's mean is its own
        return p;
      },
      allocations, out, plugin.is_planner() ? planner_allowance(c) : 0.0, true);
  if (!planner_fault.empty()) out.push_back({plugin.name(), planner_fault});
  if (watch) watch->begin_after(who, "destroy()", n);  // "after 200 periods"
  instance.reset();
  if (watch) watch->end();
  if (verdict == AllocationVerdict::kFailure) fail_on_allocations(plugin.name(), rec, out);
  fold_run(figures, c, plugin.name(), rec);
  if (figures) {
    StepAllocations& a = figures->plugin_allocations[plugin.name()];
    ++a.runs;
    a.runs_allocating += rec.allocations != 0;
    a.allocations += rec.allocations;
    a.periods += rec.periods;
    if (rec.periods) a.per_period.fold(static_cast<double>(rec.allocations) / rec.periods, c.index, plugin.name());
  }
  return out;
}

}  // namespace nurbs_stress
