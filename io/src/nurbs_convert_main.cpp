// nurbs-convert: a toolpath (G-code NURBS blocks, DXF splines, curve JSON) to curve JSON
// files, one per curve, each keeping its source file and line as provenance.
// Exit codes: 0 written, 2 bad input (one line on stderr).

#include <cstdio>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "nurbs_io/output_file.hpp"
#include "nurbs_io/toolpath.hpp"

namespace {

// OUT.json for one curve; OUT-1.json, OUT-2.json, ... for several.
std::string output_path(const std::string& out, std::size_t index, std::size_t count) {
  if (count == 1) return out;
  const auto dot = out.find_last_of('.');
  const auto slash = out.find_last_of('/');
  const bool has_ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  const std::string base = has_ext ? out.substr(0, dot) : out;
  const std::string ext = has_ext ? out.substr(dot) : ".json";
  return base + "-" + std::to_string(index + 1) + ext;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Convert a toolpath (Fanuc G06.2, LinuxCNC G6.2 / G5.2 G-code; DXF SPLINE; curve JSON) to curve JSON files"};
  std::string in, out, format_name;
  bool quiet = false;
  app.add_option("input", in, "G-code (.nc .ngc .tap .gcode .cnc), DXF (.dxf) or curve JSON (.json)")->required();
  app.add_option("--out", out, "Output JSON file; with several curves, OUT-1.json, OUT-2.json, ...")->required();
  app.add_option("--format", format_name, "Input format instead of the extension's: json, gcode, dxf");
  app.add_flag("--quiet", quiet, "Do not list the files written");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "nurbs-convert: " << e.what() << " (see --help)\n";
    return 2;
  }
  try {
    std::optional<nurbs_io::ToolpathFormat> format;
    if (!format_name.empty()) {
      format = nurbs_io::parse_toolpath_format(format_name);
      if (!format) throw nurbs_io::CurveFileError("--format: unknown format '" + format_name + "' (json, gcode, dxf)");
    }
    const nurbs_io::Toolpath path = nurbs_io::load_toolpath(in, format);
    std::vector<std::pair<std::string, std::string>> outputs;
    for (std::size_t i = 0; i < path.segments.size(); ++i)
      outputs.emplace_back("--out", output_path(out, i, path.segments.size()));
    nurbs_io::refuse_collisions(outputs, {in});  // before anything is written
    for (std::size_t i = 0; i < path.segments.size(); ++i) {
      const std::string& file = outputs[i].second;
      nurbs_io::write_file(file, nurbs_io::curve_to_json(path.segments[i].data), "--out");
      if (!quiet)
        std::printf("%s: %s, degree %d, %zu control points (%s)\n", file.c_str(), path.segments[i].data.name.c_str(),
                    path.segments[i].data.degree, path.segments[i].data.control_points.size(),
                    path.segments[i].data.source.c_str());
    }
  } catch (const nurbs_io::CurveFileError& e) {
    std::cerr << "nurbs-convert: " << e.what() << "\n";
    return 2;
  } catch (const nurbs_io::OutputError& e) {
    std::cerr << "nurbs-convert: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
