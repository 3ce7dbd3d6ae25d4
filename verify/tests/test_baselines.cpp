// Accuracy regression: every run stored in data/baselines/ (written by nurbs-verify through
// ci/update-baselines) is run and measured again; a metric that moves beyond its stated
// tolerance fails, naming the file, the run and the metric.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "nurbs_verify/gates.hpp"
#include "nurbs_verify/run_gates.hpp"
#include "nurbs_verify/run_output.hpp"
#include "test_support.hpp"

namespace {

using namespace nurbs_verify::gates;

std::vector<std::filesystem::path> baseline_files() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(test_support::data_path("baselines")))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

/// The run configuration a baseline run was written with.
nurbs_verify::RunConfig config_of(const nlohmann::json& b) {
  nurbs_verify::RunConfig cfg;
  cfg.source = nurbs_verify::CoreSource{
      *nurbs::parse_variant(b["variant"].get<std::string>()),
      b["scalar"] == "float" ? nurbs_verify::CoreScalar::kFloat : nurbs_verify::CoreScalar::kDouble};
  cfg.feed_mm_s = b["feed_mm_s"];
  cfg.period_s = b["period_s"];
  if (!b["chord_tol_mm"].is_null()) cfg.chord_tol_mm = b["chord_tol_mm"].get<double>();
  if (b.contains("motion_limits")) {  // lookahead
    const auto& m = b["motion_limits"];
    cfg.max_accel_mm_s2 = m["accel_mm_s2"];
    cfg.max_jerk_mm_s3 = m["jerk_mm_s3"];
    cfg.normal_accel_mm_s2 = m["normal_accel_mm_s2"];
    cfg.start_feed_mm_s = m["start_feed_mm_s"];
    cfg.end_feed_mm_s = m["end_feed_mm_s"];
  }
  return cfg;
}

class Baseline : public ::testing::TestWithParam<std::filesystem::path> {};

TEST_P(Baseline, MetricsHold) {
  std::ifstream in(GetParam());
  const auto doc = nlohmann::json::parse(in);
  const auto runs = doc.at("runs");
  ASSERT_FALSE(runs.empty());
  for (const auto& b : runs) {
    const std::string curve = b["curve"];
    const auto loaded = test_support::bundled(curve);
    const auto ref = nurbs_verify::make_reference(loaded.data);
    const nurbs_verify::RunConfig cfg = config_of(b);
    const auto run = nurbs_verify::verify_run(loaded, ref, cfg);
    const auto now = nurbs_verify::run_to_json(run);
    const std::string where = GetParam().filename().string() + ": " + curve + " " + b["variant"].get<std::string>() +
                              " " + b["scalar"].get<std::string>() + " at " + std::to_string(cfg.feed_mm_s) + " mm/s";

    EXPECT_EQ(now["steps"], b["steps"]) << where;
    EXPECT_EQ(now["steps_over_tol"], b["steps_over_tol"]) << where;
    for (const char* key :
         {"duration_s", "arc_length_mm", "chord_error_max_mm", "chord_error_rms_mm", "feed_fluctuation_max",
          "feed_fluctuation_rms", "feed_min_mm_s", "actual_feed_min_mm_s", "last_step_fraction"}) {
      const double want = b[key], got = now[key];
      const double rel = nurbs_verify::source_scalar(cfg.source) == nurbs_verify::CoreScalar::kFloat
                             ? kBaselineFloatRelTol
                             : kBaselineRelTol;
      EXPECT_NEAR(got, want, kBaselineAbsTolMm + rel * std::abs(want)) << where << ": " << key;
    }
    // lookahead: its motion and its time against the bound, pinned like the others.
    if (b.contains("motion_limits")) {
      for (const char* key : {"accel_max_mm_s2", "jerk_max_mm_s3", "normal_accel_max_mm_s2", "time_bound_s",
                              "time_bound_jerk_s", "start_feed_mm_s", "end_feed_mm_s"}) {
        const double want = b[key], got = now[key];
        EXPECT_NEAR(got, want, kBaselineAbsTolMm + kBaselineRelTol * std::abs(want)) << where << ": " << key;
      }
      EXPECT_TRUE(nurbs_verify::motion_failures(run).empty()) << where;
      // No motion within the limits beats the jerk-limited bound: a run below it means the
      // planner broke a limit the measured checks missed, or the bound is wrong.
      EXPECT_GE(now["duration_s"].get<double>(), now["time_bound_jerk_s"].get<double>()) << where;
    }
    // Rounding-level metrics: bounded, not pinned (they are ~1e-14 mm and vary with FMA).
    EXPECT_LE(now["end_error_mm"].get<double>(), b["end_error_mm"].get<double>() + kBaselineEndErrorSlackMm) << where;
    EXPECT_LE(now["eval_error_max_mm"].get<double>(),
              kBaselineEvalErrorFactor * b["eval_error_max_mm"].get<double>() + kBaselineEvalErrorSlackMm)
        << where;
  }
}

