// nurbs-verify as a user runs it: every bad input is one line on stderr and exit 2; the
// gates exit 1; the JSON has the documented keys and the trace its header.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_helpers.hpp"

namespace {

void expect_bad_input(const std::string& args, const std::string& part) {
  const Result r = run(args);
  EXPECT_EQ(r.exit_code, 2) << args << "\nstderr: " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "not one line: " << r.err;
  EXPECT_NE(r.err.find(part), std::string::npos) << "stderr: " << r.err << "expected: " << part;
}

const std::string kPaper = "--curve " + curve("paper-table1") + " ";

TEST(Cli, BadNumbers) {
  expect_bad_input(kPaper + "--variant taylor2 --feed 0 --period 0.001", "--feed: value 0 must be a finite number > 0");
  expect_bad_input(kPaper + "--variant taylor2 --feed -30 --period 0.001", "--feed: value -30");
  expect_bad_input(kPaper + "--variant taylor2 --feed nan --period 0.001", "--feed: value nan");
  expect_bad_input(kPaper + "--variant taylor2 --feed 30 --period 0", "--period: value 0");
  expect_bad_input(kPaper + "--variant taylor2 --feed 30 --period -1e-3", "--period: value -0.001");
  expect_bad_input(kPaper + "--variant taylor2 --feed 30 --period inf", "--period: value inf");
  expect_bad_input(kPaper + "--variant taylor2 --feed abc --period 0.001", "--feed");
  expect_bad_input(kPaper + "--variant chord-limited --feed 30 --period 0.001 --chord-tol 0", "--chord-tol: value 0");
  expect_bad_input(kPaper + "--variant taylor2 --feed 30,0 --period 0.001", "(item 1)");
  expect_bad_input(kPaper + "--variant taylor2 --feed '' --period 0.001", "--feed: an empty value is no number");
}

TEST(Cli, BadChoices) {
  expect_bad_input(kPaper + "--variant taylor3 --feed 30 --period 0.001", "unknown variant 'taylor3'");
  expect_bad_input(kPaper + "--variant chord-limited --feed 30 --period 0.001", "needs --chord-tol");
  expect_bad_input(kPaper + "--variant taylor2 --feed 30 --period 0.001 --scalar half", "unknown scalar type 'half'");
  expect_bad_input("--variant taylor2 --feed 30 --period 0.001", "--curve");
  expect_bad_input(kPaper + "--variant taylor2 --feed 30 --period 0.001 --bogus", "bogus");
}

// Pins refuse_empty_list_items (list_options.hpp): "--feed 1,2,,3" ran three feeds without a word.
// The default tier encloses what the 50-digit cross-check computes: the JSON says which tier
// measured a run and carries each figure's enclosure beside it.
TEST(Cli, TheCertifiedTierEnclosesTheFiftyDigitFigures) {
  const std::string dir = ::testing::TempDir() + "tier_" + std::to_string(getpid());
  const std::string args = kPaper + "--variant chord-limited --feed 100 --period 0.001 --chord-tol 0.001 --quiet";
  const Result certified = run(args + " --json " + dir + "_certified.json");
  const Result mp50 = run(args + " --reference mp50 --json " + dir + "_mp50.json");
  ASSERT_EQ(certified.exit_code, 0) << certified.err;
  ASSERT_EQ(mp50.exit_code, 0) << mp50.err;
  const auto c = nlohmann::json::parse(read_file(dir + "_certified.json"))["runs"][0];
  const auto m = nlohmann::json::parse(read_file(dir + "_mp50.json"))["runs"][0];
  EXPECT_EQ(c["reference_tier"], "certified");
  EXPECT_EQ(m["reference_tier"], "mp50");
  EXPECT_EQ(c["steps_by_fallback"], 0);
  EXPECT_EQ(c["steps_over_tol"], m["steps_over_tol"]);
  for (const char* key : {"chord_error_max_mm", "eval_error_max_mm", "feed_fluctuation_max", "arc_length_mm"}) {
    const std::string k = key;
    const double lo = c[k + "_lo"], hi = c[k + "_hi"], exact = m[k];
    EXPECT_LE(lo, exact) << key;
    EXPECT_GE(hi, exact) << key;
    EXPECT_LE(hi - lo, k == "arc_length_mm" ? 1e-12 * hi + 1e-15 : 1e-12) << key;
    // A 50-digit figure is its own enclosure (a fluctuation's moved out by an ulp per rounding).
    EXPECT_NEAR(m[k + "_lo"].get<double>(), m[k + "_hi"].get<double>(), 1e-15) << key;
  }
  // Where the largest chord error is: both tiers name the same step, and parameters in it that
  // agree to far below the step's length (a maximum of a smooth distance is flat).
  EXPECT_EQ(c["chord_error_max_step"], m["chord_error_max_step"]);
  EXPECT_LT(c["chord_error_max_step"].get<std::size_t>(), c["steps"].get<std::size_t>());
  EXPECT_NEAR(c["chord_error_max_at_u"].get<double>(), m["chord_error_max_at_u"].get<double>(), 1e-9);
  EXPECT_GT(c["chord_error_max_at_u"].get<double>(), 0.0);
  expect_bad_input(args + " --reference mp25", "--reference: mp25 not in {certified,mp50}");
}

TEST(Cli, AnEmptyListItemIsATypo) {
  expect_bad_input(kPaper + "--variant taylor2 --feed 1,2,,3 --period 0.001", "--feed: item 3 of '1,2,,3' is empty");
  expect_bad_input(kPaper + "--variant taylor2 --feed 30, --period 0.001", "item 2 of '30,' is empty");
  expect_bad_input(kPaper + "--variant ,taylor2 --feed 30 --period 0.001", "--variant: item 1 of ',taylor2'");
  expect_bad_input(kPaper + "--variant taylor2 --feed 30 --period=0.001,,0.002", "--period: item 2");
  expect_bad_input(kPaper + "--variant taylor2 --feed 30 --period 0.001 --scalar double,", "--scalar: item 2");
  expect_bad_input(
      "--curve " + curve("paper-table1") + ",," + curve("line-3d") + " --variant taylor2 --feed 30 --period 0.001",
      "--curve: item 2");
  const Result stress = run_tool(NURBS_STRESS_BIN, "--count 1 --variant taylor2,,taylor1");
  EXPECT_EQ(stress.exit_code, 2) << stress.err;
  EXPECT_NE(stress.err.find("--variant: item 2 of 'taylor2,,taylor1' is empty"), std::string::npos) << stress.err;
  const Result recorded = run("--recorded x.csv --curve a.json --columns x,,y");
  EXPECT_EQ(recorded.exit_code, 2) << recorded.err;
  EXPECT_NE(recorded.err.find("--columns: item 2 of 'x,,y' is empty"), std::string::npos) << recorded.err;
}

TEST(Cli, LookaheadNeedsItsBoundsAndRefusesFeedsTheCurveCannotKeep) {
  const std::string la = kPaper + "--variant lookahead --feed 100 --period 0.001 --chord-tol 0.001 ";
  expect_bad_input(la + "--jerk 50000", "--variant lookahead needs --accel MM_S2 and --jerk MM_S3");
  expect_bad_input(la + "--accel 0 --jerk 50000", "--accel: value 0");
  expect_bad_input(la + "--accel 2000 --jerk nan", "--jerk: value nan");
  expect_bad_input(la + "--accel 2000 --jerk 50000 --start-feed 150", "--start-feed: 150 mm/s is above --feed 100");
  expect_bad_input(la + "--accel 2000 --jerk 50000 --end-feed -1", "--end-feed: must be a finite number >= 0");
  // 100 mm/s cannot come down to the paper curve's 27 mm/s minimum 17 mm ahead at 10 mm/s^3.
  expect_bad_input(la + "--accel 2000 --jerk 10 --start-feed 100",
                   "paper-table1.json: --variant lookahead: start feed 100");
}

TEST(Cli, LookaheadRunHoldsEveryCheckAndReportsItsTimeAgainstTheBound) {
  const std::string json = ::testing::TempDir() + "lookahead.json";
  const Result r = run(kPaper +
                       "--variant lookahead --feed 100 --period 0.001 --chord-tol 0.001 --accel 2000 --jerk 50000 "
                       "--start-feed 20 --end-feed 10 --quiet --json " +
                       json);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(json);
  const auto doc = nlohmann::json::parse(in);
  ASSERT_EQ(doc["runs"].size(), 1u);  // one shape, whatever the number of runs
  const auto& j = doc["runs"][0];
  EXPECT_EQ(j["variant"], "lookahead");
  EXPECT_LE(j["accel_max_mm_s2"].get<double>(), 1.01 * 2000);
  EXPECT_LE(j["jerk_max_mm_s3"].get<double>(), 1.05 * 50000);
  EXPECT_LE(j["chord_error_max_mm"].get<double>(), 0.001);
  EXPECT_NEAR(j["start_feed_mm_s"].get<double>(), 20, 2);
  EXPECT_NEAR(j["end_feed_mm_s"].get<double>(), 10, 2);
  const double bound = j["time_bound_s"], time = j["duration_s"];
  EXPECT_GT(bound, 0.5);  // L / V_max = 0.515 s
  EXPECT_GT(time, bound);
  EXPECT_NEAR(j["time_over_bound"].get<double>(), time / bound - 1, 1e-12);
  // The jerk-limited bound lies between the two: above the jerk-free one (it adds a limit),
  // below the planned motion (which keeps every limit).
  const double jerk_bound = j["time_bound_jerk_s"];
  EXPECT_GT(jerk_bound, bound);
  EXPECT_LE(jerk_bound, time);
  EXPECT_NEAR(j["time_over_jerk_bound"].get<double>(), time / jerk_bound - 1, 1e-12);
}

TEST(Cli, BadCurveFiles) {
  expect_bad_input("--curve /nonexistent.json --variant taylor2 --feed 30 --period 0.001",
                   "/nonexistent.json: cannot open the curve file");
  const std::string truncated = write_temp("truncated.json", R"({"name": "x", "units": "mm", "degree": 3, "kn)");
  expect_bad_input("--curve " + truncated + " --variant taylor2 --feed 30 --period 0.001",
                   "truncated.json: not valid JSON");
  const std::string decreasing =
      write_temp("decreasing.json", R"({"name": "x", "units": "mm", "degree": 1, "knots": [0, 0, 0.6, 0.4, 1, 1], )"
                                    R"("control_points": [[0,0],[1,0],[2,1],[3,0]]})");
  expect_bad_input("--curve " + decreasing + " --variant taylor2 --feed 30 --period 0.001",
                   "decreasing.json: field 'knots', index 3, value 0.4: knots must not decrease");
  const std::string weight =
      write_temp("weight.json",
                 R"({"name": "x", "units": "mm", "degree": 1, "knots": [0, 0, 1, 1], "control_points": [[0,0],[1,0]], )"
                 R"("weights": [1, -2]})");
  expect_bad_input("--curve " + weight + " --variant taylor2 --feed 30 --period 0.001",
                   "weight.json: field 'weights', index 1, value -2");
  const std::string garbage = write_temp("garbage.json", std::string("\x7f\x45\x4c\x46\x02\x01\x00\x00", 8));
  expect_bad_input("--curve " + garbage + " --variant taylor2 --feed 30 --period 0.001",
                   "garbage.json: not valid JSON");
}

TEST(Cli, JsonTraceAndGates) {
  const std::string json = ::testing::TempDir() + "run.json", trace = ::testing::TempDir() + "run.csv";
  const Result r = run(kPaper + "--variant chord-limited --feed 100 --period 0.001 --chord-tol 0.001 --json " + json +
                       " --trace " + trace);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("chord-limited"), std::string::npos);
  const auto whole = nlohmann::json::parse(read_file(json));
  EXPECT_TRUE(whole.contains("context"));
  ASSERT_EQ(whole["runs"].size(), 1u);
  const auto& doc = whole["runs"][0];
  for (const char* key :
       {"curve", "variant", "feed_mm_s", "period_s", "chord_tol_mm", "steps", "duration_s", "arc_length_mm",
        "chord_error_max_mm", "chord_error_rms_mm", "steps_over_tol", "feed_fluctuation_max", "feed_fluctuation_rms",
        "feed_min_mm_s", "end_error_mm", "eval_error_max_mm"})
    EXPECT_TRUE(doc.contains(key)) << key;
  const std::string csv = read_file(trace);
  EXPECT_EQ(csv.rfind("k,u_start,u_end,x,y,z,feed_mm_s,arc_mm,chord_mm,segment,arc_mm_lo,arc_mm_hi,chord_mm_lo,"
                      "chord_mm_hi,tier\n",
                      0),
            0u);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), doc["steps"].get<std::size_t>() + 1);
  // Every step's enclosures bracket its figures, narrowly, and the certified tier decided them all.
  std::size_t checked = 0;
  double widest_chord = 0, widest_arc = 0;
  const auto rows = csv_rows(csv);
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto& f = rows[r];
    const std::string row = "row " + std::to_string(r);
    ASSERT_EQ(f.size(), 15u) << row;
    const double arc = std::stod(f[7]), chord = std::stod(f[8]), arc_lo = std::stod(f[10]), arc_hi = std::stod(f[11]);
    const double chord_lo = std::stod(f[12]), chord_hi = std::stod(f[13]);
    EXPECT_TRUE(arc_lo <= arc && arc <= arc_hi) << row;
    EXPECT_TRUE(chord_lo <= chord_hi && chord_hi == chord) << row;
    EXPECT_EQ(f[14], "certified") << row;
    widest_chord = std::max(widest_chord, chord_hi - chord_lo);
    widest_arc = std::max(widest_arc, (arc_hi - arc_lo) / arc);
    ++checked;
  }
  EXPECT_EQ(checked, doc["steps"].get<std::size_t>());
  EXPECT_LT(widest_chord, 1e-12);  // mm
  EXPECT_LT(widest_arc, 1e-12);    // relative

  // The chord error of this run is about 1.34 um: a 1 um gate fails, a 2 um gate passes.
  const Result tight = run(kPaper +
                           "--variant chord-limited --feed 100 --period 0.001 --chord-tol 0.001 "
                           "--max-chord-error 0.001 --quiet");
  EXPECT_EQ(tight.exit_code, 1);
  EXPECT_NE(tight.err.find("exceeds --max-chord-error"), std::string::npos) << tight.err;
  const Result loose = run(kPaper +
                           "--variant chord-limited --feed 100 --period 0.001 --chord-tol 0.001 "
                           "--max-chord-error 0.002 --max-feed-fluctuation 0.05 --quiet");
  EXPECT_EQ(loose.exit_code, 0) << loose.err;
  const Result fluct = run(kPaper + "--variant taylor2 --feed 100 --period 0.001 --max-feed-fluctuation 1e-3 --quiet");
  EXPECT_EQ(fluct.exit_code, 1);
}

