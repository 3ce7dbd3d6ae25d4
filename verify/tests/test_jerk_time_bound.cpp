// The jerk-limited lower bound on the machining time (verify/src/jerk_time_bound.cpp):
// its closed form on a line, its place between the jerk-free bound and the core's plans,
// its symmetry under time reversal, and its refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "nurbs/feed_profile.hpp"
#include "nurbs/feed_scan.hpp"
#include "nurbs_verify/jerk_time_bound.hpp"

namespace {

using nurbs_verify::jerk_limited_time_bound;
using nurbs_verify::JerkBoundInput;

JerkBoundInput constant(double length, double ds, double limit) {
  JerkBoundInput in;
  const auto n = static_cast<std::size_t>(std::llround(length / ds));
  for (std::size_t i = 0; i <= n; ++i) {
    in.s.push_back(length * static_cast<double>(i) / static_cast<double>(n));
    in.limit.push_back(limit);
  }
  return in;
}

std::vector<nurbs::FeedSample<double>> as_samples(const JerkBoundInput& in) {
  std::vector<nurbs::FeedSample<double>> out;
  for (std::size_t i = 0; i < in.s.size(); ++i) out.push_back({in.s[i], in.limit[i]});
  return out;
}

TEST(JerkTimeBound, RestToRestOnALineIsItsClosedForm) {
  // Only the start and the end constrain: from rest the feed is at most J t^2 / 2 until
  // a = A (t = A / J), then rises at A until V_max at r_V = V / A + A / (2 J), having
  // covered A^3 / (6 J^2) + (V^2 - A^4 / (4 J^2)) / (2 A); each end loses r_V - that / V.
  const double L = 100, V = 100, A = 2000, J = 50000;
  JerkBoundInput in = constant(L, 0.01, V);
  in.max_feed = V, in.accel = A, in.jerk = J;
  const double r_v = V / A + A / (2 * J);
  const double up = A * A * A / (6 * J * J) + (V * V - A * A * A * A / (4 * J * J)) / (2 * A);
  const double expected = L / V + 2 * (r_v - up / V);  // 1.0873 s
  const auto b = jerk_limited_time_bound(in);
  EXPECT_EQ(b.checkpoints, 2u);
  EXPECT_NEAR(b.time_s, expected, 2e-9 * expected);  // its margin is 1e-9
  // Between the jerk-free time (L / V + V / A) and the S-curve's (L / V + V / A + A / J).
  EXPECT_GT(b.time_s, L / V + V / A + 0.03);
  EXPECT_LT(b.time_s, L / V + V / A + A / J);
}

// A limit with narrow dips (the shape of the chord limit at a curvature peak), and
// lookahead's plan on it: the plan keeps every limit, so it cannot be faster than the
// bound; the bound adds the jerk limit, so it exceeds the jerk-free bound.
TEST(JerkTimeBound, LiesBetweenTheJerkFreeBoundAndThePlannedMotion) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> u01(0, 1);
  for (int trial = 0; trial < 8; ++trial) {
    const double V = 50 + 150 * u01(rng), A = 500 + 4500 * u01(rng), J = 1e4 * std::pow(100.0, u01(rng));
    const double L = 20 + 80 * u01(rng);
    JerkBoundInput in = constant(L, 0.01, V);
    in.max_feed = V, in.accel = A, in.jerk = J;
    in.accel_cells = 32;  // coarser than nurbs-verify's 128: a lower, still valid bound, 16x cheaper
    const int dips = 1 + trial % 4;
    for (int d = 0; d < dips; ++d) {
      const double at = L * (0.15 + 0.7 * u01(rng)), width = 0.2 + 1.5 * u01(rng), depth = V * (0.2 + 0.7 * u01(rng));
      for (std::size_t i = 0; i < in.s.size(); ++i) {
        const double x = (in.s[i] - at) / width;
        if (std::abs(x) < 1) in.limit[i] = std::min(in.limit[i], V - depth * 0.5 * (1 + std::cos(M_PI * x)));
      }
    }
    const auto samples = as_samples(in);
    const double jerk_free = nurbs::time_optimal_bound(samples, A, 0.0, 0.0);
    const auto plan = nurbs::plan_feed_profile(samples, nurbs::MotionLimits<double>{A, J, 0.0, 0.0});
    const auto b = jerk_limited_time_bound(in);
    SCOPED_TRACE("trial " + std::to_string(trial) + ": V " + std::to_string(V) + ", A " + std::to_string(A) + ", J " +
                 std::to_string(J) + ", L " + std::to_string(L));
    EXPECT_GT(b.time_s, jerk_free);
    EXPECT_LE(b.time_s, plan.duration);
    // And close to it: the plan is what the bound's relaxation allows within a few percent
    // (paper-table1 and butterfly: 0.4-3.1 %; these dips: up to 4.1 %).
    EXPECT_LT(plan.duration, 1.08 * b.time_s) << plan.duration / b.time_s;  // up to 1.041 here
  }
}

TEST(JerkTimeBound, IsTheSameRunBackwards) {
  JerkBoundInput in = constant(30, 0.005, 120);
  in.max_feed = 120, in.accel = 3000, in.jerk = 2e5, in.start_feed = 40, in.end_feed = 0;
  for (std::size_t i = 0; i < in.s.size(); ++i)
    in.limit[i] = std::min(120.0, 20 + 40 * std::abs(in.s[i] - 11) + 70 * std::abs(in.s[i] - 23));
  JerkBoundInput back = in;
  std::reverse(back.limit.begin(), back.limit.end());
  for (std::size_t i = 0; i < in.s.size(); ++i) back.s[i] = in.s.back() - in.s[in.s.size() - 1 - i];
  std::swap(back.start_feed, back.end_feed);
  const double forward = jerk_limited_time_bound(in).time_s, backward = jerk_limited_time_bound(back).time_s;
  EXPECT_NEAR(forward, backward, 1e-9 * forward);
  // A faster start can only help.
  in.start_feed = 0;
  EXPECT_GT(jerk_limited_time_bound(in).time_s, forward);
}

TEST(JerkTimeBound, RefusesBadInput) {
  JerkBoundInput in = constant(10, 0.1, 100);
  in.max_feed = 100, in.accel = 2000, in.jerk = 0;
  EXPECT_THROW(jerk_limited_time_bound(in), std::invalid_argument);
  in.jerk = 5e4;
  in.s[3] = in.s[2];
  EXPECT_THROW(jerk_limited_time_bound(in), std::invalid_argument);
  in.s[3] = 0.3, in.limit[5] = std::nan("");
  EXPECT_THROW(jerk_limited_time_bound(in), std::invalid_argument);
}

}  // namespace
