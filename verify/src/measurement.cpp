#include "nurbs_verify/measurement.hpp"
#include "nurbs_verify/jerk_time_bound.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <system_error>
#include <thread>

#include "nurbs/batched.hpp"
#include "nurbs/feed_scan.hpp"
#include "nurbs_verify/arc_length.hpp"
#include "nurbs_verify/certified_arc_length.hpp"
#include "nurbs_verify/certified_step.hpp"
#include "nurbs_verify/chord_error.hpp"
#include "nurbs_verify/run_gates.hpp"
#include "parallel_for.hpp"

namespace nurbs_verify {

const char* reference_tier_name(ReferenceTier tier) { return tier == ReferenceTier::kCertified ? "certified" : "mp50"; }

bool measures_time_bounds(const RunConfig& c) {
  if (std::holds_alternative<RecordedSource>(c.source)) return c.max_accel_mm_s2 > 0;
  return plans_under_motion_limits(c.source) && c.max_accel_mm_s2 > 0;  // the bounds are under A (and J)
}

void run_batched(const std::vector<const nurbs_io::LoadedCurve*>& curves, const std::vector<RunConfig>& configs,
                 const std::function<void(std::size_t lane, const CommandedPeriod&)>& sink) {
  std::vector<nurbs::BatchedChordLimited::Channel> channels;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    if (!configs[i].chord_tol_mm) throw std::invalid_argument("batched needs a chord tolerance");
    channels.push_back({&curves[i]->curve, {configs[i].feed_mm_s, configs[i].period_s, *configs[i].chord_tol_mm}});
  }
  nurbs::BatchedChordLimited batch(channels);
  std::size_t lane_periods = 0;  // over every lane: what the records cost
  std::size_t max_periods = 0;
  for (const auto& c : configs) max_periods += c.max_periods;
  while (!batch.finished()) {
    lane_periods += curves.size();
    if (lane_periods > max_periods)
      throw std::runtime_error("batched did not reach the end of every curve in " + std::to_string(max_periods) +
                               " lane periods (--max-periods raises the limit per run)");
    batch.step();
    for (std::size_t i = 0; i < curves.size(); ++i) {
      const nurbs::Period<double> p = batch.period(i);
      if (p.status == nurbs::StepStatus::kFinished) continue;
      sink(i, p);
    }
  }
}

namespace {

/// Runs the core to the end of the curve, handing each period to sink(const CommandedPeriod&).
template <class Scalar, class Sink>
void run_in(const nurbs_io::LoadedCurve& loaded, const CoreSource& core, const RunSettings& cfg, Sink&& sink) {
  const nurbs::NurbsCurve<Scalar> curve = loaded.curve.template cast<Scalar>();
  nurbs::InterpolationSettings<Scalar> s;
  s.feed = static_cast<Scalar>(cfg.feed_mm_s);
  s.period = static_cast<Scalar>(cfg.period_s);
  s.chord_tolerance = static_cast<Scalar>(cfg.chord_tol_mm.value_or(0.0));
  s.max_accel = static_cast<Scalar>(cfg.max_accel_mm_s2);
  s.max_jerk = static_cast<Scalar>(cfg.max_jerk_mm_s3);
  s.normal_accel = static_cast<Scalar>(cfg.normal_accel_mm_s2);
  s.start_feed = static_cast<Scalar>(cfg.start_feed_mm_s);
  s.end_feed = static_cast<Scalar>(cfg.end_feed_mm_s);
  auto interp = nurbs::make_interpolator(core.variant, curve, s);
  for (std::size_t k = 0; !interp->finished(); ++k) {
    if (k >= cfg.max_periods) {
      char where[160];
      std::snprintf(where, sizeof where, " periods (at u = %.17g of [%.17g, %.17g]); --max-periods raises the limit",
                    static_cast<double>(interp->u()), static_cast<double>(curve.u_begin()),
                    static_cast<double>(curve.u_end()));
      throw std::runtime_error(std::string(interp->name()) + " did not reach the end of the curve in " +
                               std::to_string(cfg.max_periods) + where);
    }
    const nurbs::Period<Scalar> p = interp->step();
    sink(CommandedPeriod{
        static_cast<double>(p.u_start),
        static_cast<double>(p.u_end),
        {static_cast<double>(p.position.x), static_cast<double>(p.position.y), static_cast<double>(p.position.z)},
        static_cast<double>(p.feed),
        p.status,
        p.flags});
  }
}

template <class Sink>
void run_core_into(const nurbs_io::LoadedCurve& curve, const RunConfig& cfg, Sink&& sink) {
  const auto* core = std::get_if<CoreSource>(&cfg.source);
  if (!core) throw std::invalid_argument(source_name(cfg.source) + " is no core variant");
  if (needs_chord_tolerance(cfg.source) && !cfg.chord_tol_mm)
    throw std::invalid_argument(source_name(cfg.source) + " needs a chord tolerance");
  if (core->scalar == CoreScalar::kFloat)
    run_in<float>(curve, *core, cfg, sink);
  else
    run_in<double>(curve, *core, cfg, sink);
}

Real distance(const RealVec3& a, const nurbs::Vec3<double>& b) {
  const Real dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  return sqrt(dx * dx + dy * dy + dz * dz);
}

}  // namespace

