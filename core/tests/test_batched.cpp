// The batched interpolator against its scalar twin, lane by lane and step by step, on every
// SIMD target this binary was compiled for and this CPU runs (Highway's
// SupportedAndGeneratedTargets), with more channels than lanes so a partial group is
// exercised, lanes on different curves, feeds, periods and tolerances, and lanes ending at
// different periods.
#include <gtest/gtest.h>

#include <hwy/targets.h>

#include <cmath>
#include <string>

#include "allocation_counter.hpp"
#include "fixture_curves.hpp"
#include "nurbs/batched.hpp"

namespace {

struct Lane {
  nurbs::NurbsCurve<double> curve;
  nurbs::InterpolationSettings<double> settings;
  std::string name;
};

std::vector<Lane> make_lanes() {
  std::vector<Lane> lanes;
  const double feeds[] = {30, 100, 200, 55, 150};
  int i = 0;
  auto add = [&](nurbs::NurbsCurve<double> c, const std::string& name) {
    const double f = feeds[i % 5];
    const double T = i % 3 == 0 ? 1e-3 : (i % 3 == 1 ? 5e-4 : 2.5e-4);
    const double e = i % 2 ? 1e-3 : 5e-4;
    lanes.push_back({std::move(c), {f, T, e}, name + "@" + std::to_string(static_cast<int>(f))});
    ++i;
  };
  add(fixtures::quarter_circle<double>(), "quarter_circle");
  add(fixtures::near_cusp<double>(), "near_cusp");
  add(fixtures::repeated_knots<double>(), "repeated_knots");
  add(fixtures::line<double>(), "line");
  add(fixtures::cusp<double>(), "cusp");
  add(fixtures::stationary_span<double>(), "stationary_span");
  for (unsigned seed = 1; seed <= 5; ++seed)
    add(fixtures::random_curve<double>(seed), "random_" + std::to_string(seed));
  return lanes;  // 11 channels
}

TEST(Batched, LanesMatchTheScalarChordLimitedOnEveryTarget) {
  const std::vector<Lane> lanes = make_lanes();
  std::vector<nurbs::BatchedChordLimited::Channel> channels;
  for (const auto& l : lanes) channels.push_back({&l.curve, l.settings});

  const auto targets = hwy::SupportedAndGeneratedTargets();
  ASSERT_FALSE(targets.empty());
  for (const auto target : targets) {
    hwy::SetSupportedTargetsForTest(target);
    const std::string tname = hwy::TargetName(target);
    nurbs::BatchedChordLimited batch(channels);
    const std::size_t width = nurbs::batched_lane_width();
    std::printf("target %s: %zu lanes\n", tname.c_str(), width);

    std::vector<std::unique_ptr<nurbs::Interpolator<double>>> scalar;
    for (const auto& l : lanes)
      scalar.push_back(nurbs::make_interpolator(nurbs::Variant::kChordLimited, l.curve, l.settings));

    std::size_t periods = 0, scalar_periods = 0, allocations = 0;
    double worst = 0;
    while (!batch.finished() && periods < 400000) {
      const std::size_t before = nurbs_testing::thread_allocations();
      batch.step();
      allocations += nurbs_testing::thread_allocations() - before;
      scalar_periods += batch.scalar_periods();
      for (std::size_t i = 0; i < lanes.size(); ++i) {
        const nurbs::Period<double> b = batch.period(i);
        if (scalar[i]->finished()) {
          ASSERT_EQ(b.status, nurbs::StepStatus::kFinished) << tname << " " << lanes[i].name << " period " << periods;
          continue;
        }
        const nurbs::Period<double> s = scalar[i]->step();
        const double rel = std::abs(b.u_end - s.u_end) / std::max(std::abs(s.u_end), 1e-300);
        worst = std::max(worst, rel);
        ASSERT_LE(rel, 1e-12) << tname << " " << lanes[i].name << " period " << periods << ": u " << b.u_end
                              << " vs scalar " << s.u_end;
        ASSERT_EQ(b.status, s.status) << tname << " " << lanes[i].name << " period " << periods;
        ASSERT_NEAR(b.feed, s.feed, 1e-12 * s.feed) << tname << " " << lanes[i].name << " period " << periods;
        ASSERT_NEAR(b.position.x, s.position.x, 1e-9) << tname << " " << lanes[i].name;
        ASSERT_NEAR(b.position.y, s.position.y, 1e-9) << tname << " " << lanes[i].name;
        ASSERT_EQ(b.u_start, s.u_start) << tname << " " << lanes[i].name << " period " << periods;
      }
      ++periods;
    }
    EXPECT_TRUE(batch.finished()) << tname;
    for (std::size_t i = 0; i < lanes.size(); ++i) EXPECT_TRUE(scalar[i]->finished()) << tname << " " << lanes[i].name;
    EXPECT_EQ(allocations, 0u) << tname << ": step() allocated";
    std::printf("  %zu periods, %zu through the scalar path, worst relative u difference %.3g\n", periods,
                scalar_periods, worst);
    // The SIMD path must carry the bulk of the work, or this test proves little.
    EXPECT_LT(scalar_periods * 20, periods * lanes.size()) << tname;
  }
  hwy::SetSupportedTargetsForTest(0);
}

TEST(Batched, RejectsBadSettings) {
  const auto c = fixtures::line<double>();
  EXPECT_THROW(nurbs::BatchedChordLimited({{&c, {100.0, 1e-3, 0.0}}}), std::invalid_argument);
  EXPECT_THROW(nurbs::BatchedChordLimited({{&c, {-1.0, 1e-3, 1e-3}}}), std::invalid_argument);
}

}  // namespace
