// nurbs-cyclic as a controller engineer runs it: short runs of the real-time loop, its JSON's
// structure and units, overruns when T is impossible, the fallback without real-time
// scheduling, stress-ng started and stopped, bad input. No timing is asserted.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numeric>
#include <sstream>

#include <nlohmann/json.hpp>

namespace {

struct Result {
  int exit_code;
  std::string err;
};

std::string temp(const std::string& name) {
  return ::testing::TempDir() + "cyclic_" + std::to_string(getpid()) + "_" + name;
}

Result run(const std::string& args) {
  const std::string err = temp("stderr.txt");
  const int status = std::system((std::string(NURBS_CYCLIC_BIN) + " " + args + " >/dev/null 2>" + err).c_str());
  std::ifstream in(err);
  std::stringstream s;
  s << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, s.str()};
}

nlohmann::json run_json(const std::string& args, int* exit_code = nullptr) {
  const std::string out = temp("out.json");
  const Result r = run(args + " --json " + out);
  if (exit_code) *exit_code = r.exit_code;
  std::ifstream in(out);
  return nlohmann::json::parse(in);
}

bool have(const char* tool) { return std::system((std::string("command -v ") + tool + " >/dev/null").c_str()) == 0; }

std::uint64_t sum(const nlohmann::json& bins) {
  std::uint64_t n = 0;
  for (const auto& b : bins) n += b.get<std::uint64_t>();
  return n;
}

TEST(Cyclic, TheResultHasEveryFigureInItsUnit) {
  const auto d = run_json("--period 0.001 --cycles 300 --variant chord-limited");
  EXPECT_EQ(d["cycles"], 300);
  for (const char* part : {"latency_ns", "compute_ns", "total_ns"}) {
    const auto& s = d[part];
    EXPECT_LE(s["p99"].get<double>(), s["p9999"].get<double>()) << part;
    EXPECT_LE(s["p9999"].get<double>(), s["max"].get<double>()) << part;
    EXPECT_LE(s["min"].get<double>(), s["mean"].get<double>()) << part;
  }
  // total = latency + compute, cycle by cycle: its maximum lies between theirs and their sum.
  EXPECT_GE(d["total_ns"]["max"].get<double>(), d["latency_ns"]["max"].get<double>());
  EXPECT_LE(d["total_ns"]["max"].get<double>(),
            d["latency_ns"]["max"].get<double>() + d["compute_ns"]["max"].get<double>());
  EXPECT_EQ(d["headroom_ns"].get<double>(), 1e6 - d["total_ns"]["max"].get<double>());
  EXPECT_EQ(d["histogram_us"]["bin_us"], 1);
  for (const char* part : {"latency", "compute", "total"})
    EXPECT_EQ(sum(d["histogram_us"][part]) + d[std::string(part) + "_ns"]["overflows"].get<std::uint64_t>(), 300u)
        << part;
  EXPECT_EQ(d["allocations_in_loop"], 0);
  EXPECT_EQ(d["settings"]["period_s"], 0.001);
  for (const char* key : {"kernel", "kernel_version", "preemption", "realtime_kernel", "cpu", "commit"})
    EXPECT_TRUE(d["context"].contains(key)) << key;
  EXPECT_TRUE(d["load"].is_null());
}

TEST(Cyclic, AnImpossiblePeriodOverrunsAndSaysHowFar) {
  int exit_code = 0;
  const auto d = run_json("--period 0.000002 --cycles 2000", &exit_code);
  EXPECT_EQ(exit_code, 1);
  EXPECT_GT(d["overruns"]["count"].get<int>(), 0);
  EXPECT_GT(d["overruns"]["max_ns"].get<double>(), 0);
  EXPECT_LT(d["headroom_ns"].get<double>(), 0);
}