std::vector<CommandedPeriod> run_core(const nurbs_io::LoadedCurve& curve, const RunConfig& cfg) {
  std::vector<CommandedPeriod> out;
  run_core_into(curve, cfg, [&](const CommandedPeriod& p) { out.push_back(p); });
  return out;
}

namespace {
std::vector<std::array<double, 3>> raw_points(const nurbs_io::CurveData& d) {
  std::vector<std::array<double, 3>> points;
  points.reserve(d.control_points.size());
  for (const auto& p : d.control_points) points.push_back({p.x, p.y, p.z});
  return points;
}
}  // namespace

ReferenceCurve make_reference(const nurbs_io::CurveData& d) {
  return ReferenceCurve(d.degree, d.knots, raw_points(d), d.weights);
}

std::optional<HelixNumbers> helix_numbers(const nurbs_io::LoadedCurve& curve) {
  if (curve.move != nurbs_io::MoveKind::kHelix || !curve.arc) return std::nullopt;
  const nurbs_io::ArcGeometry& arc = *curve.arc;
  return HelixNumbers{{arc.from.x, arc.from.y, arc.from.z},
                      {arc.to.x, arc.to.y, arc.to.z},
                      {arc.centre.x, arc.centre.y, arc.centre.z},
                      nurbs_io::plane_axes(arc.plane),
                      arc.sweep_rad};
}

ReferenceCurve make_reference(const nurbs_io::LoadedCurve& curve) {
  const auto helix = helix_numbers(curve);
  if (!helix) return make_reference(curve.data);
  const nurbs_io::CurveData& d = curve.data;
  return ReferenceCurve(d.degree, d.knots, raw_points(d), d.weights, *helix);
}

CertifiedCurve make_certified(const nurbs_io::CurveData& d) {
  return CertifiedCurve(d.degree, d.knots, raw_points(d), d.weights);
}

std::optional<CertifiedHelix> make_certified_helix(const nurbs_io::LoadedCurve& curve) {
  const auto helix = helix_numbers(curve);
  if (!helix) return std::nullopt;
  return CertifiedHelix(*helix, make_certified(curve.data));
}

CurvatureMeasures curvature_measures(const ReferenceCurve& ref, const Real& a, const Real& arc, double feed_mm_s,
                                     double period_s) {
  // Eq. 15 and 14 in the reference's arithmetic: rho = |C'|^3 / |C' x C''|.
  const auto [speed, bend] = speed_and_bend(ref.derivatives(a));
  CurvatureMeasures m;
  if (!(speed > 0)) return m;
  const Real s = Real(feed_mm_s) * Real(period_s), v = arc / Real(period_s);
  m.chord_estimate_mm = (s * s * bend / (8 * speed * speed * speed)).convert_to<double>();
  m.normal_accel_mm_s2 = (v * v * bend / (speed * speed * speed)).convert_to<double>();
  return m;
}

