#include "nurbs_io/curve_file.hpp"

#include "nurbs_io/bounded_json.hpp"
#include "nurbs_io/read_file.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "nurbs/curve_error.hpp"

namespace nurbs_io {
namespace {

using nlohmann::json;

/// A value as an error message shows it: scalars and flat short containers as written (cut
/// to 40 characters, bytes that are not UTF-8 replaced), others by their size, never dumped whole.
std::string shorten(const json& v) {
  if (v.is_structured()) {
    const bool flat =
        v.size() <= 8 && std::none_of(v.begin(), v.end(), [](const json& e) { return e.is_structured(); });
    if (!flat) return (v.is_array() ? "an array of " : "an object of ") + std::to_string(v.size()) + " entries";
  }
  std::string s = v.dump(-1, ' ', false, json::error_handler_t::replace);
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw CurveFileError(path + ": " + what); }

const json& require(const json& root, const char* field, const std::string& path) {
  auto it = root.find(field);
  if (it == root.end()) fail(path, std::string("field '") + field + "': missing");
  return *it;
}

double number_at(const json& v, const std::string& path, const std::string& where) {
  if (!v.is_number()) fail(path, where + ": value " + shorten(v) + " is not a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(path, where + ": value " + shorten(v) + " is not finite");
  return d;
}

const json& array_field(const json& root, const char* field, const std::string& path) {
  const json& a = require(root, field, path);
  if (!a.is_array()) fail(path, std::string("field '") + field + "': value " + shorten(a) + " is not an array");
  if (a.size() > kMaxControlPoints + 64)
    fail(path, std::string("field '") + field + "': " + std::to_string(a.size()) + " entries exceed the limit of " +
                   std::to_string(kMaxControlPoints));
  return a;
}

std::string index_of(const char* field, std::size_t i) {
  return std::string("field '") + field + "', index " + std::to_string(i);
}

/// A curve file's fields (data/README.md): any other is a misspelling, not a field to skip (a
/// "weigths" would run the unweighted curve: CurveFile.AnUnknownFieldIsRefusedWithTheNearestKnownOne).
constexpr const char* kCurveFields[] = {"name", "units", "source", "degree", "knots", "control_points", "weights"};

/// Levenshtein's edit distance, for the nearest known field (keys are short: O(|a| |b|)).
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

void refuse_unknown_fields(const json& root, const std::string& path) {
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string& key = it.key();
    if (std::find_if(std::begin(kCurveFields), std::end(kCurveFields), [&](const char* f) { return key == f; }) !=
        std::end(kCurveFields))
      continue;
    const std::string shown = key.size() > 40 ? key.substr(0, 37) + "..." : key;
    const char* nearest =
        *std::min_element(std::begin(kCurveFields), std::end(kCurveFields), [&](const char* x, const char* y) {
          return edit_distance(key.substr(0, 64), x) < edit_distance(key.substr(0, 64), y);
        });
    fail(path, "field " + json(shown).dump(-1, ' ', false, json::error_handler_t::replace) +
                   ": not a curve file's field (the nearest is '" + nearest + "'; data/README.md lists them)");
  }
}

}  // namespace

LoadedCurve parse_curve(const std::string& text, const std::string& path) {
  const json root = parse_bounded_json(text, path);
  if (!root.is_object()) fail(path, "top level: value " + shorten(root) + " is not an object");
  refuse_unknown_fields(root, path);

  CurveData d;
  const json& name = require(root, "name", path);
  if (!name.is_string()) fail(path, "field 'name': value " + shorten(name) + " is not a string");
  d.name = name.get<std::string>();

  const json& units = require(root, "units", path);
  if (!units.is_string() || units.get<std::string>() != "mm")
    fail(path, "field 'units': value " + shorten(units) + " is not \"mm\" (the only unit supported)");
  d.units = "mm";

  if (auto it = root.find("source"); it != root.end()) {
    if (!it->is_string()) fail(path, "field 'source': value " + shorten(*it) + " is not a string");
    d.source = it->get<std::string>();
  }

  const json& degree = require(root, "degree", path);
  if (!degree.is_number_integer()) fail(path, "field 'degree': value " + shorten(degree) + " is not an integer");
  const auto deg = degree.get<long long>();
  if (deg < 1 || deg > nurbs::kMaxDegree)
    fail(path, "field 'degree': value " + std::to_string(deg) + ": degree must be between 1 and " +
                   std::to_string(nurbs::kMaxDegree));
  d.degree = static_cast<int>(deg);

  const json& knots = array_field(root, "knots", path);
  d.knots.reserve(knots.size());
  for (std::size_t i = 0; i < knots.size(); ++i) d.knots.push_back(number_at(knots[i], path, index_of("knots", i)));

  const json& points = array_field(root, "control_points", path);
  if (points.size() > kMaxControlPoints)
    fail(path, "field 'control_points': " + std::to_string(points.size()) + " points exceed the limit of " +
                   std::to_string(kMaxControlPoints));
  d.control_points.reserve(points.size());
  std::size_t dims = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const json& p = points[i];
    if (!p.is_array() || (p.size() != 2 && p.size() != 3))
      fail(path, index_of("control_points", i) + ": value " + shorten(p) + " is not [x, y] or [x, y, z]");
    if (dims == 0) dims = p.size();
    if (p.size() != dims)
      fail(path, index_of("control_points", i) + ": value " + shorten(p) + " has " + std::to_string(p.size()) +
                     " coordinates, point 0 has " + std::to_string(dims));
    const std::string where = index_of("control_points", i);
    d.control_points.emplace_back(number_at(p[0], path, where), number_at(p[1], path, where),
                                  dims == 3 ? number_at(p[2], path, where) : 0.0);
  }
  d.planar = dims == 2;