TEST(Cli, SeveralRunsInOneCall) {
  const std::string json = ::testing::TempDir() + "runs.json";
  const Result r = run("--curve " + curve("circle-r10") +
                       " --variant taylor1,taylor2 --feed 50,100 --period 0.001 "
                       "--json " +
                       json);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(read_file(json));
  ASSERT_EQ(doc["runs"].size(), 4u);
  EXPECT_EQ(doc["runs"][3]["variant"], "taylor2");
  EXPECT_EQ(doc["runs"][3]["feed_mm_s"], 100.0);
  EXPECT_TRUE(doc["runs"][0]["chord_tol_mm"].is_null());
  EXPECT_TRUE(doc["runs"][0]["steps_over_tol"].is_null());
}

TEST(Cli, BatchedLanesAreVerifiedLikeAnyRun) {
  expect_bad_input(kPaper + "--variant batched --feed 30 --period 0.001", "batched needs --chord-tol");
  expect_bad_input(kPaper + "--variant batched --feed 30 --period 0.001 --chord-tol 0.001 --scalar float",
                   "batched runs in double only");
  const std::string json = ::testing::TempDir() + "batched_" + std::to_string(getpid()) + ".json";
  const Result r =
      run("--curve " + curve("paper-table1") + "," + curve("circle-r10") +
          " --variant chord-limited,batched --feed 60,200 --period 0.001 --chord-tol 0.001 --quiet --json " + json);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(read_file(json));
  ASSERT_EQ(doc["runs"].size(), 8u);
  // Lanes follow chord-limited's rule: the same steps and the same measured errors.
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& scalar = doc["runs"][i];
    const auto& lane = doc["runs"][i + 4];
    EXPECT_EQ(lane["variant"], "batched");
    EXPECT_EQ(lane["curve"], scalar["curve"]);
    EXPECT_EQ(lane["feed_mm_s"], scalar["feed_mm_s"]);
    EXPECT_EQ(lane["steps"], scalar["steps"]);
    EXPECT_NEAR(lane["chord_error_max_mm"].get<double>(), scalar["chord_error_max_mm"].get<double>(), 1e-15);
    EXPECT_NEAR(lane["feed_fluctuation_max"].get<double>(), scalar["feed_fluctuation_max"].get<double>(), 1e-12);
  }
}

TEST(Cli, HelpDocumentsEveryOptionWithUnits) {
  const Result r = run("--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* s : {"--curve", "--variant", "--feed", "mm/s", "--period", "--chord-tol", "--json", "--trace",
                        "--max-chord-error", "--max-feed-fluctuation", "--scalar"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

}  // namespace

namespace {

std::string toolpath(const std::string& name) { return std::string(NURBS_DATA_DIR) + "/toolpaths/" + name; }

TEST(Cli, ToolpathOfSeveralCurvesIsOnePathWithTotals) {
  const std::string json = ::testing::TempDir() + "path_" + std::to_string(getpid()) + ".json";
  const std::string trace = ::testing::TempDir() + "path_" + std::to_string(getpid()) + ".csv";
  const Result r = run("--curve " + toolpath("two-lobes-g52.ngc") +
                       " --variant chord-limited --feed 100 --period 0.001 "
                       "--chord-tol 0.001 --quiet --json " +
                       json + " --trace " + trace);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(read_file(json));
  ASSERT_EQ(doc["runs"].size(), 2u);
  ASSERT_EQ(doc["paths"].size(), 1u);
  const auto& p = doc["paths"][0];
  EXPECT_EQ(p["segments"], 2);
  std::size_t steps = 0;
  double chord_max = 0, duration = 0;
  for (const auto& run : doc["runs"]) {
    EXPECT_EQ(run["segments"], 2);
    steps += run["steps"].get<std::size_t>();
    chord_max = std::max(chord_max, run["chord_error_max_mm"].get<double>());
    duration += run["duration_s"].get<double>();
    EXPECT_EQ(run["trace_file"], p["trace_file"]);
  }
  EXPECT_EQ(p["steps"].get<std::size_t>(), steps);
  EXPECT_EQ(p["chord_error_max_mm"].get<double>(), chord_max);
  EXPECT_NEAR(p["duration_s"].get<double>(), duration, 1e-12);
  EXPECT_EQ(doc["runs"][0]["segment"], 1);
  EXPECT_EQ(doc["runs"][1]["segment"], 2);
  // One trace for the path: rows of segment 1, then of segment 2, one header.
  const std::string csv = read_file(p["trace_file"].get<std::string>());
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), static_cast<long>(steps) + 1);
  const auto segments = trace_column(csv, "segment");
  ASSERT_EQ(segments.size(), steps);
  EXPECT_EQ(segments.front(), "1");
  EXPECT_EQ(segments.back(), "2");
  EXPECT_TRUE(std::is_sorted(segments.begin(), segments.end()));  // every row of 1 before those of 2
}

TEST(Cli, GcodeOfTheButterflyMeasuresAsTheButterfly) {
  const Result a = run("--curve " + toolpath("butterfly-fanuc.nc") + " --variant taylor2 --feed 100 --period 0.001");
  const Result b = run("--curve " + curve("butterfly") + " --variant taylor2 --feed 100 --period 0.001");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  // Same curve, same numbers: the table rows agree past the curve's name.
  auto row = [](const std::string& out) { return out.substr(out.rfind("taylor2")); };
  EXPECT_EQ(row(a.out), row(b.out));
}

TEST(Cli, BadToolpathsAreOneLineWithFileAndLine) {
  const std::string base = "--variant taylor2 --feed 100 --period 0.001 --curve ";
  expect_bad_input(base + write_temp("bad.nc", "G21\nG06.2 P4 K0 X0 Y0\nK0 X1 Y1 R0\n"),
                   "bad.nc:3: word 'R0': weight must be > 0");
  expect_bad_input(base + write_temp("bad.dxf", "0\nSECTION\n2\n"), "bad.dxf:3: truncated");
  expect_bad_input(base + write_temp("bad.step", "x"), "bad.step: unknown file type");
  expect_bad_input("--format step " + base + toolpath("s-curve-g62.ngc"), "--format: unknown format 'step'");
}