CurvatureMeasures curvature_measures(const Enclosure& speed_u, const Enclosure& bend_u, double arc_mm, double feed_mm_s,
                                     double period_s) {
  // Eq. 15 and 14: rho = |C'|^3 / |C' x C''|.
  const double speed = speed_u.lo + (speed_u.hi - speed_u.lo) / 2, bend = bend_u.lo + (bend_u.hi - bend_u.lo) / 2;
  CurvatureMeasures m;
  if (!(speed_u.lo > 0)) return m;
  const double s = feed_mm_s * period_s, v = arc_mm / period_s, cube = speed * speed * speed;
  m.chord_estimate_mm = s * s * bend / (8 * cube);
  m.normal_accel_mm_s2 = v * v * bend / cube;
  return m;
}

StepMeasure measure_step(const ReferenceCurve& ref, const CommandedPeriod& p, double period_s) {
  const Real a(p.u_start), b(p.u_end);
  StepMeasure m;
  const Real arc = arc_length(ref, a, b).length;
  m.arc_mm = arc.convert_to<double>();
  const CurvatureMeasures c = curvature_measures(ref, a, arc, p.feed, period_s);
  m.chord_estimate_mm = c.chord_estimate_mm;
  m.normal_accel_mm_s2 = c.normal_accel_mm_s2;
  const ChordError chord = chord_error(ref, a, b);
  m.chord_mm = chord.distance.convert_to<double>();
  m.chord_at_u = chord.at_u.convert_to<double>();
  m.eval_error_mm = distance(ref.point(b), p.position).convert_to<double>();
  m.arc_lo_mm = m.arc_hi_mm = m.arc_mm;  // a 50-digit figure: its own enclosure
  m.chord_lo_mm = m.chord_mm;
  m.eval_error_lo_mm = m.eval_error_mm;
  return m;
}

namespace {

/// A step's measures from the certified tier's enclosures, or by the 50-digit fallback (marked)
/// where one is too wide to decide.
StepMeasure from_certified(const CertifiedStep& c, const ReferenceCurve& fallback, const CommandedPeriod& p,
                           double period_s) {
  if (!decides_length(c.arc_mm) || !decides_error(c.chord_mm, c.error_width_mm) ||
      !decides_error(c.eval_error_mm, c.error_width_mm)) {
    StepMeasure m = measure_step(fallback, p, period_s);
    m.by_fallback = true;
    return m;
  }
  StepMeasure m;
  m.by_wide = c.precision == IntervalPrecision::kWide;
  m.arc_lo_mm = c.arc_mm.lo;
  m.arc_hi_mm = c.arc_mm.hi;
  m.arc_mm = c.arc_mm.lo + (c.arc_mm.hi - c.arc_mm.lo) / 2;
  m.chord_lo_mm = c.chord_mm.lo;
  m.chord_mm = c.chord_mm.hi;
  m.chord_at_u = c.chord_at_u;
  m.eval_error_lo_mm = c.eval_error_mm.lo;
  m.eval_error_mm = c.eval_error_mm.hi;
  const CurvatureMeasures k = curvature_measures(c.speed, c.bend, m.arc_mm, p.feed, period_s);
  m.chord_estimate_mm = k.chord_estimate_mm;
  m.normal_accel_mm_s2 = k.normal_accel_mm_s2;
  return m;
}

}  // namespace

StepMeasure measure_step(const CertifiedCurve& cert, const ReferenceCurve& fallback, const CommandedPeriod& p,
                         double period_s) {
  return from_certified(certified_step_widened(cert, p.u_start, p.u_end, {p.position.x, p.position.y, p.position.z}),
                        fallback, p, period_s);
}

