#pragma once
// A recorded stream matched to its program by geometry (issue #47). Each sample gets a foot on
// the path: a progress along the path's arc length that moves forward (a stream may slow and
// stop, not run back), the nearest point of the moves within a window of that progress which
// the stream's own step and distance allow (never one move alone: a blend, a merged run of
// short moves, lies nearest to the union), and its distance to it, enclosed by the reference.
// Passes (moves joined end to end) are entered near their start and left near their end;
// samples between passes are traverses, reported apart. What a stream does that no promise
// allows (leaves the path in the middle of a pass, runs back, jumps, stops short, skips a
// pass) is a fault naming the sample and the distance.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "nurbs_io/position_stream.hpp"
#include "nurbs_verify/stream_path.hpp"

namespace nurbs_verify {

/// The window's least reach along the path beyond the moves the stream's step and distance
/// reach, mm: a blend's smallest rounding and the positions' rounding.
inline constexpr double kMatchWindowSlackMm = 0.01;
/// Most moves one sample's window holds: the bound on a sample's work.
inline constexpr std::size_t kMaxWindowMoves = 4096;
/// A foot moving back less than this along the path is the positions' rounding, mm.
inline constexpr double kProgressBackToleranceMm = 1e-6;
/// A foot this near a pass's start or end (along the path) is there: a sample beside it (off by
/// more than the positions' rounding) is coming to the pass or leaving it, not on it, mm.
inline constexpr double kPassEndFootMm = 1e-9;
/// Near a pass's end, a sample moving away from the path while its foot advances by less than
/// this share of its step is leaving (a retract), not following: a blend's foot keeps pace
/// within cos(turn / 2) of it up to a 168 degree turn.
inline constexpr double kLeavingFootAdvance = 0.1;
/// A period's step over this many times F T is a jump (a feed override of 300 % at most).
inline constexpr double kStreamJumpFeedFactor = 3;
/// Arc of a pass's ends the stream may leave uncovered, in periods of its commanded feed,
/// beyond a blend's reach: the first and last samples lie within one period of the ends.
inline constexpr double kCoverageGapPeriods = 2;

enum class SampleState : std::uint8_t {
  kOnPath,         ///< within its move's on_path_mm of the path: measured
  kBetweenPasses,  ///< before the first pass, between passes, after the last: a traverse or rest
  kOffPath,        ///< in the middle of a pass, farther than on_path_mm: a fault
};

struct SampleMatch {
  std::uint32_t move = 0;  ///< the foot's move (off the path: the move its progress is on)
  SampleState state = SampleState::kBetweenPasses;
  bool by_fallback = false, by_wide = false;  ///< the foot's search (a NURBS's): as PathFoot's
  double fraction = 0, u = 0;                 ///< the foot on the move
  Enclosure distance;                         ///< to the path near its progress, mm
};

struct PassCoverage {
  std::optional<std::size_t> first_sample, last_sample;  ///< from 0; none: no sample ran it
  double start_gap_mm = 0, end_gap_mm = 0;               ///< arc of the pass before the first foot, after the last
};

struct StreamMatch {
  std::vector<SampleMatch> samples;
  std::vector<PassCoverage> passes;
  std::vector<std::string> faults;  ///< one line each, naming the sample and the distance
  std::size_t on_path = 0, between_passes = 0, off_path = 0;
  std::size_t feet = 0;  ///< foot searches on a move: the match's work (a few per sample)
};

struct MatchSettings {
  double period_s = 0;
  std::vector<double> feed_mm_s;          ///< per move: its commanded feed
  std::optional<double> coverage_gap_mm;  ///< --coverage-tol: else kCoverageGapPeriods x F T
};

StreamMatch match_stream(const StreamPath& path, const nurbs_io::PositionStream& stream, const MatchSettings& settings);

/// "move 12 (line 40)": a move's label in a fault.
std::string move_label(const StreamPath& path, std::size_t move);

}  // namespace nurbs_verify