// A whole program of lines, arcs and a helix (issue #37 item 5): every move a run at its own F
// without --feed, stopping at each corner; each arc's largest chord error is the sagitta of its
// chord, and the totals say the feed came from the program.
TEST(Cli, AProgramOfLinesArcsAndAHelixRunsEachMoveAtItsF) {
  const std::string program = write_temp("moves.ngc",
                                         "G21 G17 G90 G64 P0.01\nG0 X0 Y0 Z0\nG1 X20 F600\n"
                                         "G3 X30 Y10 R10 F1200\nG1 Y30\nG2 X30 Y30 I-10 J0 Z-3 P2\nM2\n");
  const std::string json = ::testing::TempDir() + "moves_" + std::to_string(getpid()) + ".json";
  const Result r =
      run("--curve " + program + " --variant chord-limited --period 0.001 --chord-tol 0.001 --quiet --json " + json);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(read_file(json));
  ASSERT_EQ(doc["runs"].size(), 4u);
  EXPECT_DOUBLE_EQ(doc["runs"][0]["feed_mm_s"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(doc["runs"][1]["feed_mm_s"].get<double>(), 20.0);
  EXPECT_NEAR(doc["runs"][0]["arc_length_mm"].get<double>(), 20.0, 1e-12);
  EXPECT_NEAR(doc["runs"][1]["arc_length_mm"].get<double>(), 10 * 3.14159265358979323846 / 2, 1e-9);
  // The arc's chord at 20 mm/s, T = 1 ms, is about 0.02 mm: its sagitta R - sqrt(R^2 - c^2/4), 5e-6 um.
  const double c = 0.02, sagitta = 10 - std::sqrt(100 - c * c / 4);
  EXPECT_NEAR(doc["runs"][1]["chord_error_max_mm"].get<double>(), sagitta, 1e-3 * sagitta);
  ASSERT_EQ(doc["paths"].size(), 1u);
  EXPECT_TRUE(doc["paths"][0]["feed_from_program"].get<bool>());
  EXPECT_TRUE(doc["paths"][0]["feed_mm_s"].is_null());
  EXPECT_EQ(doc["paths"][0]["segments"], 4);
  // A move without an F before it cannot run without --feed: the line that needs one.
  expect_bad_input("--variant taylor2 --period 0.001 --curve " + write_temp("nof.ngc", "G21\nG1 X5\nG1 X6 F60\n"),
                   "--feed is required: ");
  expect_bad_input("--variant taylor2 --period 0.001 --curve " + write_temp("nof.ngc", "G21\nG1 X5\nG1 X6 F60\n"),
                   "nof.ngc:2: no F word before this move");
  expect_bad_input("--variant taylor2 --period 0.001 " + kPaper, "--feed is required (a curve file has no feed");
}

// LinuxCNC's dialect through LinuxCNC's own interpreter (issue #37 item 2): a subroutine with a
// parameter called from a loop gives, move for move, the path of the same program unrolled by
// hand and read by the suite's reader; rs274's own complaint is one line with the program line.
TEST(Cli, Rs274ReadsASubroutineAndALoopAsTheirUnrolledProgram) {
  if (std::system("command -v rs274 >/dev/null 2>&1") != 0) GTEST_SKIP() << "no rs274 (linuxcnc-uspace)";
  const std::string looped = write_temp("looped.ngc",
                                        "G21 G17 G90 G64 P0.01\n"
                                        "o100 sub\n"
                                        "  G91 G1 X#1 F600\n"
                                        "  G3 X0 Y10 R5\n"
                                        "  G90\n"
                                        "o100 endsub\n"
                                        "G0 X0 Y0 Z0\n"
                                        "o101 repeat [3]\n"
                                        "  o100 call [10]\n"
                                        "o101 endrepeat\n"
                                        "M2\n");
  const std::string unrolled = write_temp("unrolled.ngc",
                                          "G21 G17 G90 G64 P0.01\nG0 X0 Y0 Z0\n"
                                          "G1 X10 F600\nG3 X10 Y10 R5\nG1 X20\nG3 X20 Y20 R5\nG1 X30\nG3 X30 Y30 R5\n");
  const std::string common = " --variant chord-limited --period 0.001 --chord-tol 0.001 --quiet --json ";
  const std::string a = ::testing::TempDir() + "looped_" + std::to_string(getpid()) + ".json";
  const std::string b = ::testing::TempDir() + "unrolled_" + std::to_string(getpid()) + ".json";
  const Result ra = run("--interpreter rs274 --curve " + looped + common + a);
  const Result rb = run("--curve " + unrolled + common + b);
  ASSERT_EQ(ra.exit_code, 0) << ra.err;
  ASSERT_EQ(rb.exit_code, 0) << rb.err;
  const auto da = nlohmann::json::parse(read_file(a)), db = nlohmann::json::parse(read_file(b));
  ASSERT_EQ(da["runs"].size(), 6u);
  ASSERT_EQ(db["runs"].size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(da["runs"][i]["steps"], db["runs"][i]["steps"]) << i;
    EXPECT_NEAR(da["runs"][i]["arc_length_mm"].get<double>(), db["runs"][i]["arc_length_mm"].get<double>(), 1e-12) << i;
    EXPECT_NEAR(da["runs"][i]["chord_error_max_mm"].get<double>(), db["runs"][i]["chord_error_max_mm"].get<double>(),
                1e-15)
        << i;
    EXPECT_DOUBLE_EQ(da["runs"][i]["feed_mm_s"].get<double>(), 10.0);
  }
  EXPECT_NEAR(da["runs"][5]["arc_length_mm"].get<double>(), 5 * 3.14159265358979323846, 1e-9);
  expect_bad_input("--interpreter rs274 --variant taylor2 --period 0.001 --curve " +
                       write_temp("badarc.ngc", "G21 F600\nG1 X1\nG2 X5 Y0 I1 J0\nM2\n"),
                   "badarc.ngc:3: rs274: Radius to end of arc differs from radius to start");
  expect_bad_input("--interpreter rs274 --format dxf --variant taylor2 --period 0.001 --curve " + looped,
                   "--interpreter rs274 reads G-code: not with --format dxf");
}

// rs274 runs in a group of its own: a signal that ends the tool ends it too and removes its
// folder, even while an endless loop prints moves.
TEST(Cli, Rs274EndsWithTheToolOnASignal) {
  if (std::system("command -v rs274 >/dev/null 2>&1") != 0) GTEST_SKIP() << "no rs274 (linuxcnc-uspace)";
  const std::string loop =
      write_temp("endless.ngc", "G21 G90 F600\no100 while [1]\n  G1 X10\n  G1 X0\no100 endwhile\nM2\n");
  for (const int sig : {SIGTERM, SIGINT}) {
    const std::string tmp =
        ::testing::TempDir() + "rs274_signal_" + std::to_string(getpid()) + "_" + std::to_string(sig);
    std::filesystem::create_directories(tmp);
    const pid_t tool = fork();
    if (tool == 0) {
      setenv("TMPDIR", tmp.c_str(), 1);
      const std::string cmd = std::string("exec " NURBS_VERIFY_BIN
                                          " --interpreter rs274 --variant taylor2 "
                                          "--period 0.001 --quiet --curve ") +
                              loop + " >/dev/null 2>&1";
      execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    const std::string running = "pgrep -f '^rs274 -g " + tmp + "/' >/dev/null";
    bool started = false;
    for (int i = 0; i < 500 && !started; ++i) {
      started = std::system(running.c_str()) == 0;
      if (!started) usleep(20000);
    }
    ASSERT_TRUE(started) << "rs274 never ran in " << tmp;
    kill(tool, sig);
    int status = 0;
    waitpid(tool, &status, 0);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "ended by the signal it was sent: " << status;
    bool gone = false;  // its group was killed before the tool ended; its end is a moment later
    for (int i = 0; i < 100 && !gone; ++i) gone = std::system(running.c_str()) != 0 || (usleep(20000), false);
    EXPECT_TRUE(gone) << "rs274 outlived the tool";
    EXPECT_TRUE(std::filesystem::is_empty(tmp)) << "its folder is left in " << tmp;
    std::system(("pkill -KILL -f '^rs274 -g " + tmp + "/'").c_str());
    std::filesystem::remove_all(tmp);
  }
}

}  // namespace

namespace {

/// A fresh folder under the test's temporary directory.
std::string temp_folder(const std::string& name) {
  const std::string dir = ::testing::TempDir() + name + "_" + std::to_string(getpid());
  std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "'").c_str());
  return dir;
}

TEST(Cli, GeometryFilesTheJsonRecordsAreTheFilesWritten) {
  const std::string dir = temp_folder("geometry_names");
  const Result r = run("--curve " + toolpath("two-lobes-g52.ngc") +
                       " --variant taylor2 --feed 100 --period 0.001 --quiet --geometry " + dir + "/geom.csv --json " +
                       dir + "/out.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(read_file(dir + "/out.json"));
  ASSERT_EQ(doc["runs"].size(), 2u);
  EXPECT_EQ(doc["runs"][0]["geometry_file"], dir + "/geom-two-lobes-g52-1.csv");
  EXPECT_EQ(doc["runs"][1]["geometry_file"], dir + "/geom-two-lobes-g52-2.csv");
  for (const auto& run : doc["runs"])
    EXPECT_EQ(read_file(run["geometry_file"].get<std::string>()).rfind("u,x,y,z,curvature_per_mm", 0), 0u)
        << run["geometry_file"];
}

TEST(Cli, TwoToolpathsWithOneStemInDifferentFoldersKeepTheirOwnTraceAndTotals) {
  const std::string dir = temp_folder("same_stem");
  std::system(("mkdir -p '" + dir + "/a' '" + dir + "/b' && cp '" + toolpath("two-lobes-g52.ngc") + "' '" + dir +
               "/a/part.ngc' && cp '" + toolpath("two-lobes-g52.ngc") + "' '" + dir + "/b/part.ngc'")
                  .c_str());
  const Result r = run("--curve " + dir + "/a/part.ngc," + dir +
                       "/b/part.ngc --variant taylor2 --feed 100 --period 0.001 --quiet --trace " + dir +
                       "/t.csv --json " + dir + "/out.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(read_file(dir + "/out.json"));
  ASSERT_EQ(doc["runs"].size(), 4u);
  ASSERT_EQ(doc["paths"].size(), 2u);
  EXPECT_EQ(doc["paths"][0]["toolpath_file"], dir + "/a/part.ngc");
  EXPECT_EQ(doc["paths"][1]["toolpath_file"], dir + "/b/part.ngc");
  const std::string first = doc["paths"][0]["trace_file"], second = doc["paths"][1]["trace_file"];
  EXPECT_NE(first, second);
  for (const std::string& trace : {first, second}) {
    const auto segments = trace_column(read_file(trace), "segment");
    EXPECT_NE(std::find(segments.begin(), segments.end(), "1"), segments.end()) << trace;
    EXPECT_NE(std::find(segments.begin(), segments.end(), "2"), segments.end()) << trace;
  }
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(doc["runs"][i]["toolpath_file"], doc["paths"][i / 2]["toolpath_file"]) << i;
    EXPECT_EQ(doc["runs"][i]["segment"], i % 2 + 1) << i;
    EXPECT_EQ(doc["runs"][i]["trace_file"], doc["paths"][i / 2]["trace_file"]) << i;
  }
}

}  // namespace

namespace {

TEST(Cli, OutputsThatWouldDestroyAnInputOrEachOtherAreRefusedBeforeAnythingIsWritten) {
  const std::string dir = temp_folder("collide");
  std::system(("cp '" + curve("paper-table1") + "' '" + dir + "/c.json'").c_str());
  const std::string before = read_file(dir + "/c.json");
  const std::string run_c = "--curve " + dir + "/c.json --variant taylor2 --feed 100 --period 0.001 --quiet ";
  expect_bad_input(run_c + "--trace " + dir + "/c.json", "--trace: '" + dir + "/c.json' is the input file");
  expect_bad_input(run_c + "--json " + dir + "/c.json", "is the input file");
  expect_bad_input(run_c + "--geometry " + dir + "/c.json", "--geometry: '" + dir + "/c.json' is the input file");
  expect_bad_input(run_c + "--json " + dir + "/o.json --trace " + dir + "/o.json", "is the --json file");
  EXPECT_EQ(read_file(dir + "/c.json"), before);
  EXPECT_FALSE(std::ifstream(dir + "/o.json")) << "nothing is written when a call is refused";
  expect_bad_input(run_c + "--markdown /dev/full", "--markdown: cannot write '/dev/full'");
}

}  // namespace

namespace {

/// The paper curve with one change of its numbers, as a file.
std::string paper_variant(const std::string& name, const std::string& field, const nlohmann::json& value) {
  nlohmann::json doc = nlohmann::json::parse(read_file(curve("paper-table1")));
  doc[field] = value;
  doc["name"] = name;
  return write_temp(name + ".json", doc.dump());
}

TEST(Cli, ANonFinitePositionOrARunawayPeriodFailsWithoutAnyGate) {
  nlohmann::json knots = nlohmann::json::parse(read_file(curve("paper-table1")))["knots"];
  for (auto& k : knots) k = k.get<double>() * 1e300;
  const Result nan_run = run("--curve " + paper_variant("knots-1e300", "knots", knots) +
                             " --variant taylor2 --feed 100 --period 0.001 --quiet");
  EXPECT_EQ(nan_run.exit_code, 1) << nan_run.err;
  EXPECT_NE(nan_run.err.find("period 0: non-finite value"), std::string::npos) << nan_run.err;
  EXPECT_NE(nan_run.err.find("metric chord_error_max_mm is nan"), std::string::npos) << nan_run.err;
}

TEST(Cli, AChordToleranceBelowAnyMachinesResolutionIsRefused) {
  // 1e-300 mm ran for minutes (eq. 17's feed goes as sqrt(e_max)); 1e-6 mm is the floor.
  expect_bad_input(kPaper + "--variant chord-limited --chord-tol 1e-300 --feed 100 --period 0.001",
                   "chord tolerance 1e-300 mm is below kMinChordToleranceMm = 1e-06 mm");
  const Result finest = run(kPaper + "--variant chord-exact --chord-tol 1e-6 --feed 100 --period 0.001 --quiet");
  EXPECT_EQ(finest.exit_code, 0) << finest.err;
}

TEST(Cli, WeightsBeyondWhatADoubleResolvesAreRefused) {
  // A weight of 1e17 made the first period cover 20 mm (200 V T), and the reference then took minutes.
  expect_bad_input(
      "--curve " + paper_variant("weight-1e17", "weights", {1, 1, 1, 1e17, 1, 1, 1}) +
          " --variant taylor2 --feed 100 --period 0.001",
      "field 'weights', index 3, value 1e+17: weights span more than kMaxWeightRatio = 1e+14 (lightest 1)");
  // 1e14 itself is a curve like any other (every period within 2 V T, kMaxPeriodArcFactor).
  const Result heavy = run("--curve " + paper_variant("weight-1e14", "weights", {1, 1, 1, 1e14, 1, 1, 1}) +
                           " --variant taylor2 --feed 100 --period 0.001 --quiet");
  EXPECT_EQ(heavy.exit_code, 0) << heavy.err;
}

}  // namespace

namespace {

TEST(Cli, StressRefusesCountsAndIndicesThatDoNotFit) {
  for (const auto& [args, part] : std::vector<std::pair<std::string, std::string>>{
           {"--count -1", "--count: '-1' is not a whole number >= 0"},
           {"--count 99999999999999999999", "does not fit in 64 bits"},
           {"--count 0", "--count: 0 cases from --first 0 is no range of case indices"},
           {"--first 18446744073709551615 --count 2", "is no range of case indices"},
           {"--case -1", "--case: '-1' is not a whole number >= 0"},
           {"--seed 18446744073709551616", "--seed: '18446744073709551616' does not fit in 64 bits"},
           {"--threads 100000", "--threads: 100000 is more than 1024"},
           {"--plugin-time-limit nan", "--plugin-time-limit: 'nan' is not a time from 0 to 3600 s"},
           {"--plugin-time-limit 1e308", "'1e308' is not a time from 0 to 3600 s"},
           {"--variant taylor3", "unknown variant 'taylor3'"}}) {
    const Result r = run_tool(NURBS_STRESS_BIN, args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(part), std::string::npos) << args << ": " << r.err;
  }
  // The last cases of the index range end on 2 threads, and a --case above 2^63 runs that case.
  const Result last = run_tool(NURBS_STRESS_BIN, "--first 18446744073709551613 --count 2 --threads 2 --quiet");
  EXPECT_EQ(last.exit_code, 0) << last.err;
  EXPECT_NE(last.out.find("cases 18446744073709551613..18446744073709551614: 0 failed"), std::string::npos) << last.out;
  const Result high = run_tool(NURBS_STRESS_BIN, "--case 9223372036854775808 --variant taylor2 --quiet");
  EXPECT_EQ(high.exit_code, 0) << high.err;
  EXPECT_NE(high.out.find("case 9223372036854775808:"), std::string::npos) << high.out;
  const Result threads =
      run("--curve " + curve("line-3d") + " --variant taylor2 --feed 100 --period 0.001 --threads 100000");
  EXPECT_EQ(threads.exit_code, 2) << threads.err;
  EXPECT_NE(threads.err.find("--threads"), std::string::npos) << threads.err;
}

}  // namespace

namespace {

TEST(Cli, RunsThatCannotEndAreRefusedBeforeTheyStartWithTheEstimate) {
  expect_bad_input(kPaper + "--variant taylor2 --feed 100 --period 1e-12",
                   "paper-table1 at 100 mm/s, T = 1e-12 s: about 1.05e+12 periods (control polygon 104.912 mm / (V "
                   "T)), over the limit of 20000000 (--max-periods raises it)");
  expect_bad_input(kPaper + "--variant taylor2 --feed 1e-12 --period 0.001", "about 1.05e+17 periods");
  nlohmann::json huge = nlohmann::json::parse(read_file(curve("paper-table1")))["control_points"];
  for (auto& p : huge) p = {p[0].get<double>() * 1e306, p[1].get<double>() * 1e306};
  expect_bad_input("--curve " + paper_variant("coords-1e306", "control_points", huge) +
                       " --variant taylor2 --feed 100 --period 0.001",
                   "coords-1e306: the control polygon's length overflows a double");
  expect_bad_input(kPaper + "--variant taylor2 --feed 100 --period 0.001 --max-periods 100", "over the limit of 100");
  // Within the limit: taylor2 takes 516 periods, the estimate is 1,049.
  const Result within = run(kPaper + "--variant taylor2 --feed 100 --period 0.001 --max-periods 1100 --quiet");
  EXPECT_EQ(within.exit_code, 0) << within.err;
  // An estimate within the limit, a run that is not (a 1 nm tolerance slows chord-limited): it stops there,
  // saying where.
  const Result stopped =
      run(kPaper + "--variant chord-limited --chord-tol 1e-6 --feed 100 --period 0.001 --max-periods 1100 --quiet");
  EXPECT_EQ(stopped.exit_code, 1) << stopped.err;
  EXPECT_NE(stopped.err.find("chord-limited did not reach the end of the curve in 1100 periods (at u = 0.2104"),
            std::string::npos)
      << stopped.err;
  EXPECT_NE(stopped.err.find("of [0, 1]); --max-periods raises the limit"), std::string::npos) << stopped.err;
  // The 50-digit tier's work by its estimate (25 ms a knot span, 0.26 ms a period): 1.05e7
  // periods at 0.01 mm/s are some 2,700 s, over the default 600; the certified tier takes them.
  expect_bad_input(kPaper + "--variant taylor2 --feed 0.01 --period 0.001 --reference mp50",
                   "--reference mp50 would take about 2.73e+03 s (");
  expect_bad_input(kPaper + "--variant taylor2 --feed 100 --period 0.001 --reference mp50 --max-mp50-seconds 0.1",
                   "periods), over --max-mp50-seconds 0.1 (the certified tier measures it)");
}

}  // namespace

namespace {

/// The suite's own chord-limited run of the paper curve at 100 mm/s, as a stream CSV (t,x,y,z)
/// starting at C(0) = (10, 0); the first `keep` of its periods (all when 0).
std::string own_run_stream(const std::string& name, std::size_t keep = 0) {
  const std::string trace = ::testing::TempDir() + name + "-trace.csv";
  const Result r =
      run(kPaper + "--variant chord-limited --feed 100 --period 0.001 --chord-tol 0.001 --quiet --trace " + trace);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::istringstream in(read_file(trace));
  std::string line, out = "t,x,y,z\n0,10,0,0\n";
  std::getline(in, line);  // header
  for (std::size_t k = 0; std::getline(in, line) && (keep == 0 || k < keep); ++k) {
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string v; std::getline(fields, v, ',');) f.push_back(v);
    out += std::to_string((k + 1) * 1e-3) + "," + f[3] + "," + f[4] + "," + f[5] + "\n";
  }
  return write_temp(name + ".csv", out);
}

}  // namespace

