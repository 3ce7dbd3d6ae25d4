// The reference's foot point (closest point) against closed-form truth and brute force.
#include "nurbs_verify/foot_point.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "nurbs_verify/measurement.hpp"
#include "test_support.hpp"

namespace {

using nurbs_verify::Real;

TEST(FootPoint, APointDisplacedRadiallyFromACircleIsThatFarFromIt) {
  const auto loaded = test_support::bundled("circle-r10");
  const auto ref = nurbs_verify::make_reference(loaded.data);
  const nurbs_verify::FootPointFinder finder(ref);
  const auto centre = ref.point((ref.u_begin() + ref.u_end()) / 2);  // the circle's far side
  const auto start = ref.point(ref.u_begin());
  const double cx = (centre.x.convert_to<double>() + start.x.convert_to<double>()) / 2;
  const double cy = (centre.y.convert_to<double>() + start.y.convert_to<double>()) / 2;
  for (double d : {1e-6, 1e-3, 0.5, -0.25}) {
    for (int k = 0; k < 12; ++k) {
      const double angle = 0.3 + k * 0.5;
      const std::array<double, 3> q{cx + (10 + d) * std::cos(angle), cy + (10 + d) * std::sin(angle), 0};
      const auto foot = finder.closest(q);
      // |q - centre| - 10; the file's circle is a circle to the rounding of its double weights.
      const Real r = sqrt((Real(q[0]) - cx) * (Real(q[0]) - cx) + (Real(q[1]) - cy) * (Real(q[1]) - cy));
      EXPECT_LT(abs(foot.distance - abs(r - 10)), Real("1e-12")) << d << " " << angle;
    }
  }
}

TEST(FootPoint, TheMinimumIsGlobalNotTheNearestLocalOne) {
  // The paper's curve crosses itself and comes back near its own branches: every foot point
  // is at least as close as the closest of 20,000 samples of the whole curve.
  const auto loaded = test_support::bundled("paper-table1");
  const auto ref = nurbs_verify::make_reference(loaded.data);
  const nurbs_verify::FootPointFinder finder(ref);
  for (const auto& q : std::vector<std::array<double, 3>>{{10, 10, 0}, {15, 12, 0}, {5, 15, 0}, {10, 21, 0}}) {
    const auto foot = finder.closest(q);
    Real brute(1e300);
    for (int i = 0; i <= 20000; ++i) {
      const auto c = ref.point(ref.u_begin() + (ref.u_end() - ref.u_begin()) * i / 20000);
      brute = std::min<Real>(brute, sqrt((c.x - q[0]) * (c.x - q[0]) + (c.y - q[1]) * (c.y - q[1])));
    }
    EXPECT_LE(foot.distance, brute + Real("1e-30")) << q[0] << "," << q[1];
    EXPECT_GT(foot.distance, brute - Real("1e-3")) << "within the samples' spacing";
    const auto at = ref.point(foot.u);
    EXPECT_LT(abs(sqrt((at.x - q[0]) * (at.x - q[0]) + (at.y - q[1]) * (at.y - q[1])) - foot.distance), Real("1e-40"));
  }
}

}  // namespace
