// A recorded stream measured against the reference, on streams whose truth is known.
#include "nurbs_verify/recorded.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "nurbs_verify/measurement.hpp"
#include "test_support.hpp"

namespace {

/// The first 300 periods of the suite's own chord-limited run on `name` as a stream: C(u_begin),
/// then each commanded position; beside it, those periods as nurbs-verify measures them.
struct OwnRunAsStream {
  explicit OwnRunAsStream(const std::string& name)
      : loaded(test_support::bundled(name)), ref(nurbs_verify::make_reference(loaded.data)) {
    nurbs_verify::RunConfig cfg;
    cfg.variant = nurbs::Variant::kChordLimited;
    cfg.feed_mm_s = 100;
    cfg.period_s = 1e-3;
    cfg.chord_tol_mm = 1e-3;
    periods = nurbs_verify::run_core(loaded, cfg);
    periods.resize(300);
    const auto start = ref.point(ref.u_begin());
    samples.push_back({start.x.convert_to<double>(), start.y.convert_to<double>(), start.z.convert_to<double>()});
    for (const auto& p : periods) {
      samples.push_back({p.position.x, p.position.y, p.position.z});
      internal.push_back(nurbs_verify::measure_step(ref, p, cfg.period_s));
    }
  }
  nurbs_io::LoadedCurve loaded;
  nurbs_verify::ReferenceCurve ref;
  std::vector<nurbs_verify::CorePeriod> periods;
  std::vector<nurbs_verify::StepMeasure> internal;
  std::vector<nurbs_io::StreamSample> samples;
};

TEST(Recorded, TheSuitesOwnRunAsAStreamMeasuresAsTheInternalRun) {
  const OwnRunAsStream own("butterfly");
  const auto m = nurbs_verify::measure_recorded(own.ref, own.samples, 2);
  ASSERT_EQ(m.arc_mm.size(), own.internal.size());
  double worst_arc = 0, worst_chord = 0, worst_contour = 0;
  for (std::size_t k = 0; k < m.arc_mm.size(); ++k) {
    worst_arc = std::max(worst_arc, std::abs(m.arc_mm[k] - own.internal[k].arc_mm));
    worst_chord = std::max(worst_chord, std::abs(m.chord_mm[k] - own.internal[k].chord_mm));
    worst_contour = std::max(worst_contour, m.contour_mm[k + 1]);
    ASSERT_GT(m.arc_mm[k], 0) << "period " << k;
  }
  EXPECT_LT(worst_arc, 1e-12);
  EXPECT_LT(worst_chord, 1e-12);
  EXPECT_LT(worst_contour, 1e-12);  // the commanded positions are C(u) rounded to double
  double chord_max = 0;
  for (const auto& i : own.internal) chord_max = std::max(chord_max, i.chord_mm);
  EXPECT_GT(chord_max, 1e-4) << "a run with chord errors to compare";
}

TEST(Recorded, ADroppedSampleShowsAsTheFeedSpikeOfItsStep) {
  OwnRunAsStream own("butterfly");
  own.samples.erase(own.samples.begin() + 200);
  const auto m = nurbs_verify::measure_recorded(own.ref, own.samples, 2);
  // Step 199 now spans periods 199 and 200 of the run: twice the arc, the feed doubled.
  EXPECT_NEAR(m.arc_mm[199], own.internal[199].arc_mm + own.internal[200].arc_mm, 1e-12);
  EXPECT_GT(m.arc_mm[199] / 1e-3, 1.9 * own.internal[199].arc_mm / 1e-3);
  EXPECT_NEAR(m.arc_mm[200], own.internal[201].arc_mm, 1e-12);
}

TEST(Recorded, AReversedStreamHasItsFeetMovingBackwards) {
  OwnRunAsStream own("butterfly");
  std::reverse(own.samples.begin(), own.samples.end());
  const auto m = nurbs_verify::measure_recorded(own.ref, own.samples, 2);
  for (std::size_t k = 0; k < m.arc_mm.size(); ++k) ASSERT_LT(m.arc_mm[k], 0) << k;
}

}  // namespace
