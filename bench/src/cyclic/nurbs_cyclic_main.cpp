// nurbs-cyclic: an interpolator inside a periodic real-time thread, woken by the clock every T,
// as a controller's servo thread runs it: per cycle the wake-up latency, the period's compute
// time and their sum; histograms in 1 us bins, max, p99, p99.99, overruns and the headroom
// T - max total; optionally under stress-ng load (--load) and beside cyclictest's own latency
// (--cyclictest). Exit codes: 0 measured with no overrun, 1 overruns or a measurement that failed
// (cyclictest's, a run cut short), 2 bad input or a run refused before it starts.

#include <sys/utsname.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "allocation_counter.hpp"
#include "background_load.hpp"
#include "bundled_data.hpp"
#include "cyclic_loop.hpp"
#include "cyclictest_baseline.hpp"
#include "nurbs/nurbs.hpp"
#include "nurbs_io/child_process.hpp"
#include "nurbs_io/cpu_info.hpp"
#include "nurbs_io/curve_file.hpp"
#include "nurbs_io/output_file.hpp"
#include "nurbs_io/toolpath.hpp"
#include "nurbs_io/whole_number_option.hpp"
#include "periodic_work.hpp"
#include "realtime.hpp"

namespace {

using nlohmann::json;
using nurbs_cyclic::CycleHistogram;
using nurbs_cyclic::CycleStats;

constexpr int kExitFailed = 1;
constexpr int kExitBadInput = 2;
/// Longest run, s: a day of cycles (1.4e9 at 62.5 us) is a soak test, beyond is a typo.
constexpr double kMaxDurationS = 86400;
/// Shortest and longest period, s.
constexpr double kMinPeriodS = 1e-6, kMaxPeriodS = 1;
constexpr std::size_t kMaxChannels = 1024;
/// Periods of the untimed pass before the loop (check_one_pass), at most: about a second.
constexpr std::uint64_t kMaxPassPeriods = 10'000'000;

struct CyclicOptions {
  std::string curve_file, variant = "chord-limited", load_on = "others", json_out;
  std::optional<std::uint64_t> channels;                             ///< default 8 for batched, 1 otherwise
  std::optional<int> cpu;                                            ///< default the last one
  double feed = 100, chord_tol = 0.001, accel = 2000, jerk = 50000;  // mm/s, mm, mm/s^2, mm/s^3
  double period = 0.001, duration = 10;                              // s
  std::optional<std::uint64_t> cycles;
  nurbs_cyclic::RealtimeRequest rt;
  bool load = false, cyclictest = false, quiet = false;
};

struct BadInput : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

std::optional<int> parse(int argc, char** argv, CyclicOptions& o) {
  CLI::App app{
      "nurbs-cyclic: an interpolator in a periodic real-time thread (SCHED_FIFO, pinned, memory locked, woken\n"
      "by clock_nanosleep at absolute times): wake-up latency, compute and total per cycle, overruns, headroom.\n"
      "Exit 0 no overrun, 1 overruns, 2 bad input."};
  app.add_option("--curve", o.curve_file, "Curve or toolpath file (default: the bundled paper-table1)");
  app.add_option("--variant", o.variant,
                 "Interpolator: " + nurbs::variant_names() + ", batched (default chord-limited)");
  app.add_option("--channels", o.channels, "Channels of the batched variant, one lane each (default 8)")
      ->check(nurbs_io::kWholeNumber);
  app.add_option("--feed", o.feed, "Commanded feed, mm/s (default 100)");
  app.add_option("--chord-tol", o.chord_tol, "Chord tolerance, mm (default 0.001)");
  app.add_option("--accel", o.accel, "lookahead's A_max, mm/s^2 (default 2000)");
  app.add_option("--jerk", o.jerk, "lookahead's J_max, mm/s^3 (default 50000)");
  app.add_option("--period", o.period, "Servo period T, s (default 0.001; e.g. 0.00025, 0.000125, 0.0000625)");
  app.add_option("--duration", o.duration, "Length of the run, s of wall time however long a cycle takes (default 10)");
  app.add_option("--cycles", o.cycles, "Length of the run in measured cycles, instead of --duration")
      ->check(nurbs_io::kWholeNumber);
  app.add_option("--priority", o.rt.priority, "SCHED_FIFO priority, 1 to 99 (default 80)");
  app.add_option("--cpu", o.cpu, "CPU the thread is pinned to (default: the last one)");
  app.add_flag("--no-realtime", "Ask for no real-time scheduling or memory locking (the normal scheduler)")
      ->each([&](const std::string&) { o.rt.realtime = false; });
  app.add_flag("--load", o.load, "stress-ng CPU, cache and memory stressors during the run (and the baseline)");
  app.add_option("--load-on", o.load_on, "Where --load runs: others (every other CPU, default) or same (the thread's)");
  app.add_flag("--cyclictest", o.cyclictest, "First measure the system's own latency with cyclictest, same settings");
  app.add_option("--json", o.json_out, "Write the result as JSON (nurbs-report --cyclic reads it)");
  app.add_flag("--quiet", o.quiet, "No table on stdout");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "nurbs-cyclic: %s (see --help)\n", e.what());
    return kExitBadInput;
  }
  return std::nullopt;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw BadInput(what);
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// The run's length, refused before it starts when it could not end (or ends at once).
nurbs_cyclic::LoopLength check(CyclicOptions& o, int cpus) {
  auto positive = [](double v, const char* name, const char* unit) {
    require(std::isfinite(v) && v > 0, std::string(name) + ": " + number(v) + " " + unit + " is not a number > 0");
  };
  positive(o.feed, "--feed", "mm/s");
  positive(o.chord_tol, "--chord-tol", "mm");
  positive(o.accel, "--accel", "mm/s^2");
  positive(o.jerk, "--jerk", "mm/s^3");
  require(std::isfinite(o.period) && o.period >= kMinPeriodS && o.period <= kMaxPeriodS,
          "--period: " + number(o.period) + " s is outside 1e-6 to 1 s");
  require(o.rt.priority >= 1 && o.rt.priority <= 99,
          "--priority: " + std::to_string(o.rt.priority) + " is not 1 to 99");
  o.rt.cpu = o.cpu.value_or(cpus - 1);
  require(o.rt.cpu >= 0 && o.rt.cpu < cpus,
          "--cpu: " + std::to_string(o.rt.cpu) + ": this machine has CPUs 0 to " + std::to_string(cpus - 1));
  require(o.load_on == "others" || o.load_on == "same", "--load-on: '" + o.load_on + "' is not others or same");
  const bool batched = o.variant == "batched";
  require(batched || nurbs::parse_variant(o.variant).has_value(),
          "--variant: unknown variant '" + o.variant + "' (" + nurbs::variant_names() + ", batched)");
  const std::uint64_t channels = o.channels.value_or(batched ? 8 : 1);
  require(channels >= 1, "--channels: 0 channels run nothing");
  require(channels <= kMaxChannels, "--channels: " + std::to_string(channels) + " is more than 1024");
  require(batched || channels == 1, "--channels: " + std::to_string(channels) + " needs --variant batched");
  o.channels = channels;
  if (o.cycles) {
    require(*o.cycles >= 1, "--cycles: 0 cycles measure nothing");
    o.duration = static_cast<double>(*o.cycles) * o.period;
  }
  require(std::isfinite(o.duration) && o.duration > 0, "--duration: " + number(o.duration) + " s is not a number > 0");
  require(o.duration <= kMaxDurationS, "--duration: a run of " + number(o.duration) + " s (" +
                                           number(std::round(o.duration / o.period)) + " cycles of " +
                                           number(o.period) + " s) is over the limit of a day, 86400 s");
  const auto boundaries = static_cast<std::uint64_t>(std::llround(o.duration / o.period));
  if (o.cycles) return {*o.cycles, static_cast<std::uint64_t>(std::llround(kMaxDurationS / o.period))};
  return {UINT64_MAX, std::max<std::uint64_t>(1, boundaries)};
}

