#pragma once
// What a recorded stream did with a whole program beyond each move's contour (issue #37): how
// far it cut each corner against the blend tolerance (G64 P) in force there, each axis'
// velocity, acceleration and jerk from the samples against the machine's limits, and each pass
// (moves joined end to end) against the time no controller keeping F could beat.

#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "nurbs_io/position_stream.hpp"
#include "nurbs_io/toolpath.hpp"
#include "nurbs_verify/path_joints.hpp"

namespace nurbs_verify {

struct RecordedRun;
class StreamPath;

/// The blend window's least half-width, mm: samples this near the corner are the blend's.
inline constexpr double kCornerWindowMinMm = 0.01;
/// Times a corner's window is widened to the reach of a blend as deep as the deepest sample in it.
inline constexpr int kCornerWindowWidenings = 3;
/// A corner's deviation may exceed its tolerance by this, mm: the positions' rounding in a
/// stream (halsampler prints micrometres to 6 decimals, 1e-9 mm) and more.
inline constexpr double kCornerDeviationSlackMm = 1e-6;
/// An axis figure may exceed its limit by this fraction: the rounding of positions through
/// second and third differences at a 125 us period.
inline constexpr double kAxisLimitSlack = 1e-6;

/// One corner: where the move `segment` (from 0) ends and the next begins.
struct CornerFigure {
  std::size_t segment = 0;
  std::size_t line = 0;  ///< the program line of the move that ends there (0: none)
  double turn_deg = 0;   ///< how far the tangent turns
  std::array<double, 3> point{};
  /// The blend's largest distance from the programmed path: over the samples whose feet lie
  /// within the corner's window along the path (twice the blend's reach, a period's travel at
  /// least), each sample's contour error (its distance to the path there).
  double deviation_mm = 0;
  std::size_t nearest_sample = 0;  ///< from 0: the sample of that largest distance
  double closest_mm = 0;           ///< how near the stream's polyline passes the corner point
  /// The blend tolerance there (LinuxCNC's tcFindBlendTolerance: the smaller of the two moves'
  /// G64 P, plus the naive-CAM Q between two lines; 0 under G61/G61.1; none for G64 without P).
  std::optional<double> tolerance_mm;
  bool over = false;  ///< deviation over tolerance + kCornerDeviationSlackMm
};

/// A machine's per-axis limits (X, Y, Z), each optional: --axis-max-vel/-accel/-jerk or an INI.
struct AxisLimits {
  std::array<std::optional<double>, 3> velocity_mm_s, accel_mm_s2, jerk_mm_s3;
  std::string source;  ///< where they came from, for messages ("--axis-max-accel", "sim.ini")
  bool any() const;
};

struct AxisFigure {
  char axis = 'X';
  double velocity_max_mm_s = 0, accel_max_mm_s2 = 0, jerk_max_mm_s3 = 0;
  std::size_t velocity_at = 0, accel_at = 0, jerk_at = 0;  ///< sample (from 0) where each is reached
};

/// A pass: moves joined end to end, from one rapid or stop to the next.
struct PassFigure {
  std::size_t first_segment = 0, last_segment = 0;
  double length_mm = 0;  ///< the stream's own path over it (its polyline: a blend's shortcut counts as run)
  double time_s = 0;     ///< the stream's, from its first sample on the pass to its last
  double bound_s =
      0;  ///< sum of the polyline's steps over each one's F, plus the start from rest and the stop at A_max (if given)
};

struct ProgramFigures {
  std::vector<CornerFigure> corners;
  std::array<AxisFigure, 3> axes{};
  AxisLimits limits;
  std::vector<PassFigure> passes;
  std::vector<std::string>
      faults;  ///< corners and samples over their tolerance, axes over their limits, passes faster than F
};

/// Thrown for an INI the limits cannot be read from (file:line and the value): exit 2.
class AxisLimitsError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The largest INI read, bytes (LinuxCNC's sample configurations are under 10 kB).
inline constexpr std::size_t kMaxIniBytes = 1 << 20;

/// The limits of a LinuxCNC INI: [AXIS_X] ... MAX_VELOCITY, MAX_ACCELERATION, MAX_JERK (when
/// present), in its [TRAJ] LINEAR_UNITS (mm or inch).
AxisLimits read_ini_axis_limits(const std::string& path);

/// The figures of a matched stream against its program's path. `accel_mm_s2` (0: none) adds
/// the start from rest and the stop to each pass's bound.
ProgramFigures measure_program(const StreamPath& path, const nurbs_io::PositionStream& stream, const RecordedRun& run,
                               const AxisLimits& limits, double accel_mm_s2);

}  // namespace nurbs_verify
