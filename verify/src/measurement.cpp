#include "nurbs_verify/measurement.hpp"
#include "nurbs_verify/jerk_time_bound.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <system_error>
#include <thread>

#include "nurbs/batched.hpp"
#include "nurbs/feed_scan.hpp"
#include "nurbs_verify/arc_length.hpp"
#include "nurbs_verify/chord_error.hpp"

namespace nurbs_verify {

const char* scalar_name(CoreScalar s) { return s == CoreScalar::kFloat ? "float" : "double"; }

const char* run_variant_name(const RunConfig& c) { return c.batched ? "batched" : nurbs::variant_name(c.variant); }

std::vector<std::vector<CorePeriod>> run_batched(const std::vector<const nurbs_io::LoadedCurve*>& curves,
                                                 const std::vector<RunConfig>& configs) {
  std::vector<nurbs::BatchedChordLimited::Channel> channels;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    if (!configs[i].chord_tol_mm) throw std::invalid_argument("batched needs a chord tolerance");
    if (configs[i].scalar != CoreScalar::kDouble) throw std::invalid_argument("batched runs in double only");
    channels.push_back({&curves[i]->curve, {configs[i].feed_mm_s, configs[i].period_s, *configs[i].chord_tol_mm}});
  }
  nurbs::BatchedChordLimited batch(channels);
  std::vector<std::vector<CorePeriod>> out(curves.size());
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
      out[i].push_back({p.u_start, p.u_end, p.position, p.feed, p.status, p.flags});
    }
  }
  return out;
}

namespace {

template <class Scalar>
std::vector<CorePeriod> run_in(const nurbs_io::LoadedCurve& loaded, const RunConfig& cfg) {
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
  auto interp = nurbs::make_interpolator(cfg.variant, curve, s);
  std::vector<CorePeriod> out;
  while (!interp->finished()) {
    if (out.size() >= cfg.max_periods) {
      char where[160];
      std::snprintf(where, sizeof where, " periods (at u = %.17g of [%.17g, %.17g]); --max-periods raises the limit",
                    static_cast<double>(interp->u()), static_cast<double>(curve.u_begin()),
                    static_cast<double>(curve.u_end()));
      throw std::runtime_error(std::string(interp->name()) + " did not reach the end of the curve in " +
                               std::to_string(cfg.max_periods) + where);
    }
    const nurbs::Period<Scalar> p = interp->step();
    out.push_back(
        {static_cast<double>(p.u_start),
         static_cast<double>(p.u_end),
         {static_cast<double>(p.position.x), static_cast<double>(p.position.y), static_cast<double>(p.position.z)},
         static_cast<double>(p.feed),
         p.status,
         p.flags});
  }
  return out;
}

Real distance(const RealVec3& a, const nurbs::Vec3<double>& b) {
  const Real dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  return sqrt(dx * dx + dy * dy + dz * dz);
}

}  // namespace

std::vector<CorePeriod> run_core(const nurbs_io::LoadedCurve& curve, const RunConfig& cfg) {
  if (nurbs::variant_needs_chord_tolerance(cfg.variant) && !cfg.chord_tol_mm)
    throw std::invalid_argument(std::string(nurbs::variant_name(cfg.variant)) + " needs a chord tolerance");
  return cfg.scalar == CoreScalar::kFloat ? run_in<float>(curve, cfg) : run_in<double>(curve, cfg);
}

ReferenceCurve make_reference(const nurbs_io::CurveData& d) {
  std::vector<std::array<double, 3>> points;
  points.reserve(d.control_points.size());
  for (const auto& p : d.control_points) points.push_back({p.x, p.y, p.z});
  return ReferenceCurve(d.degree, d.knots, points, d.weights);
}

StepMeasure measure_step(const ReferenceCurve& ref, const CorePeriod& p, double period_s) {
  const Real a(p.u_start), b(p.u_end);
  StepMeasure m;
  // Eq. 15 and 14 in the reference's arithmetic: rho = |C'|^3 / |C' x C''|.
  const auto [speed, bend] = speed_and_bend(ref.derivatives(a));
  const Real s = Real(p.feed_mm_s) * Real(period_s);
  if (speed > 0) m.chord_estimate_mm = (s * s * bend / (8 * speed * speed * speed)).convert_to<double>();
  const Real arc = arc_length(ref, a, b).length;
  m.arc_mm = arc.convert_to<double>();
  if (speed > 0) {
    const Real v = arc / Real(period_s);
    m.normal_accel_mm_s2 = (v * v * bend / (speed * speed * speed)).convert_to<double>();
  }
  m.chord_mm = chord_error(ref, a, b).distance.convert_to<double>();
  m.eval_error_mm = distance(ref.point(b), p.position).convert_to<double>();
  return m;
}

VerifiedRun verify_run(const nurbs_io::LoadedCurve& curve, const ReferenceCurve& ref, const RunConfig& cfg,
                       unsigned threads, const Progress& progress) {
  return verify_periods(curve, ref, cfg, run_core(curve, cfg), threads, progress);
}