TEST(Cli, ARecordedStreamIsMeasuredAndOneThatStopsShortFails) {
  const std::string stream = own_run_stream("own-paper");
  const std::string json = ::testing::TempDir() + "recorded.json", trace = ::testing::TempDir() + "recorded.csv";
  const Result r =
      run(kPaper + "--recorded " + stream + " --feed 100 --chord-tol 0.001 --json " + json + " --trace " + trace);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("recorded"), std::string::npos);
  const auto whole = nlohmann::json::parse(read_file(json));
  ASSERT_EQ(whole["runs"].size(), 1u);
  const auto& doc = whole["runs"][0];
  EXPECT_EQ(doc["variant"], "recorded");
  EXPECT_FALSE(doc.contains("eval_error_max_mm")) << "a stream commands no C(u) to evaluate";
  EXPECT_DOUBLE_EQ(doc["period_s"].get<double>(), 1e-3);  // the mean step of t
  EXPECT_LT(doc["contour_error_max_mm"].get<double>(), 1e-12);
  EXPECT_GT(doc["chord_error_max_mm"].get<double>(), 1.3e-3);  // the internal run's 1.34 um
  EXPECT_LT(doc["chord_error_max_mm"].get<double>(), 1.4e-3);
  EXPECT_EQ(doc["steps_over_tol"], 20);  // as the internal run: docs/paper.md
  EXPECT_EQ(doc["coverage"]["matched_by"], "geometry");
  EXPECT_EQ(whole["recorded"]["samples_outside_curves"], 0);
  EXPECT_TRUE(whole["recorded"]["failures"].empty());
  const std::string csv = read_file(trace);
  EXPECT_EQ(csv.rfind("k,x,y,z,u_foot,contour_mm,arc_mm,chord_mm,feed_mm_s,segment,state,step_mm,contour_mm_lo,"
                      "contour_mm_hi,arc_mm_lo,arc_mm_hi,chord_mm_lo,chord_mm_hi,tier\n",
                      0),
            0u);
  {  // every sample on the path: its distance enclosed, its upper end the contour figure, certified
    std::size_t on_path = 0;
    const auto rows = csv_rows(csv);
    for (std::size_t r = 1; r < rows.size(); ++r) {
      const auto& f = rows[r];
      const std::string row = "row " + std::to_string(r);
      ASSERT_EQ(f.size(), 19u) << row;
      if (f[10] != "path") continue;
      ++on_path;
      EXPECT_TRUE(std::stod(f[12]) <= std::stod(f[13]) && std::stod(f[13]) == std::stod(f[5])) << row;
      if (!f[7].empty()) EXPECT_TRUE(std::stod(f[16]) <= std::stod(f[17]) && std::stod(f[17]) == std::stod(f[7]));
      EXPECT_EQ(f[18], "certified") << row;
    }
    EXPECT_EQ(on_path, whole["recorded"]["samples_on_path"].get<std::size_t>());
  }

  const std::string short_stream = own_run_stream("own-paper-short", 320);  // 60 % of its 533 periods
  const Result stops = run(kPaper + "--recorded " + short_stream + " --feed 100 --quiet");
  EXPECT_EQ(stops.exit_code, 1);
  EXPECT_NE(stops.err.find("the stream stops"), std::string::npos) << stops.err;
  EXPECT_NE(stops.err.find("sample 321"), std::string::npos) << stops.err;
}