  if (auto it = root.find("weights"); it != root.end()) {
    const json& w = array_field(root, "weights", path);
    for (std::size_t i = 0; i < w.size(); ++i) d.weights.push_back(number_at(w[i], path, index_of("weights", i)));
  } else {
    d.weights.assign(d.control_points.size(), 1.0);
  }

  try {
    nurbs::NurbsCurve<double> curve(d.degree, d.knots, d.control_points, d.weights);
    return LoadedCurve{path, std::move(d), std::move(curve), 0, 0, std::nullopt};
  } catch (const nurbs::CurveError& e) {
    fail(path, e.what());
  }
}

LoadedCurve load_curve(const std::string& path) {
  return parse_curve(read_file_limited(path, kMaxCurveFileBytes, "the curve file"), path);
}

double control_polygon_length(const std::vector<nurbs::Vec3<double>>& points) {
  double length = 0;
  for (std::size_t i = 1; i < points.size(); ++i) length += nurbs::norm(points[i] - points[i - 1]);
  return length;
}

std::string curve_to_json(const CurveData& d) {
  std::ostringstream os;
  os.precision(17);
  os << "{\n \"name\": " << json(d.name).dump(-1, ' ', false, json::error_handler_t::replace)
     << ",\n \"units\": \"mm\",\n \"degree\": " << d.degree << ",\n \"knots\": [";
  for (std::size_t i = 0; i < d.knots.size(); ++i) os << (i ? ", " : "") << d.knots[i];
  os << "],\n \"control_points\": [\n";
  for (std::size_t i = 0; i < d.control_points.size(); ++i) {
    const auto& p = d.control_points[i];
    os << "  [" << p.x << ", " << p.y;
    if (!d.planar) os << ", " << p.z;
    os << "]" << (i + 1 < d.control_points.size() ? ",\n" : "\n");
  }
  os << " ],\n \"weights\": [";
  for (std::size_t i = 0; i < d.weights.size(); ++i) os << (i ? ", " : "") << d.weights[i];
  os << "],\n \"source\": " << json(d.source).dump(-1, ' ', false, json::error_handler_t::replace) << "\n}\n";
  return os.str();
}

}  // namespace nurbs_io
