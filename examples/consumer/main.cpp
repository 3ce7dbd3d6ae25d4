// The README's ten lines of core in a project of its own, built against the installed package:
// the paper's Table 1 curve run by chord-limited at 100 mm/s, T = 1 ms, e_max = 1 um.
#include <cstdio>
#include <vector>

#include "nurbs/nurbs.hpp"  // header-only, no I/O, templated on the scalar

int main() {
  const std::vector<double> knots{0, 0, 0, 0, 0.25, 0.5, 0.75, 1, 1, 1, 1};
  const std::vector<nurbs::Vec3<double>> control_points_mm{{10, 0, 0}, {20, 22, 0}, {12, 8, 0}, {10, 20, 0},
                                                           {8, 8, 0},  {0, 22, 0},  {10, 0, 0}};
  const std::vector<double> weights(7, 1.0);
  nurbs::NurbsCurve<double> curve(3, knots, control_points_mm, weights);  // validates, throws CurveError
  nurbs::InterpolationSettings<double> s{/*feed mm/s*/ 100.0, /*period s*/ 1e-3, /*e_max mm*/ 1e-3};
  auto interp = nurbs::make_interpolator(nurbs::Variant::kChordLimited, curve, s);
  std::size_t periods = 0;
  nurbs::Vec3<double> last{};
  while (!interp->finished()) {
    const nurbs::Period<double> p = interp->step();  // never throws, never allocates
    last = p.position;                               // C(u_{k+1}), mm: what goes to the drives
    ++periods;
  }
  std::printf("consumer: %zu periods, end at (%.12g, %.12g, %.12g) mm\n", periods, last.x, last.y, last.z);
  return periods == 533 ? 0 : 1;  // the paper curve's chord-limited run (docs/paper.md)
}