// A stream's samples are a run's periods: --max-periods caps them before any is measured; a
// figure that is not finite (the eq. 14 estimate at T = 1e300 s) fails the run by name, never
// a null with exit 0.
TEST(Cli, ARecordedStreamOverTheCapOrWithANonFiniteFigureFails) {
  const std::string stream = own_run_stream("own-paper-cap", 40);
  expect_bad_input(kPaper + "--recorded " + stream + " --feed 100 --max-periods 40",
                   "own-paper-cap.csv: 41 samples, over the limit of 40 periods a run (--max-periods raises it)");
  const std::string json = ::testing::TempDir() + "recorded-1e300.json";
  std::istringstream rows(read_file(stream));
  std::string untimed;  // the same samples without t, so that --period gives the period
  for (std::string row; std::getline(rows, row);) untimed += row.substr(row.find(',') + 1) + "\n";
  const Result huge = run(kPaper + "--recorded " + write_temp("untimed.csv", untimed) +
                          " --feed 100 --period 1e300 --quiet --json " + json);
  EXPECT_EQ(huge.exit_code, 1) << huge.err;
  EXPECT_NE(huge.err.find("metric chord_estimate_max_mm is inf"), std::string::npos) << huge.err;
}

// --recorded is a source of the one command line: listed in --help, and the options of the
// other side refused beside it (and its own without it), each one line and exit 2.
TEST(Cli, TheRecordedSourceIsOneOptionOfTheOneCommandLine) {
  const Result help = run("--help");
  ASSERT_EQ(help.exit_code, 0);
  for (const char* option : {"--recorded", "--columns", "--coverage-tol", "--max-contour-error", "--plugin"})
    EXPECT_NE(help.out.find(option), std::string::npos) << option;
  const std::string two = write_temp("two-samples.csv", "x,y\n10,0\n10.1,0\n");
  const std::string rec = kPaper + "--recorded " + two + " --period 0.001 --feed 100 ";
  expect_bad_input(rec + "--variant taylor2", "--recorded: --variant and --plugin");
  expect_bad_input(rec + "--plugin " NURBS_C_PLUGIN, "--recorded: --variant and --plugin");
  expect_bad_input(rec + "--scalar float", "--recorded: --scalar");
  expect_bad_input(rec + "--start-feed 10", "--recorded: --start-feed");
  expect_bad_input(rec + "--shard 0/2", "--recorded: --shard and --run");
  expect_bad_input(rec + "--run 0", "--recorded: --shard and --run");
  expect_bad_input(kPaper + "--recorded " + two + " --period 0.001 --feed 100,200", "--recorded: one --feed");
  expect_bad_input(kPaper + "--recorded " + two + " --period 0.001,0.002 --feed 100", "--recorded: one --period");
  expect_bad_input(kPaper + "--variant taylor2 --feed 100 --period 0.001 --columns x,y", "they need --recorded");
  expect_bad_input(kPaper + "--variant taylor2 --feed 100 --period 0.001 --max-contour-error 1", "need --recorded");
  expect_bad_input(kPaper + "--feed 100 --period 0.001", "--variant or --plugin is required");
  expect_bad_input(kPaper + "--variant taylor2 --period 0.001", "--feed is required");
}

TEST(Cli, BadRecordedStreamsAreOneLineNamingTheFileRowAndValue) {
  const std::string nan = write_temp("nan.csv", "x,y\n10,0\nnan,1\n");
  expect_bad_input(kPaper + "--recorded " + nan + " --period 0.001 --feed 100", "nan.csv:3: column x: 'nan'");
  const std::string uneven = write_temp("uneven.csv", "t,x,y\n0,10,0\n0.001,10.1,0\n0.0035,10.2,0\n");
  expect_bad_input(kPaper + "--recorded " + uneven + " --period 0.001 --feed 100", "uneven.csv:4: t steps by 0.0025");
  const std::string one = write_temp("one.csv", "x,y\n10,0\n");
  expect_bad_input(kPaper + "--recorded " + one + " --period 0.001 --feed 100", "1 samples");
  expect_bad_input(kPaper + "--recorded " + one + " --columns tag,v --period 0.001 --feed 100",
                   "--columns has no x and y columns");
  const std::string two = write_temp("two.csv", "x,y\n10,0\n10.1,0\n");
  expect_bad_input(kPaper + "--recorded " + two + " --feed 100", "no period");
  expect_bad_input(kPaper + "--recorded " + two + " --period -1 --feed 100", "--period");
  // The paper's curve file has no F word: a feed is needed.
  expect_bad_input(kPaper + "--recorded " + two + " --period 0.001", "no feed");
  expect_bad_input(kPaper + "--recorded " + two + " --period 0.001 --feed 100 --json " + two, "two.csv");
  EXPECT_EQ(read_file(two), "x,y\n10,0\n10.1,0\n");  // the input is not overwritten
}

// The C plug-in bounds its arc by its own blossoms: on issue 32's curl (a loop inside one 0.2 mm
// period) it passes the 3 V_k T gate, and eq. 10 alone cuts the loop off.
TEST(Cli, TheCPluginKeepsItsArcsOnACurlInsideOnePeriod) {
  const std::string curl = write_temp(
      "curl-in-one-period.json",
      "{\"name\":\"curl-in-one-period\",\"degree\":2,\"units\":\"mm\",\"knots\":[0.0,0.0,0.0,0.007084607962751011,0"
      ".1544639637093853,0.15931642051267925,0.23036174427690626,0.25081174954148255,0.3220858353187509"
      ",0.6686523557051949,0.7199775789942204,0.8867437588691455,1.0,1.0,1.0],\"control_points\":[[0.2668"
      "7972336870774,-0.13213171429682047,0.2007540474859836],[0.28425264155954305,0.1441409393298094,-"
      "0.1331046184934062],[-0.15771454875800697,0.322705027971886,0.0],[-0.2609049457904414,0.35185782"
      "29623342,-0.09006750881906511],[0.20625645572052587,-0.23513416778452653,-0.21220451451945396],["
      "-0.2137510328613508,-0.29107130059150893,-0.06263535660119426],[-0.3595393496427666,-0.238912809"
      "4285941,-0.2735594811520105],[-0.3595393496427666,-0.2389128094285941,-0.2735594811520105],[-0.1"
      "0738029938222698,-0.3077946818063698,-0.2377560767686568],[-0.2411017349145685,-0.32888620273312"
      "946,-0.0],[0.10393853699737632,0.24565215101584967,0.0],[-0.10109912529457651,-0.359052860617397"
      "66,-0.0]],\"weights\":[0.665436576364629,3.1962642895252946,17.724687178726878,1.0,0.0415120146408"
      "41984,0.349014329148134,0.05098769791374861,9.014339274618013,0.14765464687606136,1.0,1.28782883"
      "49599472,1.0]}");
  const std::string args = "--curve " + curl + " --feed 200 --period 0.001 --chord-tol 0.0005 --quiet --variant ";
  const Result safeguarded = run(args + "plugin:" NURBS_C_PLUGIN);
  EXPECT_EQ(safeguarded.exit_code, 0) << safeguarded.err;
  const Result bare = run(args + "plugin:" NURBS_C_PLUGIN ":c-taylor2-bare");
  EXPECT_EQ(bare.exit_code, 1) << bare.err;
  EXPECT_NE(bare.err.find("x its V T of 0.2 mm (limit 3 x)"), std::string::npos) << bare.err;
}

// Every output name comes from the plan's one list of runs: a plug-in run's trace is checked
// against the inputs and the other outputs like every run's, before anything is written.
TEST(Cli, APluginRunsTraceThatCollidesWithAnOutputIsRefusedBeforeAnythingIsWritten) {
  const std::string dir = ::testing::TempDir() + "plugin-trace";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string base = dir + "/t.csv", json = dir + "/t-paper-table1-c-taylor2-f100-T0.001-double.csv";
  const std::string args = kPaper + "--variant taylor2 --plugin " NURBS_C_PLUGIN " --feed 100 --period 0.001 --quiet";
  const Result collides = run(args + " --trace " + base + " --json " + json);
  EXPECT_EQ(collides.exit_code, 2) << collides.err;
  EXPECT_NE(collides.err.find(json), std::string::npos) << collides.err;
  EXPECT_FALSE(std::filesystem::exists(json)) << "nothing is written";
  EXPECT_FALSE(std::filesystem::exists(dir + "/t-paper-table1-taylor2-f100-T0.001-double.csv"));
  // Apart, both traces are written, the plug-in's under its own name, as the JSON records.
  const Result apart = run(args + " --trace " + base + " --json " + dir + "/runs.json");
  ASSERT_EQ(apart.exit_code, 0) << apart.err;
  const auto runs = nlohmann::json::parse(read_file(dir + "/runs.json"))["runs"];
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[1]["trace_file"], json);
  EXPECT_GT(read_file(json).size(), 1000u);
  EXPECT_GT(read_file(dir + "/t-paper-table1-taylor2-f100-T0.001-double.csv").size(), 1000u);
}