TEST(Cyclic, WithoutRealTimeItRunsAnywayAndSaysSo) {
  const std::string out = temp("fallback.json");
  const Result r = run("--no-realtime --cycles 100 --variant batched --channels 4 --json " + out);
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;  // overruns are the scheduler's, not ours
  EXPECT_NE(r.err.find("normal scheduler"), std::string::npos) << r.err;
  std::ifstream in(out);
  const auto d = nlohmann::json::parse(in);
  EXPECT_FALSE(d["realtime"].get<bool>());
  EXPECT_EQ(d["scheduling"]["policy"], "SCHED_OTHER");
  EXPECT_FALSE(d["scheduling"]["memory_locked"].get<bool>());
  EXPECT_EQ(d["settings"]["channels"], 4);
  EXPECT_EQ(d["cycles"], 100);
}

TEST(Cyclic, LoadStartsItsStressorsAndStopsThemAll) {
  if (!have("stress-ng")) GTEST_SKIP() << "no stress-ng (ci/install-deps installs it)";
  const auto d = run_json("--load --cycles 500 --period 0.001");
  ASSERT_TRUE(d["load"].is_object());
  EXPECT_NE(d["load"]["command"].get<std::string>().find("stress-ng --cpu"), std::string::npos);
  // Every stressor of this run is gone: none is left in its session.
  EXPECT_NE(std::system("pgrep -f '[s]tress-ng --cpu .* --taskset' >/dev/null"), 0) << "a stress-ng process is left";
}

TEST(Cyclic, CyclictestRunsBesideItWithTheSameSettings) {
  if (!have("cyclictest")) GTEST_SKIP() << "no cyclictest (ci/install-deps installs rt-tests)";
  const auto d = run_json("--cyclictest --duration 1 --period 0.001");
  ASSERT_TRUE(d["cyclictest"].contains("max_us")) << d["cyclictest"];
  EXPECT_NE(d["cyclictest"]["command"].get<std::string>().find("-i 1000"), std::string::npos);
  EXPECT_GT(d["cyclictest"]["cycles"].get<int>(), 900);
  EXPECT_EQ(d["interpolator_share_ns"].get<double>(),
            d["total_ns"]["max"].get<double>() - d["cyclictest"]["max_us"].get<double>() * 1000);
  // cyclictest's p99 recounted from its 1 us histogram: the bin holding cycle round(0.99 cycles),
  // as nurbs-cyclic counts its own percentiles.
  const auto hist = d["cyclictest"]["histogram_us"].get<std::vector<std::uint64_t>>();
  const auto need = static_cast<std::uint64_t>(std::llround(0.99 * d["cyclictest"]["cycles"].get<double>()));
  std::uint64_t seen = 0;
  std::size_t bin = 0;
  while (bin < hist.size() && (seen += hist[bin]) < need) ++bin;
  const double p99_us = std::min(d["cyclictest"]["max_us"].get<double>(), static_cast<double>(bin + 1));
  EXPECT_EQ(d["cyclictest"]["p99_us"].get<double>(), p99_us);
  EXPECT_EQ(d["interpolator_share_p99_ns"].get<double>(), d["total_ns"]["p99"].get<double>() - p99_us * 1000);
}

TEST(Cyclic, BadInputIsOneLineAndExitTwo) {
  for (const auto& [args, part] : std::vector<std::pair<std::string, std::string>>{
           {"--period 0", "--period: 0 s is outside"},
           {"--period nan", "--period: nan s"},
           {"--priority 100", "--priority: 100 is not 1 to 99"},
           {"--cpu 4096", "--cpu: 4096: this machine has CPUs 0 to"},
           {"--duration 1e6", "--duration: a run of 1e+06 s (1e+09 cycles of 0.001 s) is over the limit"},
           {"--channels 4", "--channels: 4 needs --variant batched"},
           {"--variant nope", "--variant: unknown variant 'nope'"},
           {"--cycles 0", "--cycles: 0 cycles"},
           {"--load-on elsewhere", "--load-on: 'elsewhere'"},
           {"--curve /nonexistent.json", "/nonexistent.json"}}) {
    const Result r = run(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(part), std::string::npos) << args << ": " << r.err;
  }
}

}  // namespace
