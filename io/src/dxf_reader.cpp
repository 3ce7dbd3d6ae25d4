// ASCII DXF: the SPLINE entities of the ENTITIES section (block definitions are not expanded; AutoCAD DXF reference,
// SPLINE): 70 flags (1 closed, 2 periodic, 4 rational, 8 planar), 71 degree, 72 knot count, 73 control-point count, 74
// fit-point count, 40 knot values, 41 weights (only when not all 1), 10/20/30 control points, 11/21/31 fit points. A
// file is a list of (group code, value) line pairs; positions in messages are the value's line.

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "nurbs/curve_error.hpp"
#include "nurbs/limits.hpp"
#include "nurbs_io/toolpath.hpp"

namespace nurbs_io {
namespace {

struct Pair {
  int code;
  std::string value;
  std::size_t line;  // of the value
};

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

class DxfReader {
 public:
  DxfReader(const std::string& text, const std::string& path) : text_(text), path_(path) {}

  Toolpath read() {
    if (text_.rfind("AutoCAD Binary DXF", 0) == 0) fail(1, "binary DXF is not supported (save as ASCII DXF)");
    Toolpath out;
    out.path = path_;
    out.format = ToolpathFormat::kDxf;
    double scale = 1.0;
    Pair p;
    while (next(p)) {
      if (p.code == 9 && p.value == "$INSUNITS") {
        Pair u;
        if (!next(u)) break;
        const int units = integer(u, "$INSUNITS");
        if (units == 1)
          scale = 25.4;  // inches
        else if (units != 0 && units != 4)
          fail(u.line, "$INSUNITS " + std::to_string(units) + ": only millimetres (4), inches (1) or unitless (0)");
      }
      if (p.code == 0 && p.value == "SECTION") {
        Pair name;
        if (next(name) && name.code == 2) section_ = name.value;
        sectioned_ = true;
      }
      if (p.code == 0 && p.value == "ENDSEC") section_.clear();
      if (p.code == 0 && p.value == "SPLINE") {
        // Only what is drawn: a SPLINE of the BLOCKS section is a block definition, drawn
        // where an INSERT places it (with its own transform, not expanded here).
        if (!sectioned_ || section_ == "ENTITIES")
          spline(p.line, scale, out);
        else
          ++splines_elsewhere_;
      }
    }
    if (out.segments.empty())
      fail(line_no_, splines_elsewhere_
                         ? "no SPLINE entity in the ENTITIES section (" + std::to_string(splines_elsewhere_) +
                               " in block definitions, which are not expanded)"
                         : std::string("no SPLINE entity in the file"));
    const std::string base = stem();
    for (std::size_t k = 0; k < out.segments.size(); ++k)
      out.segments[k].data.name = out.segments.size() > 1 ? base + "-" + std::to_string(k + 1) : base;
    return out;
  }

  [[noreturn]] void fail(std::size_t line, const std::string& what) const {
    throw CurveFileError(path_ + ":" + std::to_string(line) + ": " + what);
  }

  std::string stem() const {
    const std::string s = path_stem(path_);
    return s.empty() ? "dxf" : s;
  }

  // The next (code, value) pair, read in place (a hostile file of 64 MiB of newlines
  // must not become millions of stored strings); false at the end of the text.
  bool next(Pair& out) {
    if (peeked_) {
      out = peek_;
      peeked_ = false;
      return true;
    }
    std::string code_line;
    if (!line(code_line)) return false;
    const std::size_t code_at = line_no_;
    const std::string code = trim(code_line);
    std::string value;
    if (!line(value)) {
      if (code.empty()) return false;
      fail(code_at, "truncated: group code '" + code.substr(0, 20) + "' without a value");
    }
    char* end = nullptr;
    const long c = std::strtol(code.c_str(), &end, 10);
    if (code.empty() || end != code.c_str() + code.size() || c < 0 || c > 1071)
      fail(code_at, "group code '" + code.substr(0, 20) + "' is not a DXF group code");
    out = {static_cast<int>(c), trim(value), line_no_};
    return true;
  }
  void unread(const Pair& p) {
    peek_ = p;
    peeked_ = true;
  }
  bool line(std::string& out) {
    if (pos_ >= text_.size()) return false;
    std::size_t end = text_.find('\n', pos_);
    if (end == std::string::npos) end = text_.size();
    if (end - pos_ > 4096) fail(line_no_ + 1, "line longer than 4096 characters");
    out.assign(text_, pos_, end - pos_);
    pos_ = end + 1;
    ++line_no_;
    return true;
  }

  double number(const Pair& p, const char* what) const {
    char* end = nullptr;
    const double v = std::strtod(p.value.c_str(), &end);
    if (p.value.empty() || end != p.value.c_str() + p.value.size() || !std::isfinite(v))
      fail(p.line, std::string(what) + " (group " + std::to_string(p.code) + "): '" + p.value.substr(0, 40) +
                       "' is not a number");
    return v;
  }
  int integer(const Pair& p, const char* what) const {
    const double v = number(p, what);
    if (v != std::floor(v) || std::abs(v) > 1e9)
      fail(p.line, std::string(what) + " (group " + std::to_string(p.code) + "): '" + p.value + "' is not an integer");
    return static_cast<int>(v);
  }

