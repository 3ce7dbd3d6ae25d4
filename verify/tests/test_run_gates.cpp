// The gates every run passes whatever the options (run_gates.hpp), on periods made by hand.
#include <gtest/gtest.h>

#include <limits>

#include "nurbs_verify/run_gates.hpp"

namespace {

/// Three periods of 0.1 mm at 100 mm/s and T = 1 ms, every metric finite; `change` alters
/// them before their faults are noted, as nurbs-verify notes them while measuring.
template <class Change>
nurbs_verify::VerifiedRun three_periods(Change&& change, std::vector<nurbs_verify::PeriodFault> earlier = {}) {
  nurbs_verify::VerifiedRun r;
  r.period_faults = std::move(earlier);
  r.config.period_s = 0.001;
  for (int k = 0; k < 3; ++k) {
    nurbs_verify::CommandedPeriod p;
    p.u_start = k / 3.0;
    p.u_end = (k + 1) / 3.0;
    p.position = {0.1 * (k + 1), 0, 0};
    p.feed = 100;
    r.periods.push_back(p);
    nurbs_verify::StepMeasure m;
    m.arc_mm = 0.1;
    r.measures.push_back(m);
  }
  r.periods.back().status = nurbs::StepStatus::kLast;
  r.metrics.arc_length_mm = 0.3;
  r.metrics.steps = 3;
  r.metrics.last_u = 1.0;
  r.metrics.ends_with_last = true;
  change(r);
  for (std::size_t k = 0; k < 3; ++k)
    nurbs_verify::note_period_faults(k, r.periods[k], r.measures[k], r.config.period_s, r.period_faults);
  return r;
}

TEST(RunGates, AGoodRunPassesTheIntegrityGate) {
  EXPECT_TRUE(nurbs_verify::integrity_failures(three_periods([](auto&) {})).empty());
}

TEST(RunGates, APeriodOverThreeTimesItsVTFailsWhateverTheOptions) {
  auto over = three_periods([](auto& r) { r.measures[1].arc_mm = 0.31, r.measures[2].arc_mm = 0.5; });
  const auto failures = nurbs_verify::integrity_failures(over);
  ASSERT_EQ(failures.size(), 1u);  // the first such period
  EXPECT_EQ(failures[0], "period 1 covers 0.31 mm, 3.1 x its V T of 0.1 mm (limit 3 x)");
  auto at = three_periods([](auto& r) { r.measures[1].arc_mm = 0.3; });  // at the limit: not over it
  EXPECT_TRUE(nurbs_verify::integrity_failures(at).empty());
}

TEST(RunGates, ANonFinitePeriodOrMetricFails) {
  auto r = three_periods([](auto& r) {
    r.periods[2].position.y = std::numeric_limits<double>::quiet_NaN();
    r.metrics.feed_fluctuation_max = std::numeric_limits<double>::infinity();
  });
  const auto failures = nurbs_verify::integrity_failures(r);
  ASSERT_EQ(failures.size(), 3u);
  EXPECT_EQ(failures[0].rfind("period 2: non-finite value", 0), 0u) << failures[0];
  EXPECT_EQ(failures[1], "metric feed_fluctuation_max is inf");
  EXPECT_EQ(failures[2], "metric feed_fluctuation_max_hi is inf");  // the enclosure's upper end, the same figure
}

// A run that commands parameters ends on its curve's end, LAST, or it has not run the curve.
TEST(RunGates, ARunThatStopsShortOfItsCurvesEndOrNeverMovesFails) {
  const auto short_run = three_periods([](auto& r) {
    r.metrics.ends_with_last = false;
    r.metrics.last_u = 2 / 3.0;
    r.metrics.end_parameter_error = 1 / 3.0;
    r.metrics.end_residual_mm = 0.1;
  });
  const auto failures = nurbs_verify::integrity_failures(short_run);
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_EQ(failures[0].rfind("the run stops short of the curve's end (its last period is not LAST", 0), 0u)
      << failures[0];
  EXPECT_NE(failures[0].find("0.1 mm of 0.3 mm untravelled"), std::string::npos) << failures[0];
  // LAST but off u_end in double; within float's rounding of u_end in float.
  auto off = three_periods([](auto& r) { r.metrics.end_parameter_error = 1e-9; });
  EXPECT_EQ(nurbs_verify::integrity_failures(off).size(), 1u);
  off.config.source = nurbs_verify::CoreSource{nurbs::Variant::kTaylor2, nurbs_verify::CoreScalar::kFloat};
  EXPECT_TRUE(nurbs_verify::integrity_failures(off).empty());
  auto never = three_periods([](auto& r) { r.metrics.steps = 0; });
  ASSERT_EQ(nurbs_verify::integrity_failures(never).size(), 1u);
  EXPECT_EQ(nurbs_verify::integrity_failures(never)[0], "no period: the run never moved");
  auto stream = three_periods([](auto& r) { r.metrics.ends_with_last = false; });
  stream.config.source = nurbs_verify::RecordedSource{"s.csv"};  // a stream's coverage is its own rule
  EXPECT_TRUE(nurbs_verify::integrity_failures(stream).empty());
}

// A rule is known by its identity: a fault of another rule whose text reads like this one's
// (a plug-in's message quoting it) does not hide this rule's first breach.
TEST(RunGates, EachRuleIsNotedByItsIdentityNotByAMessagesText) {
  const std::vector<nurbs_verify::PeriodFault> lookalike{
      {nurbs_verify::PeriodRule::kSourceContract, "c-taylor2: period 0: non-finite value; 9 x its V T of 1 mm"}};
  auto r = three_periods(
      [](auto& r) {
        r.measures[1].arc_mm = 0.5;
        r.periods[2].feed = std::numeric_limits<double>::quiet_NaN();
      },
      lookalike);
  ASSERT_EQ(r.period_faults.size(), 3u);
  EXPECT_EQ(r.period_faults[1].rule, nurbs_verify::PeriodRule::kArcWithinFeed);
  EXPECT_EQ(r.period_faults[1].what.rfind("period 1 covers 0.5 mm", 0), 0u) << r.period_faults[1].what;
  EXPECT_EQ(r.period_faults[2].rule, nurbs_verify::PeriodRule::kFinite);
  EXPECT_EQ(r.period_faults[2].what.rfind("period 2: non-finite value", 0), 0u) << r.period_faults[2].what;
}

}  // namespace
