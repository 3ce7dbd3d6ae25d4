// nurbs-bench's output as the report tool and users read it: per-period counters, the
// allocation count (zero for ours, counted for a peer that allocates), and the context.
// No timing is asserted: timings belong in the benchmark's output, never in a test.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>

namespace {

nlohmann::json run_bench(const std::string& filter, const std::string& options = "") {
  const std::string out = ::testing::TempDir() + "bench_" + std::to_string(getpid()) + ".json";
  const std::string cmd = std::string(NURBS_BENCH_BIN) + options + " --benchmark_filter='" + filter +
                          "' --benchmark_min_time=0.01 --benchmark_out_format=json --benchmark_out=" + out +
                          " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd;
  std::ifstream in(out);
  return nlohmann::json::parse(in);
}

TEST(BenchOutput, PeriodsReportLatencyDistributionAndNoAllocation) {
  const auto doc = run_bench("period/(chord-limited|taylor2)/(double|float)/paper-table1/warm");
  ASSERT_EQ(doc["benchmarks"].size(), 4u);
  for (const auto& b : doc["benchmarks"]) {
    for (const char* key : {"ns_per_period", "p50_ns", "p99_ns", "p999_ns", "max_ns", "allocs_per_period",
                            "p99_pct_of_1ms", "p99_pct_of_250us", "p99_pct_of_125us"})
      ASSERT_TRUE(b.contains(key)) << b["name"] << " lacks " << key;
    EXPECT_EQ(b["allocs_per_period"].get<double>(), 0.0) << b["name"];
    EXPECT_LE(b["p50_ns"].get<double>(), b["p99_ns"].get<double>());
    EXPECT_LE(b["p99_ns"].get<double>(), b["max_ns"].get<double>());
    EXPECT_GT(b["p50_ns"].get<double>(), 0.0);
  }
  const auto& ctx = doc["context"];
  for (const char* key : {"nurbs_compiler", "nurbs_flags", "nurbs_cpu", "nurbs_simd_width_bits", "nurbs_commit",
                          "nurbs_target", "nurbs_period_s", "nurbs_missing_peers"})
    EXPECT_TRUE(ctx.contains(key)) << key;
}

TEST(BenchOutput, ColdAndPollutedStatesRun) {
  const auto doc = run_bench("period/chord-limited/double/circle-r10/(cold|polluted)");
  ASSERT_EQ(doc["benchmarks"].size(), 2u);
  for (const auto& b : doc["benchmarks"]) EXPECT_EQ(b["allocs_per_period"].get<double>(), 0.0);
}

TEST(BenchOutput, APluginIsTimedInEveryCacheStateAndItsAllocationsCounted) {
  const auto doc = run_bench("period/(c-taylor2|allocates)/double/paper-table1/",
                             " --plugin " NURBS_C_PLUGIN " --plugin=" NURBS_BAD_PLUGIN ":allocates");  // both spellings
  ASSERT_EQ(doc["benchmarks"].size(), 6u);
  for (const auto& b : doc["benchmarks"]) {
    const std::string name = b["name"];
    const bool allocates = name.find("/allocates/") != std::string::npos;
    // One malloc a period, less the batches holding a restart (left out of the distribution).
    if (allocates)
      EXPECT_GE(b["allocs_per_period"].get<double>(), 0.9) << name;
    else
      EXPECT_EQ(b["allocs_per_period"].get<double>(), 0.0) << name;
    EXPECT_LE(b["p50_ns"].get<double>(), b["p99_ns"].get<double>()) << name;
  }
  for (const char* state : {"/warm", "/cold", "/polluted"})
    EXPECT_NE(doc["benchmarks"].dump().find(std::string("c-taylor2/double/paper-table1") + state), std::string::npos);
  const std::string plugins = doc["context"]["nurbs_plugins"];
  EXPECT_NE(plugins.find("c-taylor2 " NURBS_C_PLUGIN " sha256 "), std::string::npos) << plugins;
  EXPECT_NE(plugins.find("allocates "), std::string::npos) << plugins;
}

#ifdef NURBS_HAVE_SISL
// A plug-in calling itself like a built-in would time under the built-in's name: refused, exit 2.
TEST(BenchOutput, APluginNamedLikeABuiltInIsRefused) {
  const std::string err = ::testing::TempDir() + "bench_refused_" + std::to_string(getpid()) + ".txt";
  const std::string cmd = std::string(NURBS_BENCH_BIN) +
                          " --plugin " NURBS_BAD_PLUGIN ":as-taylor2 --benchmark_list_tests >/dev/null 2>" + err;
  const int status = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << cmd;
  std::ifstream in(err);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("calls itself 'taylor2', the name of a built-in one"), std::string::npos) << text;
}

// A plug-in whose periods fail (NaN at period 50) is an error, not a timing: exit 1, said in the JSON.
TEST(BenchOutput, APluginWhosePeriodsFailIsAnErrorNotATiming) {
  const std::string out = ::testing::TempDir() + "bench_nan_" + std::to_string(getpid()) + ".json";
  const std::string cmd = std::string(NURBS_BENCH_BIN) +
                          " --plugin " NURBS_BAD_PLUGIN
                          ":nan --benchmark_filter='period/nan/double/paper-table1/warm' --benchmark_min_time=0.01 "
                          "--benchmark_out_format=json --benchmark_out=" +
                          out + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << cmd;
  std::ifstream in(out);
  const auto doc = nlohmann::json::parse(in);
  ASSERT_EQ(doc["benchmarks"].size(), 1u);
  EXPECT_TRUE(doc["benchmarks"][0].value("error_occurred", false)) << doc.dump(1);
  EXPECT_NE(doc["benchmarks"][0].value("error_message", std::string()).find("gave a non-finite value"),
            std::string::npos);
}

