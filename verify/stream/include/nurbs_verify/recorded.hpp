#pragma once
// A recorded position stream measured against its program (issue #47): every sample matched to
// the path by geometry (stream_match.hpp), its contour error the distance to the path there;
// each move's steps (samples whose feet lie on it, sample to sample) measured as a run: arc
// along the move, chord error against the segment the machine moved along, feed fluctuation;
// then the program's figures (program_figures.hpp). Nothing here comes from core/.

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "nurbs_io/position_stream.hpp"
#include "nurbs_io/toolpath.hpp"
#include "nurbs_verify/measurement.hpp"
#include "nurbs_verify/program_figures.hpp"
#include "nurbs_verify/stream_match.hpp"

namespace nurbs_verify {

/// A sample this near an arc's plane has its step measured in the circle's closed form, mm
/// (farther: by the arc's NURBS, the certified tier's).
inline constexpr double kArcPlaneSlackMm = 1e-9;

struct RecordedSettings {
  std::optional<double> feed_mm_s;                 ///< --feed: else each move's F word
  std::optional<double> chord_tol_mm;              ///< counts steps over it
  double max_accel_mm_s2 = 0, max_jerk_mm_s3 = 0;  ///< the time bounds: A_max, and J_max for the jerk-limited one
  /// Arc of each pass's ends the stream may leave uncovered beyond a blend's reach, mm
  /// (--coverage-tol). Default kCoverageGapPeriods x V T.
  std::optional<double> coverage_gap_mm;
  /// Keep every step's period and measure in the move's run (for --trace); else folded.
  bool keep_records = true;
  /// Steps of a move measured at once, then folded into its metrics: memory bounded by the
  /// chunk, not the stream (as core runs' RunConfig::record_chunk).
  std::size_t record_chunk = std::size_t{1} << 16;
  /// Each axis' limits (--ini, --axis-max-vel/-accel/-jerk): the stream's axes are held to them.
  AxisLimits axis_limits;
  /// The tier that finds the samples' feet and contour errors and measures the steps between.
  ReferenceTier reference = ReferenceTier::kCertified;
};

/// One move of the program and the samples whose feet lie on it.
struct RecordedSegment {
  std::size_t segment = 0;          ///< in the toolpath, from 0
  std::size_t first = 0, last = 0;  ///< its first and last sample
  std::size_t samples = 0;          ///< samples on it
  /// Its steps as a run: periods from foot to foot between consecutive samples both on it; the
  /// arc along it and the chord error against the samples' segment (kept only with keep_records);
  /// the samples' contour errors in its metrics; accelerations and jerk from the stream's own
  /// consecutive positions (source RecordedSource, config.feed_mm_s the commanded feed).
  VerifiedRun run;
  double contour_max_mm = 0, contour_rms_mm = 0;
  double start_gap_mm = 0, end_gap_mm = 0;  ///< arc of the move before its first foot, after its last: reported
  std::vector<std::string> faults;          ///< its steps' faults, one line each
};

struct RecordedRun {
  std::string stream_path;
  std::size_t samples = 0;
  StreamMatch match;                              ///< every sample's foot, distance and state
  std::vector<double> feed_mm_s;                  ///< per move: the commanded feed it is measured at
  std::vector<RecordedSegment> segments;          ///< the moves samples ran, in program order
  std::size_t samples_outside = 0;                ///< between passes (traverses, rest) and off the path
  double contour_max_mm = 0, contour_rms_mm = 0;  ///< over every sample on the path
  std::vector<std::string> faults;                ///< the match's: off the path, back, jumps, coverage
  ProgramFigures program;                         ///< corners, axes and passes over the whole program
};

/// Thrown for settings the program and stream cannot be measured with (no feed for a move, a
/// period that is not positive): exit 2.
class RecordedError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Matches the stream to the program's path, measures each move's steps, and the program's figures.
RecordedRun verify_recorded(const nurbs_io::Toolpath& program, const nurbs_io::PositionStream& stream,
                            const RecordedSettings& settings, unsigned threads);

/// Every failure of a recorded run: the match's, the program's, and each move's steps'.
std::vector<std::string> recorded_failures(const RecordedRun& run);

}  // namespace nurbs_verify