INSTANTIATE_TEST_SUITE_P(DataBaselines, Baseline, ::testing::ValuesIn(baseline_files()), [](const auto& info) {
  std::string n = info.param.stem().string();
  for (auto& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
});

/// FNV-1a over the bits of every period a run commands (u_start, u_end, x, y, z, feed,
/// status, flags): equal digests mean bit-identical periods.
struct PeriodDigest {
  std::uint64_t hash = 1469598103934665603ull;
  void add(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) hash = (hash ^ b[i]) * 1099511628211ull;
  }
  void add(double v) { add(&v, sizeof v); }
};

std::string digest_of(const std::vector<nurbs_verify::CommandedPeriod>& periods) {
  PeriodDigest d;
  for (const auto& p : periods) {
    for (double v : {p.u_start, p.u_end, p.position.x, p.position.y, p.position.z, p.feed}) d.add(v);
    const std::uint32_t status = static_cast<std::uint32_t>(p.status);
    d.add(&status, sizeof status);
    d.add(&p.flags, sizeof p.flags);
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(d.hash));
  return hex;
}

// The core's periods of every baseline run, bit for bit, against the digests recorded on
// the machine that wrote the baselines (x86-64). On another architecture (the aarch64 cross
// build, under qemu) equal digests prove the baselines' metrics hold there without the
// reference's minutes of 50-digit work: any dependence on FMA contraction, extended
// precision or the libm shows up as a changed period. Rewritten by ci/update-baselines
// (NURBS_WRITE_CORE_DIGESTS=FILE).
TEST(CorePeriods, BitForBitAsRecorded) {
  const auto recorded_path = test_support::data_path("baselines") + "/core/periods.json";
  std::map<std::string, nlohmann::json> now;
  for (const auto& file : baseline_files()) {
    std::ifstream in(file);
    const auto doc = nlohmann::json::parse(in);
    const auto runs = doc.at("runs");
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const auto& b = runs[i];
      const nurbs_verify::RunConfig cfg = config_of(b);
      const auto periods = nurbs_verify::run_core(test_support::bundled(b["curve"]), cfg);
      const std::string key = file.filename().string() + "#" + std::to_string(i) + " " + b["curve"].get<std::string>() +
                              " " + b["variant"].get<std::string>() + " " + b["scalar"].get<std::string>() + " " +
                              std::to_string(cfg.feed_mm_s) + " mm/s";
      now[key] = {{"periods", periods.size()}, {"digest", digest_of(periods)}};
    }
  }
  if (const char* out = std::getenv("NURBS_WRITE_CORE_DIGESTS"); out && *out) {
    std::ofstream(out) << nlohmann::json(now).dump(1) << "\n";
    GTEST_SKIP() << "wrote " << out;
  }
  std::ifstream in(recorded_path);
  ASSERT_TRUE(in) << recorded_path;
  const auto recorded = nlohmann::json::parse(in);
  EXPECT_EQ(recorded.size(), now.size());
  for (const auto& [key, value] : now) {
    ASSERT_TRUE(recorded.contains(key)) << key << " is not in " << recorded_path;
    EXPECT_EQ(value["periods"], recorded[key]["periods"]) << key;
    EXPECT_EQ(value["digest"], recorded[key]["digest"]) << key;
  }
}

}  // namespace