/// Refuses a curve the loop cannot time (check_one_pass) and, for --cycles, a run that would
/// take over a day at the pass's cost a period.
void check_pass(nurbs_cyclic::PeriodicWork& work, const CyclicOptions& o, const std::string& curve_name,
                const nurbs_cyclic::LoopLength& length) {
  const std::uint64_t periods = std::min(kMaxPassPeriods, std::min(length.cycles, length.boundaries));
  const auto t0 = std::chrono::steady_clock::now();
  const nurbs_cyclic::PassCheck pass = nurbs_cyclic::check_one_pass(work, o.feed, o.period, periods);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  require(pass.runaway_period == 0,
          curve_name + ": period " + std::to_string(pass.runaway_period) + " of " + o.variant +
              (std::isfinite(pass.runaway_move_mm)
                   ? " moves " + number(pass.runaway_move_mm) + " mm, over " + number(nurbs_cyclic::kRunawayFeedRatio) +
                         " x V T = " + number(nurbs_cyclic::kRunawayFeedRatio * o.feed * o.period) + " mm"
                   : " has a position that is not finite") +
              ": the interpolator runs away on this curve, and there is nothing to time");
  require(!pass.ended || pass.periods >= nurbs_cyclic::kMinPeriodsPerPass,
          curve_name + ": the curve ends in " + std::to_string(pass.periods) + " period(s) at --feed " +
              number(o.feed) + " mm/s and --period " + number(o.period) +
              " s: the loop would time the curve's restarts, not its periods (at least " +
              std::to_string(nurbs_cyclic::kMinPeriodsPerPass) + "; lower --feed or --period)");
  if (o.cycles) {
    const double estimate_s =
        static_cast<double>(*o.cycles) * std::max(o.period, seconds / static_cast<double>(pass.periods));
    require(estimate_s <= kMaxDurationS, "--cycles: " + std::to_string(*o.cycles) + " cycles at " +
                                             number(seconds / static_cast<double>(pass.periods) * 1e9) +
                                             " ns a period would take about " + number(estimate_s) +
                                             " s, over the limit of a day, 86400 s");
  }
}

