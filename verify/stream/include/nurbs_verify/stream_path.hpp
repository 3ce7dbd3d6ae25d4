#pragma once
// A program's path as a recorded stream is matched to it (issue #47): its moves end to end, each
// with its arc length along the path and the deviation its path control allows, grouped into
// passes (moves joined end to end, between rapids); and each move's nearest point to a position,
// asked of the reference: closed forms for lines and circular arcs (path_distance.hpp), the
// certified search over a NURBS or a helix (certified_foot.hpp, with the 50-digit search where it
// cannot decide). It knows nothing of interpolators.

#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "nurbs_io/toolpath.hpp"
#include "nurbs_verify/measurement.hpp"
#include "nurbs_verify/path_distance.hpp"
#include "nurbs_verify/path_joints.hpp"
#include "nurbs_verify/reference_curve.hpp"

namespace nurbs_verify {

/// An arc whose end lies off its start's circle by more than this fraction of the radius is a
/// spiral (as LinuxCNC runs it): measured by its NURBS, not the circle's closed form.
inline constexpr double kArcEndOnCircleRelTol = 1e-12;
/// Points per knot span of a NURBS move for its approximate arc length (its progress scale).
inline constexpr int kCurveProgressPointsPerSpan = 16;

/// How a move's nearest point is found.
enum class MoveGeometry { kLine, kArc, kCurve };

struct PathMove {
  MoveGeometry geometry = MoveGeometry::kCurve;
  std::size_t pass = 0;
  double s_begin_mm = 0, length_mm = 0;        ///< where it starts along the path, and its length
  std::array<double, 3> start{}, end{};        ///< its ends
  std::array<double, 3> box_min{}, box_max{};  ///< a box that holds it (its control points')
  double u_begin = 0, u_end = 0;               ///< its NURBS's domain
  PlanarArc arc;                               ///< kArc: its closed form
  /// The deviation from the path its path control promises, mm: G64 P, plus the naive-CAM
  /// tolerance Q where LinuxCNC may merge it with a neighbour; 0 under G61; none under G64
  /// without P (and for a curve file), whose deviation is reported, not judged.
  std::optional<double> tolerance_mm;
  /// Reach of a blend without P (G64 alone) at its start and end along it, mm, and how far such
  /// a blend may cut the corner (a quarter of the shorter move): within the reach a sample may
  /// lie that much farther from the path (on_path_mm).
  double free_blend_start_mm = 0, free_blend_end_mm = 0;
  double free_cut_start_mm = 0, free_cut_end_mm = 0;
};

/// Moves joined end to end, from one rapid or stop to the next.
struct PathPass {
  std::size_t first = 0, last = 0;  ///< its moves
  double s_begin_mm = 0, s_end_mm = 0;
  /// Arc of its start (end) a blend with the rapid before (after) it may leave uncovered, mm.
  double start_reach_mm = 0, end_reach_mm = 0;
};

/// A move's nearest point to a position.
struct PathFoot {
  std::size_t move = 0;
  double fraction = 0;  ///< along the move's length (a NURBS's: its approximate arc scale)
  double u = 0;         ///< the point's parameter on the move's NURBS
  Enclosure distance;   ///< mm
  bool by_fallback = false, by_wide = false;
};

/// A sample farther than this beyond its move's promise from the path is off it, mm: above any
/// contour error a controller keeps, below any approach move.
inline constexpr double kOffPathMm = 0.1;

class StreamPath {
 public:
  StreamPath(const nurbs_io::Toolpath& program, ReferenceTier tier);
  ~StreamPath();
  StreamPath(const StreamPath&) = delete;
  StreamPath& operator=(const StreamPath&) = delete;

  const nurbs_io::Toolpath& program() const { return program_; }
  const std::vector<PathMove>& moves() const { return moves_; }
  const std::vector<PathPass>& passes() const { return passes_; }

  /// Move i's nearest point to q; `hint`, the previous foot's u on it (NaN: none), only speeds
  /// a NURBS's search. Thread-safe for distinct moves and, once a move is prepared, for one.
  PathFoot foot(std::size_t i, const std::array<double, 3>& q, double hint) const;
  /// Builds what foot(i) needs (a NURBS move's reference and search), once.
  void prepare(std::size_t i) const;
  /// Where a foot lies along the path, mm.
  double progress_mm(const PathFoot& f) const;
  /// How far a sample whose foot is `f` may lie from the path and still be on it, mm:
  /// kOffPathMm beyond its move's promise (G64 P and Q), plus a free blend's cut where the foot
  /// lies within its reach of a corner. Nearer, a deviation is measured and judged.
  double on_path_mm(const PathFoot& f) const;
  /// A point of move i at `fraction` of it (approximate on a NURBS: its progress scale's).
  std::array<double, 3> point(std::size_t i, double fraction) const;
  /// How far a blend with a straight rapid from (to) `other` reaches into move i from its start
  /// (end), mm: LinuxCNC's reach at the turn between them for a cut of the move's G64 P, at most
  /// a quarter of its length (kBlendLengthRatio); 0 under G61 or where `other` is its end itself.
  double rapid_blend_reach(std::size_t i, const std::array<double, 3>& other, bool at_end) const;
  /// The distance from q to move i's box: a lower bound of its distance, mm.
  double box_distance(std::size_t i, const std::array<double, 3>& q) const;
  /// Move i's reference curve (built on first use).
  const ReferenceCurve& reference(std::size_t i) const;
  /// The NURBS parameter of an arc move at `fraction` of its sweep (its rational quadratic
  /// pieces' stereographic parameter, P&T eq. 7.33: tan(psi/2) = tan(theta/2) (2t - 1)).
  double arc_u(std::size_t i, double fraction) const;

 private:
  struct Curve;
  const nurbs_io::Toolpath& program_;
  ReferenceTier tier_;
  std::vector<PathMove> moves_;
  std::vector<PathPass> passes_;
  mutable std::vector<std::unique_ptr<Curve>> curves_;
};

}  // namespace nurbs_verify