StepMeasure measure_step(const CertifiedHelix& helix, const ReferenceCurve& fallback, const CommandedPeriod& p,
                         double period_s) {
  return from_certified(helix.step(p.u_start, p.u_end, {p.position.x, p.position.y, p.position.z}), fallback, p,
                        period_s);
}

namespace {

/// max and min that keep a NaN, the worst value, instead of skipping it (std::max(a, NaN) is a).
double worst_max(double a, double b) { return std::isnan(b) || b > a ? b : a; }
double worst_min(double a, double b) { return std::isnan(b) || b < a ? b : a; }

/// Whether a period's commanded values are all finite (else the reference does not measure it).
bool finite_period(const CommandedPeriod& p) {
  return std::isfinite(p.u_start) && std::isfinite(p.u_end) && std::isfinite(p.position.x) &&
         std::isfinite(p.position.y) && std::isfinite(p.position.z) && std::isfinite(p.feed);
}

/// A period with a non-finite value: every figure NaN, which fails the run (run_gates.hpp).
StepMeasure unmeasurable() {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  StepMeasure m;
  m.arc_mm = m.chord_mm = m.eval_error_mm = m.arc_lo_mm = m.arc_hi_mm = m.chord_lo_mm = m.eval_error_lo_mm = nan;
  m.chord_estimate_mm = m.normal_accel_mm_s2 = nan;
  return m;
}

/// The certified tier's curve of a run: a NURBS, or a helix over its fit; neither in a 50-digit run.
struct CertifiedTier {
  std::optional<CertifiedCurve> curve;
  std::optional<CertifiedHelix> helix;
};

/// Every step measured against the reference, spread over `threads` threads; by the certified
/// tier, else (a 50-digit run) by the 50-digit one.
std::vector<StepMeasure> measure_steps(const ReferenceCurve& ref, const CertifiedTier& cert,
                                       const std::vector<CommandedPeriod>& periods, double period_s, unsigned threads,
                                       const Progress& progress) {
  std::vector<StepMeasure> measures(periods.size());
  parallel_for(
      periods.size(), threads, 8,
      [&](std::size_t i) {
        if (!finite_period(periods[i])) {
          measures[i] = unmeasurable();
        } else if (cert.helix) {
          measures[i] = measure_step(*cert.helix, ref, periods[i], period_s);
        } else if (cert.curve) {
          measures[i] = measure_step(*cert.curve, ref, periods[i], period_s);
        } else {
          measures[i] = measure_step(ref, periods[i], period_s);
        }
      },
      progress);
  return measures;
}

/// lookahead: the jerk-free and jerk-limited lower bounds on the time, on the core's
/// sampled feed limit (speed, not accuracy, is what the bounds measure).
void time_bounds(const nurbs_io::LoadedCurve& curve, const RunConfig& cfg, RunMetrics& m) {
  const nurbs::FeedLimits<double> limits{cfg.feed_mm_s, cfg.chord_tol_mm.value_or(0.0), cfg.period_s,
                                         cfg.normal_accel_mm_s2};
  const double spacing = std::max(kTimeBoundSpacingMm, m.arc_length_mm / kTimeBoundMaxSamples);
  const auto samples = nurbs::sample_feed_limit(curve.curve, limits, spacing);
  m.time_bound_s = nurbs::time_optimal_bound(samples, cfg.max_accel_mm_s2, cfg.start_feed_mm_s, cfg.end_feed_mm_s);
  if (!(cfg.max_jerk_mm_s3 > 0)) return;  // a recorded stream measured under A_max alone
  JerkBoundInput bound{
      {}, {}, cfg.feed_mm_s, cfg.max_accel_mm_s2, cfg.max_jerk_mm_s3, cfg.start_feed_mm_s, cfg.end_feed_mm_s};
  for (const auto& x : samples) bound.s.push_back(x.s), bound.limit.push_back(x.limit);
  m.time_bound_jerk_s = jerk_limited_time_bound(bound).time_s;
}

/// |arc / (V_k T) - 1| over the arc's enclosure, its ends moved out by an ulp past each of the
/// two roundings (the quotient's; the difference is exact, Sterbenz, wherever it is small).
Enclosure feed_fluctuation(const StepMeasure& s, double planned) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double lo = std::nextafter(std::nextafter(s.arc_lo_mm / planned, -inf) - 1.0, -inf);
  const double hi = std::nextafter(std::nextafter(s.arc_hi_mm / planned, inf) - 1.0, inf);
  if (std::isnan(lo) || std::isnan(hi)) return {lo + hi, lo + hi};
  if (lo > 0) return {lo, hi};
  if (hi < 0) return {-hi, -lo};
  return {0.0, std::max(-lo, hi)};
}

