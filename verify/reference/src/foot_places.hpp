#pragma once
// The certified foot searches' last step, shared by a NURBS's (certified_foot.cpp) and a
// helix's (certified_helix.cpp): from the boxes the branch and bound settled, the places a
// closest point may be. Included after wide_interval.hpp where the wide bounds are rounded.

#include <algorithm>
#include <cstddef>
#include <vector>

#include "nurbs_verify/certified_foot.hpp"
#include "nurbs_verify/interval.hpp"

namespace nurbs_verify {

/// The places of the settled boxes: runs of them that touch (in their parameter), each at its
/// best probe, those that may hold a point within the tie of the best; the closest first, its
/// lower end the smallest of all (no place is closer than it), the others in order. A box has
/// lo, hi, probe (doubles) and lower, probe_hi (bounds of type B, mm).
template <class Box, class B>
std::vector<CertifiedFoot> places_of(std::vector<Box> settled, const B& best, double tie_mm, std::size_t boxes) {
  std::sort(settled.begin(), settled.end(), [](const Box& a, const Box& b) { return a.lo < b.lo; });
  std::vector<CertifiedFoot> places;
  for (std::size_t i = 0; i < settled.size();) {
    B lower = settled[i].lower, upper = settled[i].probe_hi;
    double u = settled[i].probe, reach = settled[i].hi;
    std::size_t j = i + 1;
    for (; j < settled.size() && settled[j].lo <= reach; ++j) {
      reach = std::max(reach, settled[j].hi);
      lower = std::min(lower, settled[j].lower);
      if (settled[j].probe_hi < upper) u = settled[j].probe, upper = settled[j].probe_hi;
    }
    if (lower <= best + tie_mm)  // it may hold a point within the tie
      places.push_back(CertifiedFoot{u, {round_down(lower), round_up(upper)}, boxes});
    i = j;
  }
  if (places.empty()) return {};
  auto closest = std::min_element(places.begin(), places.end(), [](const CertifiedFoot& a, const CertifiedFoot& b) {
    return a.distance.hi < b.distance.hi;
  });
  double lowest = closest->distance.lo;
  for (const auto& f : places) lowest = std::min(lowest, f.distance.lo);
  closest->distance.lo = lowest;
  std::rotate(places.begin(), closest, closest + 1);
  return places;
}

}  // namespace nurbs_verify