namespace {

/// max and min that keep a NaN, the worst value, instead of skipping it (std::max(a, NaN) is a).
double worst_max(double a, double b) { return std::isnan(b) || b > a ? b : a; }
double worst_min(double a, double b) { return std::isnan(b) || b < a ? b : a; }

/// Whether a period's commanded values are all finite (else the reference does not measure it).
bool finite_period(const CorePeriod& p) {
  return std::isfinite(p.u_start) && std::isfinite(p.u_end) && std::isfinite(p.position.x) &&
         std::isfinite(p.position.y) && std::isfinite(p.position.z) && std::isfinite(p.feed_mm_s);
}

/// Every step measured against the reference, spread over `threads` threads.
std::vector<StepMeasure> measure_steps(const ReferenceCurve& ref, const std::vector<CorePeriod>& periods,
                                       double period_s, unsigned threads, const Progress& progress) {
  const std::size_t n = periods.size();
  std::vector<StepMeasure> measures(n);
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  std::atomic<std::size_t> next{0}, done{0};
  constexpr std::size_t kChunk = 8;
  auto worker = [&] {
    for (;;) {
      const std::size_t first = next.fetch_add(kChunk);
      if (first >= n) return;
      const std::size_t last = std::min(n, first + kChunk);
      for (std::size_t i = first; i < last; ++i) {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        measures[i] =
            finite_period(periods[i]) ? measure_step(ref, periods[i], period_s) : StepMeasure{nan, nan, nan, nan, nan};
      }
      done += last - first;
    }
  };
  std::vector<std::thread> pool;
  try {
    for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  } catch (const std::system_error&) {  // the system starts fewer threads: go on with those
    if (pool.empty()) worker();
  }
  if (progress) {
    while (done.load() < n) {
      progress(done.load(), n);
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    progress(n, n);
  }
  for (auto& t : pool) t.join();
  return measures;
}

/// Chord errors, feed fluctuations and feeds over the steps.
void step_metrics(const VerifiedRun& run, RunMetrics& m) {
  const RunConfig& cfg = run.config;
  const std::size_t n = run.periods.size();
  if (cfg.chord_tol_mm) m.steps_over_tol = 0;
  double chord_sq = 0, fluct_sq = 0;
  std::size_t full = 0;
  m.feed_min_mm_s = m.actual_feed_min_mm_s = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const CorePeriod& p = run.periods[i];
    const StepMeasure& s = run.measures[i];
    m.chord_error_max_mm = worst_max(m.chord_error_max_mm, s.chord_mm);
    chord_sq += s.chord_mm * s.chord_mm;
    if (cfg.chord_tol_mm && s.chord_mm > *cfg.chord_tol_mm) ++*m.steps_over_tol;
    m.eval_error_max_mm = worst_max(m.eval_error_max_mm, s.eval_error_mm);
    m.chord_estimate_max_mm = worst_max(m.chord_estimate_max_mm, s.chord_estimate_mm);
    if (p.flags != 0) ++m.safeguarded_steps;
    const double planned = p.feed_mm_s * cfg.period_s;
    if (p.status == nurbs::StepStatus::kFull) {
      const double f = std::abs(s.arc_mm / planned - 1.0);
      m.feed_fluctuation_max = worst_max(m.feed_fluctuation_max, f);
      fluct_sq += f * f;
      ++full;
      m.feed_min_mm_s = worst_min(m.feed_min_mm_s, p.feed_mm_s);
      m.actual_feed_min_mm_s = worst_min(m.actual_feed_min_mm_s, s.arc_mm / cfg.period_s);
    } else {
      m.last_step_fraction = s.arc_mm / planned;
    }
  }
  if (full == 0) m.feed_min_mm_s = m.actual_feed_min_mm_s = 0;
  m.chord_error_rms_mm = n ? std::sqrt(chord_sq / static_cast<double>(n)) : 0;
  m.feed_fluctuation_rms = full ? std::sqrt(fluct_sq / static_cast<double>(full)) : 0;
}

/// Kinematics over the full periods (v_k = arc_k / T, a_k, j_k by differences) and how much
/// of the curve the run covered.
void kinematics(const VerifiedRun& run, RunMetrics& m) {
  const double T = run.config.period_s;
  const std::size_t n = run.periods.size();
  double traversed = 0;
  for (std::size_t i = 0; i < n; ++i) {
    traversed += run.measures[i].arc_mm;
    m.normal_accel_max_mm_s2 = worst_max(m.normal_accel_max_mm_s2, run.measures[i].normal_accel_mm_s2);
  }
  double prev_a = 0;
  for (std::size_t i = 1; i < n; ++i) {
    if (run.periods[i].status != nurbs::StepStatus::kFull) break;  // the last, partial period is no speed
    const double a = (run.measures[i].arc_mm - run.measures[i - 1].arc_mm) / (T * T);
    m.accel_max_mm_s2 = worst_max(m.accel_max_mm_s2, std::abs(a));
    if (i >= 2) m.jerk_max_mm_s3 = worst_max(m.jerk_max_mm_s3, std::abs(a - prev_a) / T);
    prev_a = a;
  }
  for (std::size_t i = 0; i < n; ++i)
    m.actual_feed_max_mm_s = worst_max(m.actual_feed_max_mm_s, run.measures[i].arc_mm / T);
  if (n) {
    m.start_feed_mm_s = run.measures[0].arc_mm / T;
    std::size_t last_full = n - 1;
    while (last_full > 0 && run.periods[last_full].status != nurbs::StepStatus::kFull) --last_full;
    m.end_feed_mm_s = run.measures[last_full].arc_mm / T;
  }
  m.execution_rate = m.arc_length_mm > 0 ? traversed / m.arc_length_mm : 0;
  m.end_residual_mm = m.arc_length_mm - traversed;
}

/// lookahead: the jerk-free and jerk-limited lower bounds on the time, on the core's
/// sampled feed limit (speed, not accuracy, is what the bounds measure).
void time_bounds(const nurbs_io::LoadedCurve& curve, const RunConfig& cfg, RunMetrics& m) {
  const nurbs::FeedLimits<double> limits{cfg.feed_mm_s, cfg.chord_tol_mm.value_or(0.0), cfg.period_s,
                                         cfg.normal_accel_mm_s2};
  const auto samples = nurbs::sample_feed_limit(curve.curve, limits, kTimeBoundSpacingMm);
  m.time_bound_s = nurbs::time_optimal_bound(samples, cfg.max_accel_mm_s2, cfg.start_feed_mm_s, cfg.end_feed_mm_s);
  JerkBoundInput bound{
      {}, {}, cfg.feed_mm_s, cfg.max_accel_mm_s2, cfg.max_jerk_mm_s3, cfg.start_feed_mm_s, cfg.end_feed_mm_s};
  for (const auto& x : samples) bound.s.push_back(x.s), bound.limit.push_back(x.limit);
  m.time_bound_jerk_s = jerk_limited_time_bound(bound).time_s;
}

/// Steps whose (u_start, u_end] holds a knot of multiplicity >= p, reported apart.
void knot_crossings(const ReferenceCurve& ref, const VerifiedRun& run, RunMetrics& m) {
  const double T = run.config.period_s;
  const auto& bp = ref.breakpoints();
  const auto& mult = ref.breakpoint_multiplicity();
  std::vector<double> heavy_knots;
  for (std::size_t k = 1; k + 1 < bp.size(); ++k)
    if (mult[k] >= static_cast<int>(ref.degree())) heavy_knots.push_back(bp[k].convert_to<double>());
  for (std::size_t i = 0; i < run.periods.size() && !heavy_knots.empty(); ++i) {
    const CorePeriod& p = run.periods[i];
    const auto it = std::upper_bound(heavy_knots.begin(), heavy_knots.end(), p.u_start);
    if (it == heavy_knots.end() || *it > p.u_end) continue;
    ++m.knot_crossing_steps;
    m.knot_crossing_chord_error_max_mm = worst_max(m.knot_crossing_chord_error_max_mm, run.measures[i].chord_mm);
    if (p.status == nurbs::StepStatus::kFull)
      m.knot_crossing_feed_fluctuation_max =
          worst_max(m.knot_crossing_feed_fluctuation_max, std::abs(run.measures[i].arc_mm / (p.feed_mm_s * T) - 1.0));
  }
}

}  // namespace