/// The run's metrics, folded period by period in order, so that a run's periods can be
/// measured a chunk at a time and dropped: chord errors, feed fluctuations and feeds;
/// kinematics over the full periods (v_k = arc_k / T, a_k, j_k by differences) and how much
/// of the curve the run covered; steps whose (u_start, u_end] holds a knot of multiplicity
/// >= p, reported apart; the period faults of run_gates.hpp.
class RunFold {
 public:
  RunFold(const ReferenceCurve& ref, VerifiedRun& run) : run_(run), cfg_(run.config), m_(run.metrics) {
    if (cfg_.chord_tol_mm) m_.steps_over_tol = m_.steps_undecided = 0;
    m_.feed_min_mm_s = m_.actual_feed_min_mm_s = std::numeric_limits<double>::infinity();
    const auto& bp = ref.breakpoints();
    const auto& mult = ref.breakpoint_multiplicity();
    for (std::size_t k = 1; k + 1 < bp.size(); ++k)
      if (mult[k] >= static_cast<int>(ref.degree())) heavy_knots_.push_back(bp[k].convert_to<double>());
  }

  void add(const CommandedPeriod& p, const StepMeasure& s) {
    const std::size_t k = n_++;
    const double T = cfg_.period_s, planned = p.feed * T;
    const bool full = p.status == nurbs::StepStatus::kFull;
    note_period_faults(k, p, s, T, run_.period_faults);
    if (k == 0 || !(s.chord_mm <= m_.chord_error_max_mm))
      m_.chord_error_max_step = k, m_.chord_error_max_at_u = s.chord_at_u;
    m_.chord_error_max_mm = worst_max(m_.chord_error_max_mm, s.chord_mm);
    m_.chord_error_max_lo_mm = worst_max(m_.chord_error_max_lo_mm, s.chord_lo_mm);
    chord_sq_ += s.chord_mm * s.chord_mm;
    if (cfg_.chord_tol_mm && s.chord_lo_mm > *cfg_.chord_tol_mm)
      ++*m_.steps_over_tol;
    else if (cfg_.chord_tol_mm && s.chord_mm > *cfg_.chord_tol_mm)
      ++*m_.steps_undecided;  // the enclosure straddles e_max
    m_.eval_error_max_mm = worst_max(m_.eval_error_max_mm, s.eval_error_mm);
    m_.eval_error_max_lo_mm = worst_max(m_.eval_error_max_lo_mm, s.eval_error_lo_mm);
    m_.chord_estimate_max_mm = worst_max(m_.chord_estimate_max_mm, s.chord_estimate_mm);
    if (p.flags != 0) ++m_.safeguarded_steps;
    if (s.by_fallback) ++m_.steps_by_fallback;
    if (s.by_wide) ++m_.steps_by_wide;
    if (full) {
      const Enclosure f = feed_fluctuation(s, planned);
      m_.feed_fluctuation_max = worst_max(m_.feed_fluctuation_max, f.hi);
      m_.feed_fluctuation_max_lo = worst_max(m_.feed_fluctuation_max_lo, f.lo);
      fluct_sq_ += f.hi * f.hi;
      ++full_;
      m_.feed_min_mm_s = worst_min(m_.feed_min_mm_s, p.feed);
      m_.actual_feed_min_mm_s = worst_min(m_.actual_feed_min_mm_s, s.arc_mm / T);
      m_.end_feed_mm_s = s.arc_mm / T;
    } else {
      m_.last_step_fraction = s.arc_mm / planned;
    }
    traversed_ += s.arc_mm;
    m_.normal_accel_max_mm_s2 = worst_max(m_.normal_accel_max_mm_s2, s.normal_accel_mm_s2);
    m_.actual_feed_max_mm_s = worst_max(m_.actual_feed_max_mm_s, s.arc_mm / T);
    if (k == 0) {
      m_.start_feed_mm_s = m_.end_feed_mm_s = s.arc_mm / T;
    } else if (in_motion_ && full) {  // the last, partial period is no speed
      const double a = (s.arc_mm - prev_arc_) / (T * T);
      m_.accel_max_mm_s2 = worst_max(m_.accel_max_mm_s2, std::abs(a));
      if (k >= 2) m_.jerk_max_mm_s3 = worst_max(m_.jerk_max_mm_s3, std::abs(a - prev_a_) / T);
      prev_a_ = a;
    } else {
      in_motion_ = false;
    }
    prev_arc_ = s.arc_mm;
    knot_crossing(p, s);
    last_ = p;
  }