// Each trace file is one run unit's: two runs of one configuration (--feed 100,100) get two
// files, and so do curve "p" under plug-in "c-taylor2" beside curve "p-c" under taylor2, whose
// names would otherwise be one; a program of several moves run once keeps the name it was given.
TEST(Cli, EveryTraceFileIsOneRunsAndOneTraceKeepsItsName) {
  const std::string dir = ::testing::TempDir() + "trace-names";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto traces = [&](const std::string& args) {
    const std::string json = dir + "/runs.json";
    const Result r = run(args + " --period 0.001 --quiet --json " + json + " --trace " + dir + "/t.csv");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::set<std::string> files;
    std::size_t runs = 0;
    const auto doc = nlohmann::json::parse(read_file(json));
    for (const auto& one_run : doc["runs"]) ++runs, files.insert(one_run["trace_file"].get<std::string>());
    for (const auto& f : files) EXPECT_GT(read_file(f).size(), 100u) << f;
    return std::make_pair(runs, files);
  };
  const auto [twice, twice_files] = traces(kPaper + "--variant taylor2 --feed 100,100");
  EXPECT_EQ(twice, 2u);
  EXPECT_EQ(twice_files.size(), 2u);
  auto curve_named = [&](const std::string& name) {
    auto doc = nlohmann::json::parse(read_file(curve("paper-table1")));
    doc["name"] = name;
    const std::string path = dir + "/" + name + ".json";
    std::ofstream(path) << doc.dump();
    return path;
  };
  const auto [four, four_files] = traces("--curve " + curve_named("p") + " --curve " + curve_named("p-c") +
                                         " --variant taylor2 --plugin " NURBS_C_PLUGIN " --feed 100");
  EXPECT_EQ(four, 4u);
  EXPECT_EQ(four_files.size(), 4u);
  std::ofstream(dir + "/two.ngc") << "G21 G90 F600\nG1 X10 Y0\nG1 X10 Y10\nM2\n";
  const auto [one, one_files] = traces("--curve " + dir + "/two.ngc --variant taylor2");
  EXPECT_EQ(one, 2u);  // a run a move, one trace for the program
  ASSERT_EQ(one_files.size(), 1u);
  EXPECT_EQ(*one_files.begin(), dir + "/t.csv");
}

TEST(Cli, ACPluginAgreesWithTheBuiltInTaylor2AndIsNamedByItsDigest) {
  // The paper curve, and the butterfly at 100 mm/s where the safeguards shape periods.
  for (const std::string& args : {kPaper + "--feed 30,100", "--curve " + curve("butterfly") + " --feed 100"}) {
    const std::string json = ::testing::TempDir() + "plugin.json";
    const Result r = run(args + " --variant taylor2,plugin:" NURBS_C_PLUGIN " --period 0.001 --quiet --json " + json);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto runs = nlohmann::json::parse(read_file(json))["runs"];
    ASSERT_EQ(runs.size() % 2, 0u);
    for (const auto& mine : runs) {
      if (mine["variant"] != "c-taylor2") continue;
      EXPECT_EQ(mine["plugin"]["name"], "c-taylor2");
      EXPECT_EQ(mine["plugin"]["sha256"].get<std::string>().size(), 64u);
      EXPECT_EQ(mine["plugin"]["file"], NURBS_C_PLUGIN);
      const auto& builtin = *std::find_if(runs.begin(), runs.end(), [&](const auto& x) {
        return x["variant"] == "taylor2" && x["feed_mm_s"] == mine["feed_mm_s"];
      });
      EXPECT_EQ(mine["steps"], builtin["steps"]) << args;
      EXPECT_NEAR(mine["chord_error_max_mm"].get<double>(), builtin["chord_error_max_mm"].get<double>(), 1e-12);
      EXPECT_LT(mine["eval_error_max_mm"].get<double>(), 1e-12);
    }
  }
}

TEST(Cli, APluginThatCannotBeUsedIsRefusedSayingWhy) {
  const std::string paper = kPaper + "--feed 100 --period 0.001 --variant plugin:";
  expect_bad_input(paper + "/nonexistent/x.so", "cannot read the plug-in");
  expect_bad_input(paper + NURBS_NO_ENTRY_PLUGIN, "no symbol nurbs_plugin_entry");
  expect_bad_input(paper + NURBS_BAD_PLUGIN ":old-abi", "ABI version 0, this suite loads 1 to 2");
  expect_bad_input(paper + NURBS_BAD_PLUGIN ":nonesuch", "no interpolator named 'nonesuch'");
  expect_bad_input(paper + NURBS_BAD_PLUGIN ":refuses", "create() refused the run: this interpolator refuses");
}

TEST(Cli, APluginThatMisbehavesFailsNamingThePeriod) {
  const std::string paper = kPaper + "--feed 100 --period 0.001 --quiet --variant plugin:" NURBS_BAD_PLUGIN ":";
  for (const auto& [name, message] :
       std::vector<std::pair<std::string, std::string>>{{"backwards", "period 50: u goes from"},
                                                        {"nan", "period 50: non-finite value"},
                                                        {"never-ends", "did not finish within"},
                                                        {"off-curve", "commanded position off C(u) by"},
                                                        {"stops-short", "the run stops short of the curve's end"},
                                                        {"finishes", "no period: the run never moved"}}) {
    const Result r = run(paper + name);
    EXPECT_EQ(r.exit_code, 1) << name << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << name << ": " << r.err;
  }
}

// A plug-in's name is untrusted input: it names runs, traces and benchmarks, so a name that
// cannot be a file-name part, or that another source already goes by, is refused in every tool.
TEST(Cli, APluginNamedLikeAnotherSourceOrUnfitForAFileNameIsRefused) {
  const std::string paper = kPaper + "--feed 100 --period 0.001 --quiet ";
  expect_bad_input(paper + "--variant taylor2 --plugin " NURBS_BAD_PLUGIN ":as-taylor2",
                   "calls itself 'taylor2', the name of a built-in one");
  expect_bad_input(paper + "--plugin " NURBS_C_PLUGIN " --plugin " NURBS_C_PLUGIN,
                   "both interpolators call themselves 'c-taylor2'");
  expect_bad_input(paper + "--plugin " NURBS_BAD_PLUGIN ":bad-name", "its name holds '/' at character 4");
  const std::string fifo = ::testing::TempDir() + "plugin-fifo.so";
  std::filesystem::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  expect_bad_input(paper + "--plugin " + fifo, "the plug-in is not a regular file");
  const Result stress = run_tool(NURBS_STRESS_BIN, "--count 3 --plugin " NURBS_BAD_PLUGIN ":as-taylor2");
  EXPECT_EQ(stress.exit_code, 2) << stress.err;
  EXPECT_NE(stress.err.find("the name of a built-in one"), std::string::npos) << stress.err;
}

TEST(Cli, ACrashingPluginUnderIsolateIsReportedAndTheNextRunGoesOn) {
  const std::string json = ::testing::TempDir() + "isolate.json";
  const Result r = run(kPaper +
                       "--feed 100 --period 0.001 --quiet --isolate --variant plugin:" NURBS_BAD_PLUGIN
                       ":crash,plugin:" NURBS_C_PLUGIN " --json " +
                       json);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  // Its signal (SIGSEGV); under the sanitizers their handler reports it and exits instead.
  EXPECT_NE(r.err.find("in period 50 (--isolate)"), std::string::npos) << r.err;
  const auto runs = nlohmann::json::parse(read_file(json))["runs"];
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0]["steps"], 50);  // measured up to the crash
  EXPECT_EQ(runs[1]["variant"], "c-taylor2");
  EXPECT_EQ(runs[1]["steps"], 516);
}

// A plug-in call that never returns is its run's fault naming the period, and the next run goes
// on, in process and under --isolate; one that calls exit() ends no tool silently: in process
// the tool exits 1 naming the call and period, under --isolate the child is that run's fault.
TEST(Cli, APluginCallThatNeverReturnsOrExitsIsStoppedNamingThePeriod) {
  const std::string paper = kPaper + "--feed 100 --period 0.001 --quiet --plugin-time-limit 1 ";
  const std::string hangs = "step() did not return within 1 s in period 50";
  for (const std::string isolate : {"", "--isolate "}) {
    const std::string json = ::testing::TempDir() + "hangs" + (isolate.empty() ? "" : "-isolated") + ".json";
    const Result r =
        run(paper + isolate + "--plugin " NURBS_BAD_PLUGIN ":hangs --plugin " NURBS_C_PLUGIN " --json " + json);
    EXPECT_EQ(r.exit_code, 1) << isolate << r.err;
    EXPECT_NE(r.err.find("hangs: " + hangs), std::string::npos) << r.err;
    const auto runs = nlohmann::json::parse(read_file(json))["runs"];
    ASSERT_EQ(runs.size(), 2u) << isolate;
    EXPECT_EQ(runs[0]["steps"], 50) << isolate;  // measured up to the call
    EXPECT_EQ(runs[1]["variant"], "c-taylor2");
    EXPECT_EQ(runs[1]["steps"], 516) << isolate;  // the next run went on
  }
  const Result in_process = run(paper + "--plugin " NURBS_BAD_PLUGIN ":exits");
  EXPECT_EQ(in_process.exit_code, 1) << in_process.err;
  EXPECT_NE(in_process.err.find("nurbs-verify: FAIL exits: step() called exit() in period 50"), std::string::npos)
      << in_process.err;
  EXPECT_NE(in_process.err.find("--isolate runs each in a child"), std::string::npos) << in_process.err;
  const std::string json = ::testing::TempDir() + "exits-isolated.json";
  const Result isolated =
      run(paper + "--isolate --plugin " NURBS_BAD_PLUGIN ":exits --plugin " NURBS_C_PLUGIN " --json " + json);
  EXPECT_EQ(isolated.exit_code, 1) << isolated.err;
  EXPECT_NE(isolated.err.find("exits: step() called exit() in period 50 (--isolate"), std::string::npos)
      << isolated.err;
  const auto runs = nlohmann::json::parse(read_file(json))["runs"];
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0]["steps"], 50);
  EXPECT_EQ(runs[1]["steps"], 516);
}

// nurbs-stress: a case whose call never returns fails naming it and the sweep goes on to the
// next; exit() inside the plug-in ends the sweep with one line.
TEST(Cli, StressGoesOnPastAPluginCallThatNeverReturns) {
  const Result hangs = run_tool(NURBS_STRESS_BIN, "--count 3 --threads 2 --quiet --plugin-time-limit 1 --plugin " +
                                                      std::string(NURBS_BAD_PLUGIN) + ":hangs --json " +
                                                      ::testing::TempDir() + "stress-hangs.json");
  EXPECT_EQ(hangs.exit_code, 1) << hangs.err;
  EXPECT_NE(hangs.out.find("hangs: step() did not return within 1 s in period 50"), std::string::npos) << hangs.out;
  const auto doc = nlohmann::json::parse(read_file(::testing::TempDir() + "stress-hangs.json"));
  EXPECT_EQ(doc["cases"]["count"], 3);
  EXPECT_EQ(doc["failed_cases"], 3) << "each case failed, none was lost";
  EXPECT_NE(hangs.out.find(":hangs --plugin-time-limit 1"), std::string::npos) << "the replay keeps the limit";
  const Result exits = run_tool(NURBS_STRESS_BIN, "--count 2 --threads 2 --quiet --plugin-time-limit 1 --plugin " +
                                                      std::string(NURBS_BAD_PLUGIN) + ":exits");
  EXPECT_EQ(exits.exit_code, 1) << exits.err;
  EXPECT_NE(exits.err.find("nurbs-stress: FAIL exits: step() called exit() in period 50"), std::string::npos)
      << exits.err;
  EXPECT_EQ(std::count(exits.err.begin(), exits.err.end(), '\n'), 1) << "one line: " << exits.err;
}

