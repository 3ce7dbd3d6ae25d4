#pragma once
// Shared helpers of the verify tests: bundled curves by name, and a reference built from
// a core curve's raw numbers (its data only, never its evaluation).

#include <array>
#include <string>
#include <vector>

#include "nurbs/nurbs_curve.hpp"
#include "nurbs_io/curve_file.hpp"
#include "nurbs_verify/measurement.hpp"
#include "nurbs_verify/reference_curve.hpp"

namespace test_support {

inline std::string data_path(const std::string& relative) { return std::string(NURBS_DATA_DIR) + "/" + relative; }

inline nurbs_io::LoadedCurve bundled(const std::string& name) {
  return nurbs_io::load_curve(data_path("curves/" + name + ".json"));
}

inline nurbs_verify::ReferenceCurve reference_of(const nurbs::NurbsCurve<double>& c) {
  std::vector<std::array<double, 3>> pts;
  for (const auto& p : c.control_points()) pts.push_back({p.x, p.y, p.z});
  return nurbs_verify::ReferenceCurve(c.degree(), c.knots(), pts, c.weights());
}

/// A loaded-curve wrapper around a fixture, so verify_run can take it.
inline nurbs_io::LoadedCurve loaded_of(const std::string& name, const nurbs::NurbsCurve<double>& c) {
  nurbs_io::CurveData d;
  d.name = name;
  d.units = "mm";
  d.degree = c.degree();
  d.knots = c.knots();
  d.control_points = c.control_points();
  d.weights = c.weights();
  return nurbs_io::LoadedCurve{name, d, c, 0, 0, std::nullopt};
}

}  // namespace test_support