  /// The totals, once every period was added.
  void finish(const ReferenceCurve& ref) {
    m_.steps = n_;
    m_.duration_s = static_cast<double>(n_) * cfg_.period_s;
    if (full_ == 0) m_.feed_min_mm_s = m_.actual_feed_min_mm_s = 0;
    m_.chord_error_rms_mm = n_ ? std::sqrt(chord_sq_ / static_cast<double>(n_)) : 0;
    m_.feed_fluctuation_rms = full_ ? std::sqrt(fluct_sq_ / static_cast<double>(full_)) : 0;
    m_.execution_rate = m_.arc_length_mm > 0 ? traversed_ / m_.arc_length_mm : 0;
    m_.end_residual_mm = m_.arc_length_mm - traversed_;
    if (n_) {
      m_.last_u = last_.u_end;
      m_.ends_with_last = last_.status == nurbs::StepStatus::kLast;
      m_.end_error_mm = distance(ref.point(ref.u_end()), last_.position).convert_to<double>();
      m_.end_parameter_error = std::abs((Real(last_.u_end) - ref.u_end()).convert_to<double>());
    }
  }

 private:
  void knot_crossing(const CommandedPeriod& p, const StepMeasure& s) {
    const auto it = std::upper_bound(heavy_knots_.begin(), heavy_knots_.end(), p.u_start);
    if (it == heavy_knots_.end() || *it > p.u_end) return;
    ++m_.knot_crossing_steps;
    m_.knot_crossing_chord_error_max_mm = worst_max(m_.knot_crossing_chord_error_max_mm, s.chord_mm);
    if (p.status == nurbs::StepStatus::kFull)
      m_.knot_crossing_feed_fluctuation_max =
          worst_max(m_.knot_crossing_feed_fluctuation_max, std::abs(s.arc_mm / (p.feed * cfg_.period_s) - 1.0));
  }

  VerifiedRun& run_;
  const RunConfig& cfg_;
  RunMetrics& m_;
  std::vector<double> heavy_knots_;
  std::size_t n_ = 0, full_ = 0;
  double chord_sq_ = 0, fluct_sq_ = 0, traversed_ = 0, prev_arc_ = 0, prev_a_ = 0;
  bool in_motion_ = true;  ///< no partial period yet: accelerations are still measured
  CommandedPeriod last_;
};