// A plug-in whose geometry is sound and that mallocs in every step() passes on the geometry, its
// allocations reported as their own figure (the same count in nurbs-stress and nurbs-verify);
// --fail-on-allocations makes them failures.
TEST(Cli, StressCountsAPluginsMallocsApartFromItsGeometry) {
  const std::string json = ::testing::TempDir() + "stress-allocating.json";
  const Result r =
      run_tool(NURBS_STRESS_BIN, "--count 30 --threads 2 --quiet --plugin " NURBS_ALLOCATING_PLUGIN " --json " + json);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto a = nlohmann::json::parse(read_file(json))["figures"]["plugin_allocations"]["allocating-taylor2"];
  EXPECT_EQ(a["runs"], 60);  // each case and its curl companion
  if (NURBS_COUNTS_C_ALLOCATIONS) {
    EXPECT_EQ(a["counted"], "malloc");
    EXPECT_EQ(a["runs_allocating"], 60);
    EXPECT_EQ(a["allocations"], a["periods"]) << "one malloc a period";
    EXPECT_NE(r.out.find("allocating-taylor2 allocated in step() in 60 of 60 runs"), std::string::npos) << r.out;
    const Result strict = run_tool(NURBS_STRESS_BIN, "--count 30 --threads 2 --quiet --fail-on-allocations --plugin " +
                                                         std::string(NURBS_ALLOCATING_PLUGIN));
    EXPECT_EQ(strict.exit_code, 1) << strict.out;
    EXPECT_NE(strict.out.find("allocating-taylor2: "), std::string::npos) << strict.out;
    EXPECT_NE(strict.out.find(" heap allocations in "), std::string::npos) << strict.out;
  }
  const std::string verify_json = ::testing::TempDir() + "verify-allocating.json";
  const Result v =
      run(kPaper +
          "--feed 100 --period 0.001 --quiet --plugin " NURBS_ALLOCATING_PLUGIN " --plugin " NURBS_C_PLUGIN " --json " +
          verify_json);
  EXPECT_EQ(v.exit_code, 0) << v.err;
  const auto runs = nlohmann::json::parse(read_file(verify_json))["runs"];
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0]["plugin"]["step_allocations"], NURBS_COUNTS_C_ALLOCATIONS ? 516 : 0);
  EXPECT_EQ(runs[1]["plugin"]["step_allocations"], 0);
}

// A planner plug-in (ABI 2, examples/plugin-c's c-taylor2-scurve) is held to the lookahead's rules:
// the limits it keeps must be given, and are measured; one it does not keep is refused.
TEST(Cli, APlannerPluginIsHeldToTheLimitsItKeeps) {
  const std::string planner = " --plugin " NURBS_C_PLUGIN ":c-taylor2-scurve";
  const std::string paper = kPaper + "--feed 100 --period 0.001 --quiet";
  const std::string json = ::testing::TempDir() + "planner.json";
  const Result r = run(paper + planner + " --accel 1000 --jerk 100000 --start-feed 20 --end-feed 10 --json " + json);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto run0 = nlohmann::json::parse(read_file(json))["runs"][0];
  EXPECT_LE(run0["accel_max_mm_s2"].get<double>(), 1010.0);
  EXPECT_GE(run0["accel_max_mm_s2"].get<double>(), 900.0) << "it ramps at its limit";
  EXPECT_LE(run0["jerk_max_mm_s3"].get<double>(), 105000.0);
  EXPECT_NEAR(run0["start_feed_mm_s"].get<double>(), 20.0, 1.0);
  EXPECT_NEAR(run0["end_feed_mm_s"].get<double>(), 10.0, 1.0);
  EXPECT_GT(run0["duration_s"].get<double>(), run0["time_bound_s"].get<double>()) << "no faster than the bound";
  for (const auto& [options, why] : std::vector<std::pair<std::string, std::string>>{
           {"", "keeps an acceleration limit: give --accel"},
           {" --accel 1000", "keeps a jerk limit: give --jerk"},
           {" --accel 1000 --jerk 100000 --normal-accel 500", "keeps no normal-acceleration limit (--normal-accel"}}) {
    const Result refused = run(paper + planner + options);
    EXPECT_EQ(refused.exit_code, 2) << options << ": " << refused.err;
    EXPECT_NE(refused.err.find("the planner c-taylor2-scurve " + why), std::string::npos) << refused.err;
  }
  // nurbs-stress hands it each case's lookahead bounds and start and end feeds, and holds its
  // periods to the arc rule as nurbs-verify does: on case 0 (weights 1e-3..1e3) its period 7
  // covers 21 V T, which nurbs-verify fails too (period 6 of its run, 22 x, and A and J far over).
  const Result stress = run_tool(NURBS_STRESS_BIN, "--case 0 --quiet --plugin " NURBS_C_PLUGIN ":c-taylor2-scurve");
  EXPECT_EQ(stress.exit_code, 1) << stress.out << stress.err;
  EXPECT_NE(stress.out.find("c-taylor2-scurve: period 7 covers an arc of"), std::string::npos) << stress.out;
}

// nurbs-stress holds a plug-in to nurbs-verify's rules: a planner's periods to the arc rule (one
// that crosses the curve in 2 periods passed, 0 of 200 failing) and to its start feed and
// acceleration (one at full feed from its first period passed), and the one-ulp flag is
// excused only where u_end is the next double after u_start (half-domain steps carrying it passed).
TEST(Cli, StressHoldsAPluginsPlansAndFlagsToTheArcRule) {
  for (const auto& [mode, part] :
       std::vector<std::pair<std::string, std::string>>{{"leaps", "leaps: period 1 covers an arc of"},
                                                        {"flies", "(the start feed), a change over A T"},
                                                        {"flags-ulp", "flags-ulp: period 1 covers an arc of"}}) {
    const Result r = run_tool(NURBS_STRESS_BIN,
                              "--count 4 --threads 2 --quiet --plugin " + std::string(NURBS_BAD_PLUGIN) + ":" + mode);
    EXPECT_EQ(r.exit_code, 1) << mode << ": " << r.err;
    EXPECT_NE(r.out.find(part), std::string::npos) << mode << ": " << r.out;
    EXPECT_NE(r.out.find("cases 0..3: 4 failed"), std::string::npos) << mode << ": " << r.out;
  }
}

// ABI 2: a plug-in says why in its period's message, which reaches the failure and the JSON; what
// it prints on stdout is counted and kept out of the tool's table; a version-1 plug-in still runs.
TEST(Cli, APluginsMessagesReachTheResultAndItsPrintsStayOutOfTheTable) {
  const std::string paper = kPaper + "--feed 100 --period 0.001 ";
  const Result why = run(paper + "--quiet --plugin " NURBS_BAD_PLUGIN ":says-why");
  EXPECT_EQ(why.exit_code, 1);
  EXPECT_NE(why.err.find("period 50: step() returned 7: the span at u = 0.25 has no tangent"), std::string::npos)
      << why.err;
  const Result stress = run_tool(
      NURBS_STRESS_BIN, "--count 1 --threads 1 --quiet --class classic --plugin " NURBS_BAD_PLUGIN ":says-why");
  EXPECT_NE(stress.out.find(": the span at u = "), std::string::npos) << stress.out;
  const std::string json = ::testing::TempDir() + "chatty.json";
  const Result chatty = run(paper + "--plugin " NURBS_BAD_PLUGIN ":chatty --json " + json);
  EXPECT_NE(chatty.out.find("chatty"), std::string::npos) << "its table row: " << chatty.out;
  EXPECT_EQ(chatty.out.find("chatty: period"), std::string::npos) << "its prints: " << chatty.out;
  const auto p = nlohmann::json::parse(read_file(json))["runs"][0]["plugin"];
  EXPECT_EQ(p["printed_lines"], 200) << "one line a period";
  EXPECT_EQ(p["printed"][0], "chatty: period 0 at u = 0");
  EXPECT_EQ(p["message_count"], 4);  // periods 0, 50, 100, 150
  EXPECT_EQ(p["messages"][1]["period"], 50);
  EXPECT_EQ(p["messages"][1]["text"], "period 50: still here");
  const Result isolated = run(paper + "--isolate --plugin " NURBS_BAD_PLUGIN ":chatty --json " + json);
  EXPECT_EQ(isolated.out.find("chatty: period"), std::string::npos) << "its child's prints: " << isolated.out;
  EXPECT_EQ(nlohmann::json::parse(read_file(json))["runs"][0]["plugin"]["printed_lines"], 200) << isolated.err;
  const Result stress_chatty =
      run_tool(NURBS_STRESS_BIN, "--count 2 --threads 2 --quiet --plugin " NURBS_BAD_PLUGIN ":chatty");
  EXPECT_EQ(("\n" + stress_chatty.out).find("\nchatty: period"), std::string::npos)
      << "a line of its own: " << stress_chatty.out;
  EXPECT_NE(stress_chatty.out.find("the plug-ins printed "), std::string::npos) << stress_chatty.out;
  const Result v1 = run(paper + "--quiet --plugin " NURBS_BAD_PLUGIN ":abi-1 --json " + json);
  EXPECT_EQ(nlohmann::json::parse(read_file(json))["runs"][0]["steps"], 200) << v1.err;
}

// A library that ends the process while it is loaded ends no tool with exit 0: in process the
// exit() is a one-line failure; under --isolate it is loaded only in a child, and how that child
// ended is the refusal (exit 2). So is a create() refused the 10 GiB it asks for there.
TEST(Cli, APluginThatEndsTheProcessWhileLoadingIsRefused) {
  const std::string paper = kPaper + "--feed 100 --period 0.001 --quiet ";
  const Result here = run(paper + "--plugin " NURBS_EXITS_ON_LOAD);
  EXPECT_EQ(here.exit_code, 1) << here.err;
  EXPECT_NE(here.err.find("libexits_on_load.so: loading it called exit()"), std::string::npos) << here.err;
  const Result exits = run(paper + "--isolate --plugin " NURBS_EXITS_ON_LOAD);
  EXPECT_EQ(exits.exit_code, 2) << exits.err;
  EXPECT_NE(exits.err.find("loading it called exit() (--isolate"), std::string::npos) << exits.err;
  const Result aborts = run(paper + "--isolate --plugin " NURBS_ABORTS_ON_LOAD);
  EXPECT_EQ(aborts.exit_code, 2) << aborts.err;
  EXPECT_NE(aborts.err.find("loading it crashed with signal 6"), std::string::npos) << aborts.err;
  if (NURBS_COUNTS_C_ALLOCATIONS) {  // no address-space limit beside a sanitizer's shadow memory
    const Result hogs = run(paper + "--isolate --plugin " NURBS_BAD_PLUGIN ":hogs");
    EXPECT_EQ(hogs.exit_code, 2) << hogs.err;
    EXPECT_NE(hogs.err.find("create() refused the run: could not allocate 10 GiB"), std::string::npos) << hogs.err;
  }
}