/// The interpolator the loop runs; the curve must outlive it.
std::unique_ptr<nurbs_cyclic::PeriodicWork> make_work(const CyclicOptions& o, const nurbs::NurbsCurve<double>& curve) {
  nurbs::InterpolationSettings<double> s{o.feed, o.period, o.chord_tol};
  if (o.variant == "batched") return std::make_unique<nurbs_cyclic::BatchedWork>(curve, s, *o.channels);
  const nurbs::Variant v = *nurbs::parse_variant(o.variant);
  if (nurbs::variant_needs_motion_limits(v)) {
    s.max_accel = o.accel;
    s.max_jerk = o.jerk;
  }
  return std::make_unique<nurbs_cyclic::ScalarWork>(nurbs::make_interpolator(v, curve, s));
}

std::vector<int> load_cpus(const CyclicOptions& o, int cpus) {
  std::vector<int> out;
  for (int c = 0; c < cpus; ++c)
    if ((o.load_on == "same") == (c == o.rt.cpu)) out.push_back(c);
  if (out.empty()) out.push_back(o.rt.cpu);  // one CPU: "others" is the same one
  return out;
}

std::string read_first_line(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

/// What the run measured on: kernel, preemption model, real-time kernel or not, CPU.
json system_context() {
  utsname u{};
  uname(&u);
  const std::string version = u.version;
  std::string preemption = "none (voluntary or server)";
  for (const char* model : {"PREEMPT_RT", "PREEMPT_DYNAMIC", "PREEMPT"})
    if (version.find(model) != std::string::npos) {
      preemption = model;
      break;
    }
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return {{"tool", "nurbs-cyclic"},
          {"commit", NURBS_GIT_COMMIT},
          {"kernel", u.release},
          {"kernel_version", version},
          {"preemption", preemption},
          {"realtime_kernel", read_first_line("/sys/kernel/realtime") == "1"},
          {"cpu", nurbs_io::cpu_info().model},
          {"cpus", sysconf(_SC_NPROCESSORS_ONLN)},
          {"machine", u.machine},
          {"host", u.nodename},
          {"date_utc", date}};
}

json summary(const CycleHistogram& h) {
  return {{"max", h.max()}, {"p99", h.percentile(0.99)}, {"p9999", h.percentile(0.9999)}, {"mean", h.mean()},
          {"min", h.min()}, {"overflows", h.overflow()}};
}

json result_json(const CyclicOptions& o, const std::string& curve_name, std::uint64_t period_ns,
                 const nurbs_cyclic::RealtimeObtained& got, const CycleStats& st,
                 const std::optional<nurbs_cyclic::BackgroundLoad>& load,
                 const std::optional<nurbs_cyclic::CyclictestResult>& baseline, const std::string& baseline_error,
                 std::size_t allocations) {
  const std::uint64_t cycles = st.total.count();
  json doc = {{"context", system_context()},
              {"settings",
               {{"curve", curve_name},
                {"variant", o.variant},
                {"channels", *o.channels},
                {"feed_mm_s", o.feed},
                {"chord_tol_mm", o.chord_tol},
                {"period_s", o.period},
                {"duration_s", o.duration},
                {"priority", o.rt.priority},
                {"cpu", o.rt.cpu},
                {"realtime_requested", o.rt.realtime}}},
              {"realtime", got.realtime()},
              {"scheduling",
               {{"policy", got.policy},
                {"priority", got.priority},
                {"cpu", got.cpu},
                {"memory_locked", got.memory_locked},
                {"refusals", got.refusals}}},
              {"cycles", cycles},
              {"boundaries", st.boundaries},
              {"latency_ns", summary(st.latency)},
              {"compute_ns", summary(st.compute)},
              {"total_ns", summary(st.total)},
              {"overruns",
               {{"count", st.overruns},
                {"fraction", cycles ? static_cast<double>(st.overruns) / static_cast<double>(cycles) : 0.0},
                {"max_ns", st.overrun_max_ns},
                {"missed_periods", st.missed_periods}}},
              {"headroom_ns", static_cast<double>(period_ns) - static_cast<double>(st.total.max())},
              {"restarts", st.restarts},
              {"clock_overhead_ns", st.clock_overhead_ns},
              {"allocations_in_loop", allocations},
              {"histogram_us",
               {{"bin_us", 1},
                {"latency", st.latency.report_bins()},
                {"compute", st.compute.report_bins()},
                {"total", st.total.report_bins()}}},
              {"load", load ? json{{"command", load->command()}, {"on", o.load_on}} : json(nullptr)},
              {"cyclictest", nullptr}};
  if (baseline) {
    doc["cyclictest"] = {{"command", baseline->command},
                         {"cycles", baseline->cycles},
                         {"min_us", baseline->min_us},
                         {"avg_us", baseline->avg_us},
                         {"max_us", baseline->max_us},
                         {"p99_us", baseline->p99_us},
                         {"histogram_us", baseline->histogram_us}};
    // The interpolator's share of the worst case: our worst total over the system's worst wake-up;
    // at p99 too, where a rare stall sets either maximum.
    doc["interpolator_share_ns"] = static_cast<double>(st.total.max()) - baseline->max_us * 1000;
    doc["interpolator_share_p99_ns"] = static_cast<double>(st.total.percentile(0.99)) - baseline->p99_us * 1000;
  } else if (o.cyclictest) {
    doc["cyclictest"] = {{"error", baseline_error}};
  }
  return doc;
}

void print_table(const CyclicOptions& o, const std::string& curve_name, const nurbs_cyclic::RealtimeObtained& got,
                 const CycleStats& st, const std::optional<nurbs_cyclic::CyclictestResult>& baseline) {
  std::printf("nurbs-cyclic: %s%s on %s, T = %g us, %llu cycles, %s%s on CPU %d, memory %s%s\n", o.variant.c_str(),
              o.variant == "batched" ? (" x" + std::to_string(*o.channels)).c_str() : "", curve_name.c_str(),
              o.period * 1e6, static_cast<unsigned long long>(st.total.count()), got.policy.c_str(),
              got.priority ? (" " + std::to_string(got.priority)).c_str() : "", got.cpu,
              got.memory_locked ? "locked" : "not locked",
              o.load ? (", under stress-ng on " + o.load_on + " CPUs").c_str() : "");
  std::printf("%-9s %12s %12s %12s %12s\n", "us", "max", "p99.99", "p99", "mean");
  for (const auto& [name, h] : {std::pair<const char*, const CycleHistogram*>{"latency", &st.latency},
                                {"compute", &st.compute},
                                {"total", &st.total}})
    std::printf("%-9s %12.3f %12.3f %12.3f %12.3f\n", name, static_cast<double>(h->max()) / 1e3,
                static_cast<double>(h->percentile(0.9999)) / 1e3, static_cast<double>(h->percentile(0.99)) / 1e3,
                h->mean() / 1e3);
  std::printf("overruns: %llu (worst %.3f us past T); headroom T - max total: %.3f us\n",
              static_cast<unsigned long long>(st.overruns), static_cast<double>(st.overrun_max_ns) / 1e3,
              o.period * 1e6 - static_cast<double>(st.total.max()) / 1e3);
  if (baseline)
    std::printf(
        "cyclictest: max latency %.0f us (p99 %.0f, avg %.2f); the interpolator's share of the worst case "
        "%.3f us, at p99 %.3f us\n",
        baseline->max_us, baseline->p99_us, baseline->avg_us,
        static_cast<double>(st.total.max()) / 1e3 - baseline->max_us,
        static_cast<double>(st.total.percentile(0.99)) / 1e3 - baseline->p99_us);
}

}  // namespace

