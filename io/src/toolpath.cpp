#include "nurbs_io/toolpath.hpp"

#include "nurbs_io/canonical_moves.hpp"
#include "nurbs_io/read_file.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>

namespace nurbs_io {

std::optional<ToolpathFormat> parse_toolpath_format(const std::string& name) {
  if (name == "json") return ToolpathFormat::kJson;
  if (name == "gcode") return ToolpathFormat::kGcode;
  if (name == "dxf") return ToolpathFormat::kDxf;
  if (name == "rs274") return ToolpathFormat::kRs274;
  return std::nullopt;
}

std::optional<ToolpathFormat> format_of_path(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of("/\\");
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return std::nullopt;
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == "json") return ToolpathFormat::kJson;
  if (ext == "nc" || ext == "ngc" || ext == "tap" || ext == "gcode" || ext == "cnc") return ToolpathFormat::kGcode;
  if (ext == "dxf") return ToolpathFormat::kDxf;
  return std::nullopt;
}

std::string path_stem(const std::string& path) {
  std::string s = path;
  const auto slash = s.find_last_of("/\\");
  if (slash != std::string::npos) s = s.substr(slash + 1);
  const auto dot = s.find_last_of('.');
  if (dot != std::string::npos && dot > 0) s = s.substr(0, dot);
  return s;
}

Toolpath load_toolpath(const std::string& path, std::optional<ToolpathFormat> format) {
  if (!format) format = format_of_path(path);
  if (!format)
    throw CurveFileError(path +
                         ": unknown file type (extension .json, .nc/.ngc/.tap/.gcode/.cnc or .dxf; or --format)");
  if (*format == ToolpathFormat::kRs274) return interpret_with_rs274(path);
  const std::string text = read_file_limited(path, kMaxCurveFileBytes, "the curve file");
  switch (*format) {
    case ToolpathFormat::kJson: {
      Toolpath t;
      t.path = path;
      t.format = ToolpathFormat::kJson;
      t.segments.push_back(parse_curve(text, path));
      return t;
    }
    case ToolpathFormat::kGcode: return parse_gcode(text, path);
    case ToolpathFormat::kDxf: return parse_dxf(text, path);
    case ToolpathFormat::kRs274: break;
  }
  throw CurveFileError(path + ": unknown file type");
}

}  // namespace nurbs_io