/// The curve's whole length, its knot spans measured apart over `threads` threads: of a
/// certified run's reference work, the one part not spread over the steps (each span widened
/// where doubles do not decide it).
CertifiedLength whole_length(const CertifiedCurve& cert, unsigned threads) {
  std::vector<double> cuts{cert.u_begin()};
  for (double k : cert.breakpoints_inside(cert.u_begin(), cert.u_end())) cuts.push_back(k);
  cuts.push_back(cert.u_end());
  std::vector<CertifiedLength> spans(cuts.size() - 1);
  parallel_for(spans.size(), threads, 1, [&](std::size_t i) {
    spans[i] = certified_arc_length_widened(cert, cuts[i], cuts[i + 1], kWholeLengthPiecesPerSpan);
  });
  return certified_sum(spans);
}

/// A run of `curve` with its name, settings and the curve's whole length, nothing measured yet.
VerifiedRun new_run(const nurbs_io::LoadedCurve& curve, const ReferenceCurve& ref, const CertifiedTier& cert,
                    const RunConfig& cfg, unsigned threads) {
  VerifiedRun run;
  run.curve_name = curve.data.name;
  run.curve_path = curve.path;
  run.fit_distance_mm = curve.fit_distance_mm;
  run.config = cfg;
  RunMetrics& m = run.metrics;
  CertifiedLength whole{};
  if (cert.helix) {
    const Enclosure l = cert.helix->length();
    whole = {l.lo, l.hi};
  } else if (cert.curve) {
    whole = whole_length(*cert.curve, threads);
  }
  if ((cert.helix || cert.curve) && decides_length({whole.lo, whole.hi})) {
    m.arc_length_by_wide = whole.precision == IntervalPrecision::kWide;
    m.arc_length_lo_mm = whole.lo;
    m.arc_length_hi_mm = whole.hi;
    m.arc_length_mm = whole.lo + (whole.hi - whole.lo) / 2;
    m.arc_quadrature_error_mm = (whole.hi - whole.lo) / 2;  // a bound, not an estimate
    return run;
  }
  m.arc_length_by_fallback = cfg.reference == ReferenceTier::kCertified;
  const ArcLength mp50 = curve_length(ref);
  m.arc_length_mm = m.arc_length_lo_mm = m.arc_length_hi_mm = mp50.length.convert_to<double>();
  m.arc_quadrature_error_mm = mp50.error_estimate.convert_to<double>();
  return run;
}

/// The certified tier's curve of a run, if its tier is the certified one.
CertifiedTier certified_for(const nurbs_io::LoadedCurve& curve, const RunConfig& cfg) {
  CertifiedTier t;
  if (cfg.reference != ReferenceTier::kCertified) return t;
  t.helix = make_certified_helix(curve);
  if (!t.helix) t.curve = make_certified(curve.data);
  return t;
}

}  // namespace

VerifiedRun verify_periods(const nurbs_io::LoadedCurve& curve, const ReferenceCurve& ref, const RunConfig& cfg,
                           std::vector<CommandedPeriod> periods, unsigned threads, const Progress& progress) {
  const CertifiedTier cert = certified_for(curve, cfg);
  auto measures = measure_steps(ref, cert, periods, cfg.period_s, threads, progress);
  return fold_measured_steps(curve, ref, cfg, std::move(periods), std::move(measures), threads);
}

VerifiedRun fold_measured_steps(const nurbs_io::LoadedCurve& curve, const ReferenceCurve& ref, const RunConfig& cfg,
                                std::vector<CommandedPeriod> periods, std::vector<StepMeasure> measures,
                                unsigned threads) {
  RunConfig keeping = cfg;
  keeping.keep_records = true;
  MeasuredFold fold(curve, ref, keeping, threads);
  for (std::size_t k = 0; k < periods.size(); ++k) fold.add(periods[k], measures[k]);
  return fold.finish();
}

struct MeasuredFold::State {
  State(const nurbs_io::LoadedCurve& c, const ReferenceCurve& r, const RunConfig& cfg, unsigned threads)
      : curve(c), ref(r), cert(certified_for(c, cfg)), run(new_run(c, r, cert, cfg, threads)), fold(r, run) {}
  const nurbs_io::LoadedCurve& curve;
  const ReferenceCurve& ref;
  CertifiedTier cert;
  VerifiedRun run;
  RunFold fold;
};