// A plug-in that crashes or calls exit() in its periods is run once in a child before anything is
// timed: one line naming it and the curve, exit 1 (a crash ended the tool with SIGSEGV before).
TEST(BenchOutput, APluginThatHangsOrCrashesIsRefusedBeforeTiming) {
  const std::string err = ::testing::TempDir() + "bench_crash_" + std::to_string(getpid()) + ".txt";
  for (const std::string mode : {"crash", "exits"}) {
    const std::string cmd = std::string(NURBS_BENCH_BIN) + " --plugin " NURBS_BAD_PLUGIN ":" + mode +
                            " --benchmark_filter='period/" + mode +
                            "/double/paper-table1/warm' --benchmark_min_time=0.01 >/dev/null 2>" + err;
    const int status = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << cmd << ": " << status;
    std::ifstream in(err);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("nurbs-bench: FAIL " + mode + " on paper-table1: "), std::string::npos) << text;
    EXPECT_NE(text.find(mode == "crash" ? "crashed with signal 11" : "called exit() in period 50"), std::string::npos)
        << text;
  }
}

// A program of more moves than a run times is refused before any benchmark is registered (one
// of 99,998 moves took 1.9 GB registering benchmarks its filter did not select).
TEST(BenchOutput, AProgramOfTooManyMovesIsRefusedBeforeRegistering) {
  const std::string program = ::testing::TempDir() + "bench_moves_" + std::to_string(getpid()) + ".ngc";
  {
    std::ofstream out(program);
    out << "G21 G90 F600\n";
    for (int i = 1; i <= 1001; ++i) out << "G1 X" << i << (i % 2 ? " Y1" : " Y0") << "\n";
    out << "M2\n";
  }
  const std::string err = program + ".err";
  const std::string cmd =
      std::string(NURBS_BENCH_BIN) + " --curve " + program + " --benchmark_filter=none >/dev/null 2>" + err;
  const int status = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << cmd << ": " << status;
  std::ifstream in(err);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("--curve: 1001 curves (each move of a program is one) are more than the 1000"), std::string::npos)
      << text;
}

/// The exit code of a shell command.
int exit_code_of(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// --benchmark_out is written as every tool writes a file: never over an input (the curve stays
// whole, even when the filter matches nothing), a failed write and a filter that matches no
// benchmark are exit 2, and an earlier file survives a run that writes nothing.
TEST(BenchOutput, ABenchmarkOutNeverReplacesAnInputAndAFailedWriteIsExit2) {
  const std::string dir = ::testing::TempDir() + "bench_out_" + std::to_string(getpid());
  ASSERT_EQ(std::system(("mkdir -p " + dir).c_str()), 0);
  const std::string curve = dir + "/c.json";
  ASSERT_EQ(std::system(("cp " NURBS_DATA_DIR "/curves/paper-table1.json " + curve).c_str()), 0);
  const auto size_of = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    return static_cast<long>(in.tellg());
  };
  const long size = size_of(curve);
  ASSERT_GT(size, 100);
  const std::string bench = std::string(NURBS_BENCH_BIN) + " --curve " + curve + " --benchmark_min_time=0.01 ";
  const std::string one = "--benchmark_filter='period/taylor2/double/paper-table1/warm' ";
  EXPECT_EQ(exit_code_of(bench + "--benchmark_filter=none --benchmark_out=" + curve + " >/dev/null 2>&1"), 2);
  EXPECT_EQ(exit_code_of(bench + one + "--benchmark_out=" + curve + " >/dev/null 2>&1"), 2);
  EXPECT_EQ(size_of(curve), size);
  EXPECT_EQ(exit_code_of(bench + one + "--benchmark_out=/dev/full >/dev/null 2>&1"), 2);
  const std::string out = dir + "/out.json";
  ASSERT_EQ(exit_code_of(bench + one + "--benchmark_out=" + out + " >/dev/null 2>&1"), 0);
  std::ifstream in(out);
  EXPECT_EQ(nlohmann::json::parse(in)["benchmarks"].size(), 1u);
  const long written = size_of(out);
  EXPECT_EQ(exit_code_of(bench + "--benchmark_filter=none --benchmark_out=" + out + " >/dev/null 2>&1"), 2);
  EXPECT_EQ(size_of(out), written);  // nothing measured: the earlier file stays
}

TEST(BenchOutput, TheAllocationCounterSeesSislAllocate) {
  // SISL's s1221 allocates for rational curves: the counter must see it, or a zero for ours
  // would prove nothing.
  const auto doc = run_bench("peer/sisl/eval/circle-r10");
  ASSERT_EQ(doc["benchmarks"].size(), 1u);
  EXPECT_GE(doc["benchmarks"][0]["allocs_per_period"].get<double>(), 1.0);
}
#endif

}  // namespace
