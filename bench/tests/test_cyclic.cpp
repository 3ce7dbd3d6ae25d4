// nurbs-cyclic as a controller engineer runs it: short runs of the real-time loop, its JSON's
// structure and units, overruns when T is impossible, the fallback without real-time
// scheduling, stress-ng started and stopped, bad input. No timing is asserted.
#include <gtest/gtest.h>

#include <dirent.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

namespace {

struct Result {
  int exit_code;
  std::string err;
};

std::string temp(const std::string& name) {
  return ::testing::TempDir() + "cyclic_" + std::to_string(getpid()) + "_" + name;
}

/// Runs the tool with `args`, after the environment assignments `env` ("NAME=value ...").
Result run(const std::string& args, const std::string& env = "") {
  const std::string err = temp("stderr.txt");
  const int status =
      std::system((env + " " + std::string(NURBS_CYCLIC_BIN) + " " + args + " >/dev/null 2>" + err).c_str());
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

struct ProcessInfo {
  std::string name;
  char state;
  pid_t parent, session;
};

/// Every process in /proc: its name, state, parent and session.
std::map<pid_t, ProcessInfo> processes() {
  std::map<pid_t, ProcessInfo> out;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(entry.path() / "stat");
    std::string stat;
    if (!std::getline(in, stat)) continue;
    const auto open = stat.find('('), close = stat.rfind(')');
    if (open == std::string::npos || close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 2));
    ProcessInfo p{stat.substr(open + 1, close - open - 1), '?', 0, 0};
    pid_t group = 0;
    rest >> p.state >> p.parent >> group >> p.session;
    out[std::stoi(name)] = p;
  }
  return out;
}

/// Live (not zombie) processes of session `session`.
std::size_t live_in_session(pid_t session) {
  std::size_t n = 0;
  for (const auto& [pid, p] : processes()) n += p.session == session && p.state != 'Z';
  return n;
}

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
           {"--cycles -1", "--cycles: '-1' is not a whole number >= 0"},
           {"--cpu -5", "--cpu: -5: this machine has CPUs 0 to"},
           {"--variant batched --channels 0", "--channels: 0 channels run nothing"},
           {"--feed 1e300", "paper-table1: the curve ends in 1 period(s) at --feed 1e+300"},
           {"--load-on elsewhere", "--load-on: 'elsewhere'"},
           {"--curve /nonexistent.json", "/nonexistent.json"}}) {
    const Result r = run(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(part), std::string::npos) << args << ": " << r.err;
  }
}

// Each terminating signal during the cyclictest baseline under --load: the tool ends by that
// signal, and neither cyclictest nor stress-ng (nor their workers) nor the temporary folder is
// left behind (nurbs_io/child_process.hpp).
TEST(Cyclic, ASignalLeavesNoChildBehind) {
  if (!have("stress-ng") || !have("cyclictest")) GTEST_SKIP() << "no stress-ng or cyclictest (ci/install-deps)";
  for (const int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) {
    const std::string tmp = temp("signal_" + std::to_string(sig));
    std::filesystem::remove_all(tmp);
    std::filesystem::create_directory(tmp);
    const pid_t tool = fork();
    ASSERT_GE(tool, 0);
    if (tool == 0) {
      const rlimit no_core{0, 0};
      setrlimit(RLIMIT_CORE, &no_core);
      setenv("TMPDIR", tmp.c_str(), 1);
      std::freopen("/dev/null", "w", stdout);
      std::freopen("/dev/null", "w", stderr);
      execl(NURBS_CYCLIC_BIN, NURBS_CYCLIC_BIN, "--no-realtime", "--load", "--cyclictest", "--duration", "20",
            "--quiet", static_cast<char*>(nullptr));
      _exit(127);
    }
    std::map<std::string, pid_t> sessions;  // the tool's children by name: stress-ng, cyclictest
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(15);
    while (sessions.size() < 2 && std::chrono::steady_clock::now() < deadline) {
      for (const auto& [pid, p] : processes())
        if (p.parent == tool && (p.name == "stress-ng" || p.name == "cyclictest")) sessions[p.name] = p.session;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    EXPECT_EQ(sessions.size(), 2u) << "signal " << sig << ": stress-ng and cyclictest did not both start";
    kill(tool, sig);
    int status = 0;
    waitpid(tool, &status, 0);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "signal " << sig << ": status " << status;
    for (const auto& [name, session] : sessions) {
      std::size_t left = live_in_session(session);
      for (int i = 0; i < 100 && left > 0; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        left = live_in_session(session);
      }
      EXPECT_EQ(left, 0u) << "signal " << sig << ": " << name << "'s session has " << left << " processes left";
    }
    EXPECT_TRUE(std::filesystem::is_empty(tmp)) << "signal " << sig << ": cyclictest's folder is left in " << tmp;
    std::filesystem::remove_all(tmp);
  }
}

// Knots scaled by 1e300 make the interpolator's positions NaN: refused, not timed as cycles.
TEST(Cyclic, ARunawayInterpolatorIsRefusedNotTimed) {
  std::ifstream in(std::string(NURBS_DATA_DIR) + "/curves/paper-table1.json");
  auto curve = nlohmann::json::parse(in);
  for (auto& k : curve["knots"]) k = k.get<double>() * 1e300;
  const std::string path = temp("knots-1e300.json");
  std::ofstream(path) << curve.dump();
  const Result r = run("--curve " + path + " --cycles 500 --no-realtime");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("paper-table1: period 1 of chord-limited has a position that is not finite"), std::string::npos)
      << r.err;
}

TEST(Cyclic, AMissingCyclictestIsRefusedBeforeTheRun) {
  const Result r = run("--cyclictest --cycles 10 --no-realtime", "PATH=/nonexistent");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--cyclictest: no cyclictest on PATH"), std::string::npos) << r.err;
}

}  // namespace