  // Reads one SPLINE up to the next entity (group 0, left for the caller).
  void spline(std::size_t first_line, double scale, Toolpath& out) {
    int flags = 0, degree = -1, knot_count = -1, point_count = -1, fit_count = 0;
    std::vector<double> knots, weights;
    std::vector<nurbs::Vec3<double>> points;
    std::vector<bool> has_y, has_z;
    Pair p;
    while (next(p)) {
      if (p.code == 0) {
        unread(p);
        break;
      }
      switch (p.code) {
        case 70: flags = integer(p, "flags"); break;
        case 71: degree = integer(p, "degree"); break;
        case 72: knot_count = integer(p, "knot count"); break;
        case 73: point_count = integer(p, "control-point count"); break;
        case 74: fit_count = integer(p, "fit-point count"); break;
        case 40:
          if (knots.size() >= kMaxControlPoints + 64) fail(p.line, "more knots than the limit");
          knots.push_back(number(p, "knot"));
          if (knots.size() > 1 && knots.back() < knots[knots.size() - 2])
            fail(p.line, "knot " + std::to_string(knots.size() - 1) + " (group 40): " + p.value + " decreases");
          break;
        case 41:
          if (weights.size() >= kMaxControlPoints) fail(p.line, "more weights than the limit");
          weights.push_back(number(p, "weight"));
          if (!(weights.back() > 0))
            fail(p.line, "weight " + std::to_string(weights.size() - 1) + " (group 41): " + p.value + " is not > 0");
          break;
        case 10:
          if (points.size() >= kMaxControlPoints) fail(p.line, "more control points than the limit");
          points.emplace_back(number(p, "control point x") * scale, 0.0, 0.0);
          has_y.push_back(false);
          has_z.push_back(false);
          break;
        case 20:
          if (points.empty() || has_y.back()) fail(p.line, "control point y (group 20) without its x (group 10)");
          points.back().y = number(p, "control point y") * scale;
          has_y.back() = true;
          break;
        case 30:
          if (points.empty() || has_z.back()) fail(p.line, "control point z (group 30) without its x (group 10)");
          points.back().z = number(p, "control point z") * scale;
          has_z.back() = true;
          break;
        default: break;  // handles, layers, normals, tangents, fit points: not the curve
      }
    }
    auto at = [&](const char* what) { fail(first_line, std::string("SPLINE: ") + what); };
    if (points.empty() && fit_count > 0)
      at("defined by fit points only (groups 11/21/31): export the spline with control points");
    if (degree < 1 || degree > nurbs::kMaxDegree)
      fail(first_line, "SPLINE: degree (group 71) " + std::to_string(degree) + " not between 1 and " +
                           std::to_string(nurbs::kMaxDegree));
    if (point_count >= 0 && static_cast<std::size_t>(point_count) != points.size())
      fail(first_line, "SPLINE: control-point count (group 73) " + std::to_string(point_count) + ", but " +
                           std::to_string(points.size()) + " points given");
    if (knot_count >= 0 && static_cast<std::size_t>(knot_count) != knots.size())
      fail(first_line, "SPLINE: knot count (group 72) " + std::to_string(knot_count) + ", but " +
                           std::to_string(knots.size()) + " knots given");
    for (std::size_t k = 0; k < points.size(); ++k)
      if (!has_y[k]) fail(first_line, "SPLINE: control point " + std::to_string(k) + " has no y (group 20)");
    if (weights.empty()) weights.assign(points.size(), 1.0);
    if (weights.size() != points.size())
      fail(first_line, "SPLINE: " + std::to_string(weights.size()) + " weights (group 41) for " +
                           std::to_string(points.size()) + " control points");
    if ((flags & 2) != 0 && knots.size() == points.size() + static_cast<std::size_t>(degree) + 1 && !knots.empty() &&
        (knots[static_cast<std::size_t>(degree)] != knots[0]))
      at("periodic (flag 2) with an unclamped knot vector is not supported");
    if (out.segments.size() >= kMaxSegments) at("more curves than the limit");
    CurveData d;
    d.units = "mm";
    d.degree = degree;
    d.knots = std::move(knots);
    d.control_points = std::move(points);
    d.weights = std::move(weights);
    d.planar = true;
    for (const auto& q : d.control_points) d.planar = d.planar && q.z == 0.0;
    d.source = path_ + ":" + std::to_string(first_line) + " (DXF SPLINE, flags " + std::to_string(flags) + ")";
    try {
      nurbs::NurbsCurve<double> curve(d.degree, d.knots, d.control_points, d.weights);
      out.segments.push_back(LoadedCurve{path_, std::move(d), std::move(curve), 0, 0, std::nullopt});
    } catch (const nurbs::CurveError& e) {
      fail(first_line, std::string("SPLINE: ") + e.what());
    }
  }

  const std::string& text_;
  const std::string& path_;
  std::size_t pos_ = 0, line_no_ = 0;
  Pair peek_{};
  bool peeked_ = false;
  std::string section_;                ///< the SECTION being read ("ENTITIES", "BLOCKS", ...)
  bool sectioned_ = false;             ///< the file has sections (a bare entity list has none)
  std::size_t splines_elsewhere_ = 0;  ///< SPLINEs outside ENTITIES (block definitions), not read
};

}  // namespace

Toolpath parse_dxf(const std::string& text, const std::string& path) { return DxfReader(text, path).read(); }

}  // namespace nurbs_io
