#pragma once
// Toolpaths as CAM systems and controllers write them: a curve JSON file, a G-code program
// with NURBS blocks (Fanuc G06.2, LinuxCNC G6.2 and G5.2/G5.3) or a DXF file with SPLINE
// entities. A program or drawing with several curves is a path of several segments, in
// file order. Every defect becomes one CurveFileError line naming the file and the line
// (G-code) or group position (DXF), the word or field, and the value.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "nurbs_io/curve_file.hpp"

namespace nurbs_io {

/// kRs274: G-code read by LinuxCNC's own interpreter (canonical_moves.hpp), for its dialect.
enum class ToolpathFormat { kJson, kGcode, kDxf, kRs274 };

/// A file's curves in order (one for a curve JSON file).
struct Toolpath {
  std::string path;
  ToolpathFormat format = ToolpathFormat::kJson;
  std::vector<LoadedCurve> segments;
};

/// Most curves one file may hold, and most control points over all of them (a program of
/// helices, each up to kMaxHelixPieces, would otherwise fill memory); beyond, it is refused.
inline constexpr std::size_t kMaxSegments = 100000;
inline constexpr std::size_t kMaxPathControlPoints = std::size_t{1} << 21;

/// "json", "gcode", "dxf", "rs274" (the --format values), or nothing.
std::optional<ToolpathFormat> parse_toolpath_format(const std::string& name);
/// The format a path's extension names: .json; .nc, .ngc, .tap, .gcode, .cnc; .dxf.
std::optional<ToolpathFormat> format_of_path(const std::string& path);

/// Parses a G-code program (path is used in messages and provenance only).
Toolpath parse_gcode(const std::string& text, const std::string& path);
/// Parses an ASCII DXF file's SPLINE entities.
Toolpath parse_dxf(const std::string& text, const std::string& path);

/// Reads a file of the given format, or of the format its extension names; a JSON curve
/// file gives one segment. Throws CurveFileError.
Toolpath load_toolpath(const std::string& path, std::optional<ToolpathFormat> format = std::nullopt);

/// The file name without folder and extension ("a/b/part.nc" -> "part"): curve names.
std::string path_stem(const std::string& path);

}  // namespace nurbs_io
