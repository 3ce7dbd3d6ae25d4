#pragma once
// The curve file format of data/README.md, read safely: any defect in a file becomes one
// CurveFileError line naming the file, the field, the index and the value.

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "nurbs/nurbs_curve.hpp"
#include "nurbs_io/arc_geometry.hpp"

namespace nurbs_io {

/// The raw numbers of a curve file, as written (2-D points get z = 0).
struct CurveData {
  std::string name;
  std::string units;   ///< always "mm" (the only unit accepted)
  std::string source;  ///< provenance text
  int degree = 0;
  std::vector<double> knots;
  std::vector<nurbs::Vec3<double>> control_points;  ///< mm
  std::vector<double> weights;                      ///< one per point (1 when absent)
  bool planar = false;                              ///< the file gave [x, y] points
};

/// What a program's block is: a NURBS block, a line (G1), a planar arc (G2/G3) or a helix's fit.
enum class MoveKind { kNurbs, kLine, kArc, kHelix };

/// How the controller may join a move to the next one (RS-274's group 13): blend within a
/// tolerance (G64, P the tolerance, none without P), follow the path exactly (G61) or stop (G61.1).
enum class PathMode { kBlend, kExactPath, kExactStop };
struct PathControl {
  PathMode mode = PathMode::kBlend;
  std::optional<double> tolerance_mm;  ///< G64 P, mm
  std::optional<double> naive_cam_mm;  ///< G64 Q, mm: LinuxCNC's naive-CAM tolerance (none: P's)
};

/// A file's data and the validated curve built from it.
struct LoadedCurve {
  std::string path;
  CurveData data;
  nurbs::NurbsCurve<double> curve;
  /// Where a G-code program says it (else 0 and nothing): the block's first and last program
  /// lines, as a controller reports them while it runs the block (LinuxCNC's motion.program-line),
  /// and the feed its modal F word commands, mm/s.
  std::size_t first_line = 0, last_line = 0;
  std::optional<double> feed_mm_s;
  MoveKind move = MoveKind::kNurbs;
  PathControl path_control{};        ///< in force when the move ends (how it joins the next)
  double fit_distance_mm = 0;        ///< a helix: its fit's bound on the distance to the helix
  std::optional<ArcGeometry> arc{};  ///< an arc or helix: its closed form
};

/// Raised for every defect of a curve file; what() is one line starting with the path.
class CurveFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Largest file accepted, bytes, and most control points: beyond these a file is refused
/// rather than exhausting memory.
inline constexpr std::size_t kMaxCurveFileBytes = 64u << 20;
inline constexpr std::size_t kMaxControlPoints = 1u << 20;

/// Parses and validates the JSON text of a curve (path is used in messages only).
LoadedCurve parse_curve(const std::string& json_text, const std::string& path);

/// Reads, parses and validates a curve file.
LoadedCurve load_curve(const std::string& path);

/// The curve as a curve-file JSON text (17 significant digits, exact round trip).
std::string curve_to_json(const CurveData& data);

/// Length of the control polygon, mm, summed from the first point: never shorter than the
/// curve, so L / (V T) bounds a run's periods from below (every tool's run estimate).
double control_polygon_length(const std::vector<nurbs::Vec3<double>>& points);

}  // namespace nurbs_io
