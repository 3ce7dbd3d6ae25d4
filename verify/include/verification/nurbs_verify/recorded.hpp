#pragma once
// A recorded position stream measured against the reference: each sample's foot point on the
// curve and contour error, each step's arc along the curve and chord error against the segment
// the machine moved along. Nothing here comes from core/: the samples carry no parameter.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "nurbs_io/position_stream.hpp"
#include "nurbs_io/toolpath.hpp"
#include "nurbs_verify/measurement.hpp"
#include "nurbs_verify/program_figures.hpp"
#include "nurbs_verify/reference_curve.hpp"

namespace nurbs_verify {

/// A sample belongs to a segment found by the curve itself (no `line` column) while it lies
/// within this distance of it, mm: above a controller's contour error, below any approach move.
inline constexpr double kRecordedMatchToleranceMm = 0.1;
/// Arc of a segment's ends the stream may leave uncovered, in periods of its commanded feed:
/// the first and last samples lie within one period of travel of the ends.
inline constexpr double kCoverageGapPeriods = 2;
/// Feet within this fraction of the parameter domain of a segment's lowest or highest are at
/// its start or end (a sample at C(u_end) rounded to double has its foot a few ulps short).
inline constexpr double kFootEndSlack = 1e-12;
/// A foot moving back less than this along the curve is rounding, mm.
inline constexpr double kBackwardsToleranceMm = 1e-9;

struct RecordedSettings {
  std::optional<double> feed_mm_s;                 ///< --feed: else each segment's F word
  std::optional<double> chord_tol_mm;              ///< counts steps over it
  double max_accel_mm_s2 = 0, max_jerk_mm_s3 = 0;  ///< the time bounds: A_max, and J_max for the jerk-limited one
  /// Arc of each segment's ends the stream may leave uncovered, mm (--coverage-tol): a
  /// controller that blends moves (LinuxCNC's G64) leaves the curve before its end. Default
  /// kCoverageGapPeriods x V T.
  std::optional<double> coverage_gap_mm;
  /// Keep every step's period and measure in the segment's run (for --trace); else folded.
  bool keep_records = true;
  /// Steps of a segment measured at once, then folded into its metrics: memory bounded by the
  /// chunk, not the stream (as core runs' RunConfig::record_chunk).
  std::size_t record_chunk = std::size_t{1} << 16;
  /// Each axis' limits (--ini, --axis-max-vel/-accel/-jerk): the stream's axes are held to them.
  AxisLimits axis_limits;
  /// The tier that finds the samples' feet and contour errors and measures the steps between.
  ReferenceTier reference = ReferenceTier::kCertified;
};

/// One NURBS segment of the program and the samples that ran it.
struct RecordedSegment {
  std::size_t segment = 0;                 ///< in the toolpath, from 0
  std::size_t first = 0, last = 0;         ///< the samples, inclusive
  const char* matched_by = "";             ///< "line" (the stream's line column) or "curve"
  std::vector<double> u_foot, contour_mm;  ///< per sample first..last
  /// Its steps as a run: periods from foot to foot, ending at the sample; measures with the
  /// arc and the chord error against the samples' segment (kept only with keep_records); the
  /// samples' contour errors in its metrics (source RecordedSource, config.feed_mm_s the
  /// commanded feed).
  VerifiedRun run;
  double contour_max_mm = 0, contour_rms_mm = 0;
  double start_gap_mm = 0, end_gap_mm = 0;  ///< arc of the curve before the first foot, after the last
  std::vector<std::string> faults;          ///< coverage failures, one line each
};

struct RecordedRun {
  std::string stream_path;
  std::size_t samples = 0;
  std::vector<RecordedSegment> segments;  ///< the matched ones, in program order
  std::vector<int> segment_of_sample;     ///< per sample: its segment (from 0), -1 outside every one
  std::size_t samples_outside = 0;        ///< approach moves, dwells and rest before and after
  std::vector<std::string> faults;        ///< segments no sample ran, one line each
  ProgramFigures program;                 ///< corners, axes and passes over the whole program
};

/// Thrown for settings the program and stream cannot be measured with (no feed for a segment,
/// a period that is not positive): exit 2.
class RecordedError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Matches every NURBS segment of the program with its samples (by line when the stream and the
/// program have lines, else by the curve: from the first sample within kRecordedMatchToleranceMm
/// of its start while the samples stay within it; the segment runs from its lowest foot to its
/// highest, so rest at either end stays outside), then measures each.
RecordedRun verify_recorded(const nurbs_io::Toolpath& program, const nurbs_io::PositionStream& stream,
                            const RecordedSettings& settings, unsigned threads);

/// Every failure of a recorded run: faults of the run and of each segment, and its steps' period faults.
std::vector<std::string> recorded_failures(const RecordedRun& run);

}  // namespace nurbs_verify
