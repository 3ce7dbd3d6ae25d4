#pragma once
// One verified run: the core interpolator drives the curve period by period, then every
// step is measured against the reference (true arc length, exact chord error, evaluation
// error), in parallel since steps are independent.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "nurbs/variants.hpp"
#include "nurbs_io/curve_file.hpp"
#include "nurbs_verify/certified_curve.hpp"
#include "nurbs_verify/certified_helix.hpp"
#include "nurbs_verify/certified_step.hpp"
#include "nurbs_verify/gates.hpp"
#include "nurbs_verify/reference_curve.hpp"
#include "nurbs_verify/run_source.hpp"

namespace nurbs_verify {

/// Which tier of the reference measures a run's steps: the certified one (double intervals,
/// every figure an enclosure; certified_step.hpp) or the 50-digit one it is cross-checked with.
enum class ReferenceTier { kCertified, kMp50 };
/// "certified" or "mp50", as --reference spells it.
const char* reference_tier_name(ReferenceTier tier);

/// How a run is run: the commanded feed and period, the chord tolerance, the motion limits a
/// planner plans under, and how long and with what records it may run.
struct RunSettings {
  double feed_mm_s = 0;                ///< commanded feed V_c
  double period_s = 0;                 ///< interpolation period T
  std::optional<double> chord_tol_mm;  ///< e_max; required by chord-limited
  /// The look-ahead variant's motion bounds (0: not given); see nurbs::InterpolationSettings.
  double max_accel_mm_s2 = 0, max_jerk_mm_s3 = 0, normal_accel_mm_s2 = 0;
  double start_feed_mm_s = 0, end_feed_mm_s = 0;
  /// Most periods the run may take before it is stopped (--max-periods).
  std::size_t max_periods = 20'000'000;
  /// Seconds one call of a plug-in may take (--plugin-time-limit).
  double plugin_call_time_limit_s = gates::kPluginCallTimeLimitS;
  /// Seconds a plug-in's whole run may take (--plugin-run-limit).
  double plugin_run_time_limit_s = gates::kPluginRunTimeLimitS;
  /// Keep every period's record in VerifiedRun (a trace needs them, ~110 bytes a period).
  /// Without, periods are measured record_chunk at a time and folded into the metrics: the
  /// run's memory is bounded whatever its length.
  bool keep_records = true;
  /// Periods run, measured and folded into the metrics at a time when records are not kept.
  std::size_t record_chunk = 1 << 16;
  /// The reference tier the steps are measured by (--reference).
  ReferenceTier reference = ReferenceTier::kCertified;
  /// --reference mp50: the most seconds a run's estimated 50-digit work may take (--max-mp50-seconds).
  double max_mp50_seconds = 600;
};

/// One run: what produced its periods and how it was run.
struct RunConfig : RunSettings {
  RunSource source;
};

/// Whether a run's machining time is measured against the time-optimal bounds: a planner's
/// (lookahead) always, a recorded stream's when A_max was given.
bool measures_time_bounds(const RunConfig& config);

/// One period as its source commanded it (converted exactly to double): parameters, the
/// commanded position C(u_end) in mm, the feed V_k it was planned with, status and flags.
using CommandedPeriod = nurbs::Period<double>;

/// One period as the reference measured it. Where the tier encloses a figure, the enclosure's
/// ends are kept beside it (equal under mp50): an error's figure is its upper end, a length's
/// the enclosure's midpoint.
struct StepMeasure {
  double arc_mm = 0;                    ///< true arc length from u_start to u_end
  double chord_mm = 0;                  ///< exact chord error of the step
  double eval_error_mm = 0;             ///< |commanded position - reference C(u_end)|; 0 for a recorded step
  double arc_lo_mm = 0, arc_hi_mm = 0;  ///< the arc length lies in [arc_lo_mm, arc_hi_mm]
  double chord_lo_mm = 0;               ///< the chord error lies in [chord_lo_mm, chord_mm]
  double chord_at_u = 0;                ///< where the chord error is reached (at least chord_lo_mm there)
  double eval_error_lo_mm = 0;          ///< the evaluation error lies in [eval_error_lo_mm, eval_error_mm]
  bool by_fallback = false;             ///< the certified tier did not decide it: measured by mp50
  bool by_wide = false;                 ///< decided by the certified tier in its wide arithmetic
  /// The paper's estimate of the same chord error, eq. 14: (V_k T)^2 / (8 rho(u_k)), with
  /// rho (eq. 15) from the reference's derivatives at u_start.
  double chord_estimate_mm = 0;
  /// Normal acceleration v^2 / rho over the step, v = arc / T, rho the reference's at u_start (mm/s^2).
  double normal_accel_mm_s2 = 0;
};

/// The tier that decided a figure, as a trace's `tier` column spells it: "certified" (double
/// intervals), "certified-wide" (the certified tier's MPFR intervals) or "mp50" (the 50-digit
/// path, whose figure is its own enclosure).
inline const char* step_tier_name(bool by_fallback, bool by_wide) {
  return by_fallback ? "mp50" : by_wide ? "certified-wide" : "certified";
}

struct RunMetrics {
  std::size_t steps = 0;     ///< periods, the partial last one included
  double duration_s = 0;     ///< steps * T (a controller spends whole periods)
  double arc_length_mm = 0;  ///< reference length of the whole curve
  double chord_error_max_mm = 0, chord_error_rms_mm = 0;
  /// The step (0-based) with the largest chord error, and the parameter in it where it is reached.
  std::size_t chord_error_max_step = 0;
  double chord_error_max_at_u = 0;
  std::optional<std::size_t> steps_over_tol;  ///< chord error > e_max; none without e_max
  /// Steps whose chord error enclosure straddles e_max: neither over nor within (never guessed).
  std::optional<std::size_t> steps_undecided;
  /// Steps the certified tier could not narrow enough, measured by the 50-digit tier instead;
  /// and whether the whole length was.
  std::size_t steps_by_fallback = 0;
  bool arc_length_by_fallback = false;
  /// Steps (and whether the whole length) the certified tier decided only in its wide arithmetic
  /// (certified, as the double ones are).
  std::size_t steps_by_wide = 0;
  bool arc_length_by_wide = false;
  /// The enclosures' lower ends of the figures above and below: the true maximum lies in
  /// [X_lo, X] (the whole length in [arc_length_lo_mm, arc_length_hi_mm]).
  double chord_error_max_lo_mm = 0, eval_error_max_lo_mm = 0, feed_fluctuation_max_lo = 0;
  double arc_length_lo_mm = 0, arc_length_hi_mm = 0;
  double feed_fluctuation_max = 0, feed_fluctuation_rms = 0;  ///< |arc/(V_k T) - 1|, full steps
  double feed_min_mm_s = 0;                                   ///< lowest planned V_k over full steps
  double actual_feed_min_mm_s = 0;                            ///< lowest arc / T over full steps
  double end_error_mm = 0;                                    ///< |last commanded position - reference C(u_end)|
  double end_parameter_error = 0;                             ///< |last u - u_end|
  double last_u = 0;                                          ///< the last period's u_end
  bool ends_with_last = false;   ///< the last period says LAST (lands on u_end), as every finished run's does
  double eval_error_max_mm = 0;  ///< largest eval_error_mm: a commanded position's distance from C(u)
  /// A recorded stream's samples (every one, the first included): their largest and RMS distance
  /// from the curve, their foot points', mm; 0 for commanded runs.
  double contour_error_max_mm = 0, contour_error_rms_mm = 0;
  /// The largest distance of a sample from the curve lies in [contour_error_max_lo_mm,
  /// contour_error_max_hi_mm] (the largest of the samples' enclosures' ends; under mp50 both the
  /// figure above).
  double contour_error_max_lo_mm = 0, contour_error_max_hi_mm = 0;
  /// Certified runs of a stream: samples whose foot the 50-digit search found (the certified
  /// one could not narrow their distance to kDecidedErrorWidthMm).
  std::size_t feet_by_fallback = 0;
  std::size_t feet_by_wide = 0;        ///< samples whose certified foot needed the wide arithmetic
  double chord_estimate_max_mm = 0;    ///< largest eq. 14 estimate over the steps
  double last_step_fraction = 0;       ///< arc of the last (partial) period / (V_k T)
  std::size_t safeguarded_steps = 0;   ///< periods with a StepFlag set (degenerate points)
  double arc_quadrature_error_mm = 0;  ///< the quadrature's own error estimate, summed
  // Kinematics from the reference arc lengths of successive periods (v_k = arc_k / T):
  double accel_max_mm_s2 = 0;         ///< max |v_{k+1} - v_k| / T over full periods
  double jerk_max_mm_s3 = 0;          ///< max |a_{k+1} - a_k| / T over full periods
  double normal_accel_max_mm_s2 = 0;  ///< max v_k^2 / rho(u_k)
  double actual_feed_max_mm_s = 0;    ///< highest arc / T over the periods
  double start_feed_mm_s = 0;         ///< arc / T of the first period
  double end_feed_mm_s = 0;           ///< arc / T of the last full period (the first if there is none)
  /// lookahead runs: the acceleration-limited, jerk-free time-optimal bound on the same feed
  /// limit (nurbs::time_optimal_bound, limit sampled every kTimeBoundSpacingMm), s; 0 otherwise.
  double time_bound_s = 0;
  /// lookahead runs: the jerk-limited lower bound on the same samples (jerk_limited_time_bound:
  /// no motion within A_max and J_max is faster), s; 0 otherwise.
  double time_bound_jerk_s = 0;
  // How much of the curve the run covered.
  double execution_rate = 0;   ///< reference length traversed / the curve's length
  double end_residual_mm = 0;  ///< the curve's length - length traversed
  /// Steps whose (u_start, u_end] holds an interior knot of multiplicity >= p, where C''
  /// (or C') jumps; their errors are reported apart as well.
  std::size_t knot_crossing_steps = 0;
  double knot_crossing_chord_error_max_mm = 0;
  double knot_crossing_feed_fluctuation_max = 0;
};

/// The rules every period of every run keeps, known by identity (not by their messages' text).
enum class PeriodRule {
  kFinite,          ///< parameter, position and feed finite
  kArcWithinFeed,   ///< arc at most gates::kMaxStepArcFactor x V_k T
  kSourceContract,  ///< what the plug-in host checks as the periods arrive (plugin.h's rules)
};

/// A period that broke a rule: the rule and one line naming the period and its values.
struct PeriodFault {
  PeriodRule rule;
  std::string what;
};

/// What a plug-in's run showed besides its periods: its heap allocations in step(), a real-time
/// property reported apart from the geometric verdict (none: not counted), and what it said.
struct PluginFacts {
  std::optional<std::size_t> step_allocations;
  std::vector<std::pair<std::size_t, std::string>> messages;  ///< (period, text), the first kept
  std::size_t message_count = 0;
  std::size_t printed_lines = 0;     ///< lines it printed on stdout during the run (kept out of the output)
  std::vector<std::string> printed;  ///< the first of them
};

struct VerifiedRun {
  std::string curve_name;
  std::string curve_path;
  /// A helix's: the stated bound on how far the NURBS fit a source runs lies from the helix the
  /// reference measures against, mm (in eval_error_mm's figures); 0 for every other curve.
  double fit_distance_mm = 0;
  RunConfig config;
  std::vector<CommandedPeriod> periods;  ///< every period, if config.keep_records
  std::vector<StepMeasure> measures;     ///< their measures, likewise
  RunMetrics metrics;
  /// The first period to break each PeriodRule (run_gates.hpp fails the run on them).
  std::vector<PeriodFault> period_faults;
  std::optional<PluginFacts> plugin_facts;  ///< a plug-in's run only
};

/// Arc between the feed-limit samples of the time-optimal bound, mm (1 um), and the most
/// samples of one curve (beyond it, on curves longer than 1 m, the spacing grows).
inline constexpr double kTimeBoundSpacingMm = 1e-3;
inline constexpr double kTimeBoundMaxSamples = 1 << 20;

/// Runs the core interpolator to the end of the curve. Throws std::invalid_argument for
/// bad settings and std::runtime_error if the run exceeds config.max_periods.
std::vector<CommandedPeriod> run_core(const nurbs_io::LoadedCurve& curve, const RunConfig& config);

/// Progress callback: (steps measured, steps in all); called from the calling thread.
using Progress = std::function<void(std::size_t, std::size_t)>;

/// The reference for a loaded curve file (its raw numbers, not the core object).
ReferenceCurve make_reference(const nurbs_io::CurveData& data);
/// The reference for a program's move: a helix's closed form over its fit's parameter, else its
/// NURBS's numbers as above.
ReferenceCurve make_reference(const nurbs_io::LoadedCurve& curve);
/// A helix move's closed form (its program's numbers), or none for any other curve.
std::optional<HelixNumbers> helix_numbers(const nurbs_io::LoadedCurve& curve);

/// Runs every (curve, config) pair as one lane of a single batched interpolator (double),
/// each lane to its own end, handing each lane's periods to sink(lane, period) as they come
/// (a PeriodStream each: memory bounded however slow a lane).
void run_batched(const std::vector<const nurbs_io::LoadedCurve*>& curves, const std::vector<RunConfig>& configs,
                 const std::function<void(std::size_t lane, const CommandedPeriod&)>& sink);

/// Measures periods that were already run (by run_core).
VerifiedRun verify_periods(const nurbs_io::LoadedCurve& curve, const ReferenceCurve& reference, const RunConfig& config,
                           std::vector<CommandedPeriod> periods, unsigned threads = 0, const Progress& progress = {});

/// Folds steps measured elsewhere into a run's metrics as verify_periods folds the core's:
/// a recorded stream's (recorded.hpp), whose periods carry foot parameters. With max_accel in
/// config, also the time bound on the same curve (and the jerk-limited one with max_jerk).
/// The curve's whole length is measured over `threads` threads (0: every hardware thread).
VerifiedRun fold_measured_steps(const nurbs_io::LoadedCurve& curve, const ReferenceCurve& reference,
                                const RunConfig& config, std::vector<CommandedPeriod> periods,
                                std::vector<StepMeasure> measures, unsigned threads = 0);

/// Steps measured elsewhere folded into a run's metrics as they come, kept in the run only
/// when config.keep_records (a trace writes them): a recorded stream's, a chunk at a time.
class MeasuredFold {
 public:
  /// The curve's whole length measured over `threads` threads (0: every hardware thread).
  MeasuredFold(const nurbs_io::LoadedCurve& curve, const ReferenceCurve& reference, const RunConfig& config,
               unsigned threads = 0);
  ~MeasuredFold();
  MeasuredFold(const MeasuredFold&) = delete;
  MeasuredFold& operator=(const MeasuredFold&) = delete;
  void add(const CommandedPeriod& period, const StepMeasure& measure);
  /// The measured run; once.
  VerifiedRun finish();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// A run's periods measured as they come, config.record_chunk at a time and folded into the
/// metrics (memory bounded whatever the run's length), or all kept and measured at the end
/// when config.keep_records: how the core's runs and a plug-in's are measured alike.
class PeriodStream {
 public:
  PeriodStream(const nurbs_io::LoadedCurve& curve, const ReferenceCurve& reference, const RunConfig& config,
               unsigned threads = 0, Progress progress = {});
  ~PeriodStream();
  PeriodStream(const PeriodStream&) = delete;
  PeriodStream& operator=(const PeriodStream&) = delete;
  void add(const CommandedPeriod& period);
  /// The measured run; once.
  VerifiedRun finish();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// Runs and measures. threads = 0 uses every hardware thread.
VerifiedRun verify_run(const nurbs_io::LoadedCurve& curve, const ReferenceCurve& reference, const RunConfig& config,
                       unsigned threads = 0, const Progress& progress = {});

/// A step from u_start = a of the given arc, planned at feed V: eq. 14's chord estimate
/// (V T)^2 / (8 rho) and the normal acceleration (arc / T)^2 / rho, with rho (eq. 15) the
/// reference's at a (both 0 where C' vanishes).
struct CurvatureMeasures {
  double chord_estimate_mm = 0, normal_accel_mm_s2 = 0;
};
CurvatureMeasures curvature_measures(const ReferenceCurve& reference, const Real& a, const Real& arc_mm,
                                     double feed_mm_s, double period_s);
/// The same from the certified tier's speed |C'| and bend |C' x C''| enclosures at a, through
/// their midpoints: the paper's estimates, not bounds.
CurvatureMeasures curvature_measures(const Enclosure& speed, const Enclosure& bend, double arc_mm, double feed_mm_s,
                                     double period_s);

/// Measures one step against the reference.
StepMeasure measure_step(const ReferenceCurve& reference, const CommandedPeriod& period, double period_s);

/// The certified tier's evaluator for a loaded curve file (its raw numbers, as make_reference).
CertifiedCurve make_certified(const nurbs_io::CurveData& data);

/// The certified tier's helix for a program's helical move (certified_helix.hpp), over its fit.
std::optional<CertifiedHelix> make_certified_helix(const nurbs_io::LoadedCurve& curve);

/// Measures one step by the certified tier: its figures enclosed (certified_step.hpp); a step
/// whose enclosures are too wide to decide (extreme weights) by the 50-digit fallback, marked.
StepMeasure measure_step(const CertifiedCurve& reference, const ReferenceCurve& fallback, const CommandedPeriod& period,
                         double period_s);
/// The same on a helix (certified_helix.hpp), whose fallback is its closed form in 50 digits.
StepMeasure measure_step(const CertifiedHelix& reference, const ReferenceCurve& fallback, const CommandedPeriod& period,
                         double period_s);

}  // namespace nurbs_verify