VerifiedRun verify_periods(const nurbs_io::LoadedCurve& curve, const ReferenceCurve& ref, const RunConfig& cfg,
                           std::vector<CorePeriod> periods, unsigned threads, const Progress& progress) {
  VerifiedRun run;
  run.curve_name = curve.data.name;
  run.curve_path = curve.path;
  run.config = cfg;
  run.periods = std::move(periods);
  run.measures = measure_steps(ref, run.periods, cfg.period_s, threads, progress);
  RunMetrics& m = run.metrics;
  const std::size_t n = run.periods.size();
  m.steps = n;
  m.duration_s = static_cast<double>(n) * cfg.period_s;
  const ArcLength whole = curve_length(ref);
  m.arc_length_mm = whole.length.convert_to<double>();
  m.arc_quadrature_error_mm = whole.error_estimate.convert_to<double>();
  step_metrics(run, m);
  kinematics(run, m);
  if (cfg.variant == nurbs::Variant::kLookahead && !cfg.batched) time_bounds(curve, cfg, m);
  knot_crossings(ref, run, m);
  if (n) {
    const CorePeriod& last = run.periods.back();
    m.end_error_mm = distance(ref.point(ref.u_end()), last.position).convert_to<double>();
    m.end_parameter_error = std::abs((Real(last.u_end) - ref.u_end()).convert_to<double>());
  }
  return run;
}

}  // namespace nurbs_verify
