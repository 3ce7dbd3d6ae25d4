#pragma once
// LinuxCNC's dialect (O-word subroutines and loops, parameters, expressions, canned cycles,
// cutter compensation) read by LinuxCNC's own interpreter: `rs274`, the standalone
// interpreter linuxcnc-uspace installs, prints the canonical moves it would command
// (STRAIGHT_TRAVERSE, STRAIGHT_FEED, ARC_FEED, SET_FEED_RATE, SET_MOTION_CONTROL_MODE ...);
// they become the path as the suite's own reader builds it. rs274 prints coordinates to 4
// decimals of the program's unit: the path is known to 0.00005 mm (0.00005 inch) a coordinate.

#include <cstddef>
#include <string>

#include "nurbs_io/toolpath.hpp"

namespace nurbs_io {

/// Longest rs274 may interpret one program, s, and the most it may print, bytes (a loop that
/// never ends prints about 80,000 lines a second): beyond either it is stopped and refused.
inline constexpr double kRs274TimeLimitS = 60;
inline constexpr std::size_t kRs274MaxOutputBytes = 256u << 20;

/// The path of rs274's canonical-move listing (`rs274 -g PROGRAM OUT`'s OUT), its moves named
/// by their program line: the listing's N words (interpret_with_rs274 numbers every line).
/// `path` names the program in messages. Throws CurveFileError naming the listing line.
Toolpath parse_canonical_moves(const std::string& listing, const std::string& path);

/// Runs rs274 (from PATH) on a numbered copy of the program, in the program's folder (its
/// subroutine files are found there), within kRs274TimeLimitS and kRs274MaxOutputBytes, and
/// parses its moves. Throws CurveFileError: no rs274, the interpreter's own error with the
/// program line, a run over its limits.
Toolpath interpret_with_rs274(const std::string& path);

}  // namespace nurbs_io