int main(int argc, char** argv) {
  CyclicOptions o;
  if (const auto exit_code = parse(argc, argv, o)) return *exit_code;
  nurbs_io::stop_children_on_signals();
  try {
    const int cpus = static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN));
    const nurbs_cyclic::LoopLength length = check(o, cpus);
    require(!o.cyclictest || nurbs_io::on_path("cyclictest"),
            "--cyclictest: no cyclictest on PATH (Debian's rt-tests; ci/install-deps installs it)");
    if (o.curve_file.empty()) o.curve_file = bench::bundled_data_dir() + "/curves/paper-table1.json";
    if (!o.json_out.empty()) nurbs_io::refuse_collisions({{"--json", o.json_out}}, {o.curve_file});
    auto toolpath = nurbs_io::load_toolpath(o.curve_file);
    const nurbs_io::LoadedCurve& curve = toolpath.segments.front();  // a path's first segment
    auto work = make_work(o, curve.curve);
    check_pass(*work, o, curve.data.name, length);
    const auto period_ns = static_cast<std::uint64_t>(std::llround(o.period * 1e9));

    std::optional<nurbs_cyclic::BackgroundLoad> load;
    if (o.load) load.emplace(load_cpus(o, cpus), 2 * o.duration * (o.cyclictest ? 2 : 1) + 10);
    std::optional<nurbs_cyclic::CyclictestResult> baseline;
    std::string baseline_error;
    if (o.cyclictest) {
      baseline = nurbs_cyclic::run_cyclictest(period_ns, o.duration, o.rt, baseline_error);
    }

    auto stats = std::make_unique<CycleStats>();  // its histograms allocated here, before the loop
    nurbs_cyclic::RealtimeObtained got;
    std::size_t allocations = 0;
    std::thread servo([&] {
      got = nurbs_cyclic::enter_realtime(o.rt);
      const std::size_t before = nurbs_testing::thread_allocations();
      nurbs_cyclic::run_cycles(*work, period_ns, length, *stats);
      allocations = nurbs_testing::thread_allocations() - before;
    });
    servo.join();
    if (load) load->stop();
    for (const auto& refusal : got.refusals)
      std::fprintf(stderr, "nurbs-cyclic: refused: %s; measured anyway, %s (realtime: false)\n", refusal.c_str(),
                   got.policy == "SCHED_FIFO" ? "under SCHED_FIFO" : "under the normal scheduler");
    if (!o.rt.realtime)
      std::fprintf(stderr, "nurbs-cyclic: --no-realtime: measured under the normal scheduler (realtime: false)\n");

    const std::string& name = curve.data.name;
    if (!o.quiet) print_table(o, name, got, *stats, baseline);
    if (!o.json_out.empty())
      nurbs_io::write_file(
          o.json_out,
          result_json(o, name, period_ns, got, *stats, load, baseline, baseline_error, allocations).dump(1) + "\n",
          "--json");
    bool failed = stats->overruns > 0;
    if (o.cyclictest && !baseline) {
      std::fprintf(stderr, "nurbs-cyclic: --cyclictest: %s\n", baseline_error.c_str());
      failed = true;
    }
    if (o.cycles && stats->total.count() < *o.cycles) {
      std::fprintf(stderr, "nurbs-cyclic: --cycles: measured %llu of %llu cycles in a day of wall time\n",
                   static_cast<unsigned long long>(stats->total.count()), static_cast<unsigned long long>(*o.cycles));
      failed = true;
    }
    return failed ? kExitFailed : 0;
  } catch (const std::exception& e) {  // BadInput, curve files, outputs, stress-ng: one line each
    std::fprintf(stderr, "nurbs-cyclic: %s\n", e.what());
    return kExitBadInput;
  }
}
