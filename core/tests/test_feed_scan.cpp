// The acceleration scans and the time-optimal bound (feed_scan.hpp) against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "feed_samples.hpp"
#include "fixture_curves.hpp"
#include "nurbs/feed_scan.hpp"

namespace {

using fixtures::constant_limit;
using fixtures::Samples;

TEST(FeedScan, ShortMoveIsATriangleExactly) {
  // 2 mm at A = 2000 mm/s^2 from and to rest: the feed never reaches 100 mm/s
  // (V^2 / A = 5 mm > 2 mm); the fastest motion accelerates to sqrt(A L) and brakes:
  // T = 2 sqrt(L / A). Two samples are exact here (only the end feeds constrain it).
  const Samples s = {{0.0, 100.0}, {2.0, 100.0}};
  EXPECT_NEAR(nurbs::time_optimal_bound(s, 2000.0, 0.0, 0.0), 2 * std::sqrt(2.0 / 2000.0), 1e-15);
}

TEST(FeedScan, LongMoveApproachesTheTrapezoidFromBelow) {
  // 100 mm at V = 100 mm/s, A = 2000 mm/s^2, from and to rest: T = L / V + V / A = 1.05 s.
  // Sampled every 1 um the bound lies within 1e-3 below it; every 10 um, further below,
  // never above (the coarse samples are a subset of the fine ones).
  const double exact = 100.0 / 100.0 + 100.0 / 2000.0;
  const double fine = nurbs::time_optimal_bound(constant_limit(100, 0.001, 100), 2000.0, 0.0, 0.0);
  const double coarse = nurbs::time_optimal_bound(constant_limit(100, 0.01, 100), 2000.0, 0.0, 0.0);
  EXPECT_LE(fine, exact);
  EXPECT_GT(fine, exact * (1 - 1e-3));
  EXPECT_LE(coarse, fine);
}

TEST(FeedScan, BackwardScanStartsTheSlowDownEarlyEnough) {
  // A 10 mm/s limit at s = 50 mm inside 100 mm/s: 0.5 mm before it the feed can be no more
  // than sqrt(10^2 + 2 A 0.5); 0.5 mm after it, no more than the same by the forward scan.
  Samples s = constant_limit(100, 0.5, 100);
  s[100].limit = 10;  // s = 50 mm
  const auto v = nurbs::scan_feed(s, 2000.0, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(v[100], 10.0);
  EXPECT_DOUBLE_EQ(v[99], std::sqrt(100.0 + 2000.0));
  EXPECT_DOUBLE_EQ(v[101], std::sqrt(100.0 + 2000.0));
  EXPECT_DOUBLE_EQ(v[0], 0.0);
  EXPECT_DOUBLE_EQ(v[200], 0.0);
  EXPECT_DOUBLE_EQ(v[50], 100.0);             // 25 mm from the dip and from the start: at the limit
  for (std::size_t i = 1; i < v.size(); ++i)  // |d(v^2)/ds| <= 2 A everywhere
    EXPECT_LE(std::abs(v[i] * v[i] - v[i - 1] * v[i - 1]), 2 * 2000.0 * 0.5 * (1 + 1e-12));
}

TEST(FeedScan, StartAndEndFeedsAreKept) {
  // Starting at 100 mm/s on a 100 mm/s limit and ending at rest: 1 mm before the end the
  // feed is sqrt(2 A 1 mm) = 63.2 mm/s.
  const auto v = nurbs::scan_feed(constant_limit(10, 1, 100), 2000.0, 100.0, 0.0);
  EXPECT_DOUBLE_EQ(v.front(), 100.0);
  EXPECT_DOUBLE_EQ(v[9], std::sqrt(4000.0));
}

TEST(FeedScan, LimitAlongAQuarterCircleIsItsNormalAccelerationLimit) {
  // rho = 10 mm everywhere: the chord limit sqrt(8 e rho) / T = 282.8 mm/s and V_max = 100
  // lie above the normal-acceleration limit sqrt(A_n rho) = sqrt(500 * 10) = 70.71 mm/s.
  const auto curve = fixtures::quarter_circle<double>();
  const nurbs::FeedLimits<double> limits{100.0, 1e-3, 1e-3, 500.0};
  const auto samples = nurbs::sample_feed_limit(curve, limits, 0.01);
  EXPECT_NEAR(samples.back().s, 10 * M_PI / 2, 1e-9);
  EXPECT_GE(samples.size(), 1571u);  // 15.7 mm at no more than 0.01 mm a sample
  for (const auto& x : samples) EXPECT_NEAR(x.limit, std::sqrt(5000.0), 1e-9) << "at s = " << x.s;
  // Without A_n the commanded feed binds; with a 0.1 um tolerance the chord limit does:
  // sqrt(8e-4 * 10) / 1e-3 = 89.44 mm/s.
  EXPECT_DOUBLE_EQ(nurbs::sample_feed_limit(curve, {100.0, 1e-3, 1e-3, 0.0}, 0.1)[3].limit, 100.0);
  EXPECT_NEAR(nurbs::sample_feed_limit(curve, {100.0, 1e-4, 1e-3, 0.0}, 0.1)[3].limit, std::sqrt(8e-3) / 1e-3, 1e-9);
}

TEST(FeedScan, BadSamplesAreRefused) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(nurbs::scan_feed(Samples{{0, 1}}, 1.0, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(nurbs::scan_feed(Samples{{0, 1}, {0, 1}}, 1.0, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(nurbs::scan_feed(Samples{{0, 1}, {1, nan}}, 1.0, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(nurbs::scan_feed(Samples{{0, 1}, {1, -1}}, 1.0, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(nurbs::scan_feed(Samples{{0, 1}, {1, 1}}, 0.0, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(nurbs::scan_feed(Samples{{0, 1}, {1, 1}}, 1.0, -1.0, 0.0), std::invalid_argument);
}

// widen_feed_limit against its definition, by brute force: the largest v <= limit_i such
// that every sample within v T of arc has a limit >= v. The candidates are the limits and
// the distances / T; the answer is the largest candidate that passes.
TEST(FeedScan, WidenedLimitIsTheLargestFeedItsWindowAllows) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u01(0, 1);
  for (int trial = 0; trial < 40; ++trial) {
    Samples s;
    double x = 0;
    const int n = 2 + trial * 5;
    for (int i = 0; i < n; ++i) {
      // Bunched and sparse stretches, limits with zeros and repeats.
      x += u01(rng) < 0.3 ? 1e-4 * u01(rng) + 1e-9 : u01(rng);
      const double pick = u01(rng);
      s.push_back({x, pick < 0.1 ? 0.0 : pick < 0.2 ? 50.0 : 100 * u01(rng)});
    }
    const double T = 0.002 + 0.05 * u01(rng);
    const Samples w = nurbs::widen_feed_limit(s, T);
    for (int i = 0; i < n; ++i) {
      double best = 0;
      auto allowed = [&](double v) {
        for (int j = 0; j < n; ++j)
          if (std::abs(s[j].s - s[i].s) < v * T * (1 - 1e-12) && s[j].limit < v * (1 - 1e-12)) return false;
        return v <= s[i].limit;
      };
      for (int j = 0; j < n; ++j) {
        for (double v : {s[j].limit, std::abs(s[j].s - s[i].s) / T})
          if (v > best && allowed(v)) best = v;
      }
      ASSERT_NEAR(w[i].limit, best, 1e-9 * (1 + best)) << "trial " << trial << ", sample " << i;
      ASSERT_EQ(w[i].s, s[i].s);
    }
  }
}

}  // namespace