// A plug-in's prints from its constructor, its entry and a thread of its own are counted with
// the rest and never reach the tool's output: --json /dev/stdout stays JSON, the table stays a
// table, nurbs-stress's lines stay its own.
TEST(Cli, APluginsPrintsOutsideItsCallsStayOutOfTheToolsOutput) {
  const std::string paper = kPaper + "--feed 100 --period 0.001 ";
  const Result json = run(paper + "--quiet --json /dev/stdout --plugin " NURBS_LOUD_PLUGIN ":chatty");
  EXPECT_EQ(json.exit_code, 1) << json.err;  // its positions are off the curve
  const auto doc = nlohmann::json::parse(json.out, nullptr, false);
  ASSERT_FALSE(doc.is_discarded()) << "stdout is no JSON: " << json.out.substr(0, 300);
  const auto& plugin = doc["runs"][0]["plugin"];
  EXPECT_GE(plugin["printed_lines"], 200) << "its run's lines (and its thread's meanwhile)";
  bool run_line = false;
  for (const auto& line : plugin["printed"]) {
    const std::string text = line.get<std::string>();
    run_line = run_line || text == "chatty: period 0 at u = 0";
    EXPECT_NE(text.rfind("loud: loaded", 0) == 0 || text.rfind("loud: entry", 0) == 0, true)
        << "its library's loading is no run's: " << text;
  }
  EXPECT_TRUE(run_line) << plugin.dump();
  const Result table = run(paper + "--plugin " NURBS_LOUD_PLUGIN ":chatty");
  EXPECT_NE(table.out.find("chatty"), std::string::npos) << table.out;
  EXPECT_EQ(table.out.find("loud:"), std::string::npos) << table.out;
  const Result stress =
      run_tool(NURBS_STRESS_BIN, "--count 2 --threads 1 --quiet --plugin " NURBS_LOUD_PLUGIN ":chatty");
  EXPECT_EQ(("\n" + stress.out).find("\nloud: "), std::string::npos) << "a line of its own: " << stress.out;
  EXPECT_NE(stress.out.find("the plug-ins printed "), std::string::npos) << stress.out;
}

// A library the loader would map past its file's end (an interrupted copy: SIGBUS on first touch)
// or one built for another machine is refused before dlopen, naming why (exit 2).
TEST(Cli, ATruncatedOrForeignLibraryIsRefusedBeforeItIsLoaded) {
  const std::string whole = read_file(NURBS_C_PLUGIN);
  ASSERT_GT(whole.size(), 9000u);
  const std::string truncated = write_temp("truncated_taylor2.so", whole.substr(0, 9000));
  const std::string paper = kPaper + "--feed 100 --period 0.001 --quiet ";
  const Result verify = run(paper + "--plugin " + truncated);
  EXPECT_EQ(verify.exit_code, 2) << verify.err;
  EXPECT_NE(verify.err.find("of a file of 9000 bytes: the file is truncated"), std::string::npos) << verify.err;
  const Result stress = run_tool(NURBS_STRESS_BIN, "--count 1 --plugin " + truncated);
  EXPECT_EQ(stress.exit_code, 2) << stress.err;
  EXPECT_NE(stress.err.find("the file is truncated"), std::string::npos) << stress.err;
  std::string foreign = whole;
  foreign[18] = static_cast<char>(183), foreign[19] = 0;            // e_machine: EM_AARCH64
  if (foreign.compare(18, 2, whole, 18, 2) == 0) foreign[18] = 62;  // EM_X86_64, on an aarch64 host
  const Result other = run(paper + "--plugin " + write_temp("foreign_taylor2.so", foreign));
  EXPECT_EQ(other.exit_code, 2) << other.err;
  EXPECT_NE(other.err.find(": built for "), std::string::npos) << other.err;
  EXPECT_NE(other.err.find("rebuild it for this machine"), std::string::npos) << other.err;
}

// A plug-in that forks: the run ends with its last record, and under --isolate the child it
// forked ends with its process group; what that child printed is the run's.
TEST(Cli, APluginThatForksEndsWithItsRun) {
  const std::string json = ::testing::TempDir() + "forks_" + std::to_string(getpid()) + ".json";
  const Result isolated =
      run(kPaper + "--feed 100 --period 0.001 --quiet --isolate --plugin " NURBS_BAD_PLUGIN ":forks --json " + json);
  EXPECT_EQ(isolated.exit_code, 1) << isolated.err;  // off the curve, as every misbehaving plug-in
  EXPECT_EQ(isolated.err.find("no call returned"), std::string::npos) << isolated.err;
  const auto p = nlohmann::json::parse(read_file(json))["runs"][0];
  EXPECT_EQ(p["steps"], 200) << isolated.err;
  EXPECT_LE(p["plugin"]["printed_lines"], 1) << "the forked child's line, if it printed before its group ended";
  const std::string left = "pgrep -f '[" + json.substr(0, 1) + "]" + json.substr(1) + "' >/dev/null";  // not itself
  bool gone = false;  // killed before the tool returned; its end is the kernel's a moment later
  for (int i = 0; i < 100 && !gone; ++i) gone = std::system(left.c_str()) != 0 || (usleep(20000), false);
  EXPECT_TRUE(gone) << "the forked child is left";
  const Result here =
      run(kPaper + "--feed 100 --period 0.001 --quiet --plugin " NURBS_BAD_PLUGIN ":forks --json " + json);
  EXPECT_EQ(here.exit_code, 1) << here.err;
  EXPECT_EQ(nlohmann::json::parse(read_file(json))["runs"][0]["steps"], 200) << here.err;
}

// A plug-in's chdir() does not move the tool's relative outputs, and a call that never returns
// after the last period is named so.
TEST(Cli, PluginChdirKeepsTheToolsOutputs) {
  const std::string dir = ::testing::TempDir() + "wanders_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const Result r = run_tool("cd " + dir + " && " NURBS_VERIFY_BIN,
                            kPaper + "--feed 100 --period 0.001 --quiet --plugin " NURBS_BAD_PLUGIN
                                     ":wanders --json wanders.json --trace wanders.csv");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/wanders.json")) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/wanders.csv")) << r.err;
  const Result sticks =
      run(kPaper + "--feed 100 --period 0.001 --quiet --plugin-time-limit 0.5 --plugin " NURBS_BAD_PLUGIN ":sticks");
  EXPECT_EQ(sticks.exit_code, 1) << sticks.err;
  EXPECT_NE(sticks.err.find("destroy() did not return within 0.5 s after 200 periods"), std::string::npos)
      << sticks.err;
  std::filesystem::remove_all(dir);
}

// A plug-in whose every call is quick enough but whose run is not is stopped once its pace shows
// it would need longer than --plugin-run-limit for the periods the curve needs, saying so.
TEST(Cli, PluginRunsOverTheirTimeAreStoppedWithTheEstimate) {
  for (const std::string isolate : {"", "--isolate "}) {
    const Result r = run(kPaper + "--feed 100 --period 0.001 --quiet --plugin-run-limit 5 " + isolate +
                         "--plugin " NURBS_BAD_PLUGIN ":slow");
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("ms a period, the "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("over --plugin-run-limit 5 s: stopped after "), std::string::npos) << r.err;
  }
  expect_bad_input(kPaper + "--feed 100 --period 0.001 --plugin-run-limit 0 --plugin " NURBS_BAD_PLUGIN ":slow",
                   "--plugin-run-limit: value 0 must be a finite number > 0 (s)");
}

// nurbs-stress runs plug-ins in its own process: a crash inside one is one line naming the case
// and how to replay it apart (exit 1), not the tool's SIGSEGV.
TEST(Cli, StressNamesTheCaseOfAPluginThatCrashes) {
  if (NURBS_COUNTS_C_ALLOCATIONS) {  // a sanitizer's own SIGSEGV handler reports the crash there
    const Result r = run_tool(NURBS_STRESS_BIN, "--count 2 --threads 1 --quiet --plugin " NURBS_BAD_PLUGIN ":crash");
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("nurbs-stress: FAIL a plug-in crashed with SIGSEGV in case 0"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("nurbs-stress --seed 1 --case 0 --isolate"), std::string::npos) << r.err;
    // --isolate: each case's crash is that case's failure, and the sweep goes on to its end.
    const Result isolated =
        run_tool(NURBS_STRESS_BIN, "--count 2 --threads 2 --quiet --isolate --plugin " NURBS_BAD_PLUGIN ":crash");
    EXPECT_EQ(isolated.exit_code, 1) << isolated.err;
    EXPECT_NE(isolated.out.find("  crash: crashed with SIGSEGV (--isolate"), std::string::npos) << isolated.out;
    EXPECT_NE(isolated.out.find("cases 0..1: 2 failed"), std::string::npos) << isolated.out;
    EXPECT_NE(isolated.out.find("--case 1 --plugin " NURBS_BAD_PLUGIN ":crash --isolate"), std::string::npos)
        << isolated.out;
  }
  const Result exits = run_tool(NURBS_STRESS_BIN, "--count 1 --threads 1 --quiet --plugin " NURBS_BAD_PLUGIN ":exits");
  EXPECT_EQ(exits.exit_code, 1) << exits.err;
  EXPECT_NE(exits.err.find("--isolate runs each in a child"), std::string::npos) << exits.err;
  // Isolated, exit() inside step() is the case's failure, named with its period.
  const Result exits_isolated =
      run_tool(NURBS_STRESS_BIN, "--count 2 --threads 1 --quiet --isolate --plugin " NURBS_BAD_PLUGIN ":exits");
  EXPECT_EQ(exits_isolated.exit_code, 1) << exits_isolated.err;
  EXPECT_NE(exits_isolated.out.find("exits: step() called exit() in period 50"), std::string::npos)
      << exits_isolated.out;
  EXPECT_NE(exits_isolated.out.find("cases 0..1: 2 failed"), std::string::npos) << exits_isolated.out;
}

TEST(Cli, StressRunsThePluginThroughEveryInvariant) {
  // With the built-in's safeguards the C plug-in passes the random cases; eq. 10 alone breaks
  // on them (docs/plugins.md has the 10^4-case figures), each failure naming the plug-in and period.
  const Result r = run_tool(NURBS_STRESS_BIN, "--seed 1 --count 50 --threads 1 --quiet --plugin " NURBS_C_PLUGIN);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("cases 0..49: 0 failed"), std::string::npos) << r.out;
  const Result bare =
      run_tool(NURBS_STRESS_BIN, "--seed 1 --count 50 --threads 1 --plugin " NURBS_C_PLUGIN ":c-taylor2-bare");
  EXPECT_EQ(bare.exit_code, 1) << bare.err;
  EXPECT_NE(bare.out.find("  c-taylor2-bare: "), std::string::npos) << bare.out;
  EXPECT_NE(bare.out.find("in period"), std::string::npos) << bare.out;
  EXPECT_EQ(bare.out.find("  taylor2: "), std::string::npos) << "only the plug-in runs: " << bare.out;
  const Result refused = run_tool(NURBS_STRESS_BIN, "--seed 1 --count 3 --plugin " NURBS_BAD_PLUGIN ":refuses");
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.out.find("create() refused the run"), std::string::npos) << refused.out;
  const Result missing = run_tool(NURBS_STRESS_BIN, "--count 3 --plugin /nonexistent/p.so");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("cannot read the plug-in"), std::string::npos) << missing.err;
}