MeasuredFold::MeasuredFold(const nurbs_io::LoadedCurve& curve, const ReferenceCurve& ref, const RunConfig& cfg,
                           unsigned threads)
    : state_(std::make_unique<State>(curve, ref, cfg, threads)) {}

MeasuredFold::~MeasuredFold() = default;

void MeasuredFold::add(const CommandedPeriod& p, const StepMeasure& m) {
  state_->fold.add(p, m);
  if (state_->run.config.keep_records) {
    state_->run.periods.push_back(p);
    state_->run.measures.push_back(m);
  }
}

VerifiedRun MeasuredFold::finish() {
  State& st = *state_;
  st.fold.finish(st.ref);
  if (measures_time_bounds(st.run.config)) time_bounds(st.curve, st.run.config, st.run.metrics);
  return std::move(st.run);
}

/// The state of a PeriodStream: the run, its fold, the chunk not yet measured.
struct PeriodStream::State {
  State(const nurbs_io::LoadedCurve& c, const ReferenceCurve& r, const RunConfig& cfg, unsigned t, Progress p)
      : curve(c),
        ref(r),
        cert(certified_for(c, cfg)),
        threads(t),
        progress(std::move(p)),
        run(new_run(c, r, cert, cfg, t)),
        fold(r, run) {
    chunk.reserve(std::min<std::size_t>(cfg.record_chunk, 1 << 20));
  }
  const nurbs_io::LoadedCurve& curve;
  const ReferenceCurve& ref;
  CertifiedTier cert;
  unsigned threads;
  Progress progress;
  VerifiedRun run;
  RunFold fold;
  std::vector<CommandedPeriod> chunk;
  std::size_t measured = 0;

  void measure_chunk() {
    Progress chunk_progress;
    if (progress) chunk_progress = [&](std::size_t done, std::size_t n) { progress(measured + done, measured + n); };
    const auto measures = measure_steps(ref, cert, chunk, run.config.period_s, threads, chunk_progress);
    for (std::size_t k = 0; k < chunk.size(); ++k) fold.add(chunk[k], measures[k]);
    measured += chunk.size();
    chunk.clear();
  }
};

PeriodStream::PeriodStream(const nurbs_io::LoadedCurve& curve, const ReferenceCurve& ref, const RunConfig& cfg,
                           unsigned threads, Progress progress)
    : state_(std::make_unique<State>(curve, ref, cfg, threads, std::move(progress))) {}

PeriodStream::~PeriodStream() = default;

void PeriodStream::add(const CommandedPeriod& p) {
  if (state_->run.config.keep_records) {
    state_->run.periods.push_back(p);
    return;
  }
  state_->chunk.push_back(p);
  if (state_->chunk.size() >= state_->run.config.record_chunk) state_->measure_chunk();
}

VerifiedRun PeriodStream::finish() {
  State& st = *state_;
  if (st.run.config.keep_records)
    return verify_periods(st.curve, st.ref, st.run.config, std::move(st.run.periods), st.threads, st.progress);
  st.measure_chunk();
  st.fold.finish(st.ref);
  if (measures_time_bounds(st.run.config)) time_bounds(st.curve, st.run.config, st.run.metrics);
  return std::move(st.run);
}

VerifiedRun verify_run(const nurbs_io::LoadedCurve& curve, const ReferenceCurve& ref, const RunConfig& cfg,
                       unsigned threads, const Progress& progress) {
  if (cfg.keep_records) return verify_periods(curve, ref, cfg, run_core(curve, cfg), threads, progress);
  PeriodStream stream(curve, ref, cfg, threads, progress);
  run_core_into(curve, cfg, [&](const CommandedPeriod& p) { stream.add(p); });
  return stream.finish();
}

}  // namespace nurbs_verify
