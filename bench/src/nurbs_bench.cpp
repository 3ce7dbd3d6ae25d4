// nurbs-bench: what one interpolation period costs, how much it jitters, and how the core
// compares with the peer libraries, in one Google Benchmark binary.
//
//   period/<variant>/<scalar>/<curve>/<cache>   one whole period (a dependent chain: each
//                                               u_{k+1} comes from the previous period)
//   breakdown/<part>/<curve>                    C only; C, C', C''; the update alone
//   peer/<peer>/{eval,period}/<curve>           the same evaluation and chord-limited period
//                                               on SISL, OpenCASCADE, Eigen
//
// Every benchmark exports ns_per_period (mean), p50_ns, p99_ns, p999_ns, max_ns over
// timed batches, allocs_per_period, and the p99 as a share of the 1 ms / 250 us / 125 us
// budgets. Time is manual (cache preparation is not timed).

#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <hwy/targets.h>
#include "allocation_counter.hpp"
#include "benchmark_out.hpp"
#include "bundled_data.hpp"
#include "cache_state.hpp"
#include "latency.hpp"
#include "nurbs_io/list_options.hpp"

#include "nurbs/batched.hpp"
#include "nurbs/nurbs.hpp"
#include "nurbs_io/cpu_info.hpp"
#include "nurbs_io/curve_file.hpp"
#include "nurbs_io/toolpath.hpp"
#include "nurbs_plugin/host.hpp"
#include "peers.hpp"

namespace {

using bench::CacheState;

constexpr double kFeed = 100.0;           // mm/s
constexpr double kPeriod = 1e-3;          // s
constexpr double kChordTolerance = 1e-3;  // mm
// lookahead's motion bounds: those of docs/lookahead.md (A_max 2,000 mm/s^2, J_max 50,000 mm/s^3).
constexpr double kMaxAccel = 2000.0;
constexpr double kMaxJerk = 50000.0;
constexpr int kWarmBatch = 16;          // periods per timed sample when warm
constexpr int kColdIterations = 20000;  // samples (one period each) when cold
constexpr int kPollutedIterations = 1000;

std::string g_data_dir = bench::bundled_data_dir();
std::vector<std::string> g_curve_files;  // --curve=FILE[,FILE...]: instead of the bundled curves
std::vector<std::shared_ptr<const nurbs_plugin::Plugin>> g_plugins;  // --plugin PATH.so[:NAME], beside the built-ins

struct LoadedCurves {
  std::vector<nurbs_io::LoadedCurve> curves;
};

LoadedCurves& curves() {
  static LoadedCurves c = [] {
    LoadedCurves l;
    if (g_curve_files.empty()) {
      for (const char* name : {"paper-table1", "butterfly", "circle-r10"})
        l.curves.push_back(nurbs_io::load_curve(g_data_dir + "/curves/" + name + ".json"));
    }
    // Any toolpath file: curve JSON, G-code NURBS blocks, DXF splines; every curve of a
    // path is benchmarked as a curve of its own (named <file>-<k>).
    for (const auto& file : g_curve_files)
      for (auto& segment : nurbs_io::load_toolpath(file).segments) l.curves.push_back(std::move(segment));
    return l;
  }();
  return c;
}

void export_counters(benchmark::State& st, bench::LatencyRecorder& rec, std::size_t periods, std::size_t allocs) {
  const auto s = rec.summary();
  st.counters["ns_per_period"] = s.mean;
  st.counters["p50_ns"] = s.p50;
  st.counters["p99_ns"] = s.p99;
  st.counters["p999_ns"] = s.p999;
  st.counters["max_ns"] = s.max;
  st.counters["allocs_per_period"] = periods ? static_cast<double>(allocs) / static_cast<double>(periods) : 0.0;
  st.counters["p99_pct_of_1ms"] = s.p99 / 1e6 * 100;
  st.counters["p99_pct_of_250us"] = s.p99 / 250e3 * 100;
  st.counters["p99_pct_of_125us"] = s.p99 / 125e3 * 100;
  st.SetItemsProcessed(static_cast<int64_t>(periods));
}

/// Times `step` (one period) in the given cache state; `flush` evicts its data. `step`
/// returns true when its period ended the curve and it restarted the interpolator: a
/// sample (a batch) holding such a restart is left out of the latency distribution, since
/// the restart (span search and A2.3 evaluation at u_begin) is not a period. On a short
/// curve (the paper's: 533 periods at 100 mm/s) 3 % of 16-period batches hold one, which
/// would otherwise set the p99.
template <class Step, class Flush>
void time_periods(benchmark::State& st, CacheState cache, Step&& step, Flush&& flush) {
  bench::LatencyRecorder rec;
  // Made before the allocation count starts, and only for the polluted state: the time_periods
  // instantiations (one per benchmark lambda) share one 32 MiB buffer.
  bench::Polluter* polluter = cache == CacheState::kPolluted ? &bench::shared_polluter() : nullptr;
  const int batch = cache == CacheState::kWarm ? kWarmBatch : 1;
  const double overhead = bench::clock_overhead_ns();
  std::size_t periods = 0;
  const std::size_t allocs_before = nurbs_testing::thread_allocations();
  for (auto _ : st) {
    if (cache == CacheState::kCold) flush();
    if (polluter) polluter->sweep();
    bool restarted = false;
    const auto t0 = bench::Clock::now();
    for (int i = 0; i < batch; ++i) restarted |= step();
    const auto t1 = bench::Clock::now();
    const double ns = std::max(0.0, std::chrono::duration<double, std::nano>(t1 - t0).count() - overhead);
    st.SetIterationTime(ns * 1e-9);
    if (!restarted) rec.add(ns / batch);
    periods += static_cast<std::size_t>(batch);
  }
  export_counters(st, rec, periods, nurbs_testing::thread_allocations() - allocs_before);
}

/// One period of `interp`; at the end of the curve it restarts and says so (time_periods).
template <class Interp>
bool step_or_restart(Interp& interp) {
  auto p = interp.step();
  benchmark::DoNotOptimize(p);
  if (p.status == nurbs::StepStatus::kFull) return false;
  interp.reset();
  return true;
}

/// A plug-in's period (nurbs_interp/plugin.h) on the built-ins' settings, in the same harness;
/// the allocation counter sees its malloc too. Cold flushes what the suite hands it (the curve's
/// arrays); the plug-in's own state is beyond the suite's reach and stays where it is.
/// A period that failed (step() not 0, or a non-finite value) is no timing: such a benchmark is
/// an error, and the tool exits 1 after the run (g_plugin_failures counts them).
std::atomic<int> g_plugin_failures{0};

void bm_plugin_period(benchmark::State& st, const nurbs_io::LoadedCurve* loaded, const nurbs_plugin::Plugin* plugin,
                      CacheState cache) {
  std::optional<nurbs_plugin::PluginInstance> interp;
  try {
    interp.emplace(*plugin, loaded->data, nurbs_plugin_settings{kFeed, kPeriod, kChordTolerance, 0, 0});
  } catch (const nurbs_plugin::PluginError& e) {
    ++g_plugin_failures;
    st.SkipWithError(e.what());
    return;
  }
  nurbs_plugin_period p{};
  std::size_t failed = 0;
  int first_rc = 0;
  time_periods(
      st, cache,
      [&] {
        const int rc = interp->step(p);
        benchmark::DoNotOptimize(p);
        if (rc != 0 || !(std::isfinite(p.u_end) && std::isfinite(p.position[0]) && std::isfinite(p.position[1]) &&
                         std::isfinite(p.position[2]))) {
          if (failed++ == 0) first_rc = rc;
        }
        if (p.status == NURBS_PLUGIN_FULL) return false;
        interp->reset();
        return true;
      },
      [&] { interp->for_each_buffer(bench::flush_range); });
  if (failed) {
    ++g_plugin_failures;
    const std::string why =
        plugin->name() + ": " + std::to_string(failed) + " periods failed (the first: step() " +
        (first_rc ? "returned " + std::to_string(first_rc) : std::string("gave a non-finite value")) + "): no timing";
    st.SkipWithError(why.c_str());
  }
}

template <class Scalar, class Rule>
void bm_period(benchmark::State& st, const nurbs_io::LoadedCurve* loaded, CacheState cache) {
  const auto curve = loaded->curve.cast<Scalar>();
  const nurbs::InterpolationSettings<Scalar> s{Scalar(kFeed), Scalar(kPeriod), Scalar(kChordTolerance)};
  nurbs::BasicInterpolator<Scalar, Rule> interp(curve, s);
  time_periods(
      st, cache, [&] { return step_or_restart(interp); }, [&] { interp.for_each_buffer(bench::flush_range); });
}

nurbs::InterpolationSettings<double> lookahead_settings() {
  nurbs::InterpolationSettings<double> s{kFeed, kPeriod, kChordTolerance};
  s.max_accel = kMaxAccel;
  s.max_jerk = kMaxJerk;
  return s;
}

/// lookahead's period: the plan's s(t), the (s, u) table and the arc corrector.
void bm_lookahead_period(benchmark::State& st, const nurbs_io::LoadedCurve* loaded) {
  nurbs::LookaheadInterpolator<double> interp(loaded->curve, lookahead_settings());
  time_periods(
      st, CacheState::kWarm, [&] { return step_or_restart(interp); }, [] {});
}

/// lookahead's scheduling before motion (sampling the feed limit, widening it over a step,
/// planning): one iteration is one whole curve; also per 1,000 periods of the motion.
void bm_lookahead_plan(benchmark::State& st, const nurbs_io::LoadedCurve* loaded) {
  double periods = 0, samples = 0, rounds = 0, seconds = 0;
  for (auto _ : st) {
    const auto t0 = bench::Clock::now();
    nurbs::LookaheadInterpolator<double> interp(loaded->curve, lookahead_settings());
    benchmark::DoNotOptimize(interp.profile().duration);
    seconds += std::chrono::duration<double>(bench::Clock::now() - t0).count();
    periods = std::ceil(interp.profile().duration / kPeriod);
    samples = static_cast<double>(interp.samples().size());
    rounds = interp.profile().rounds;
  }
  const double per_curve_ms = 1e3 * seconds / static_cast<double>(st.iterations());
  st.counters["ms_per_curve"] = per_curve_ms;
  st.counters["ms_per_1000_periods"] = periods > 0 ? per_curve_ms * 1000 / periods : 0.0;
  st.counters["periods"] = periods;
  st.counters["samples"] = samples;
  st.counters["rounds"] = rounds;
}

/// The batched variant on one SIMD target: as many channels as lanes, all on this curve at
/// feeds spread from 60 to 200 mm/s (so lanes sit in different spans and gather). One
/// sample is one step() of every lane; ns_per_channel_period divides by the lanes.
void bm_batched(benchmark::State& st, const nurbs_io::LoadedCurve* loaded, std::int64_t target) {
  hwy::SetSupportedTargetsForTest(target);
  const std::size_t lanes = nurbs::batched_lane_width();
  std::vector<nurbs::BatchedChordLimited::Channel> channels;
  for (std::size_t i = 0; i < lanes; ++i)
    channels.push_back(
        {&loaded->curve,
         {60.0 + 140.0 * static_cast<double>(i) / static_cast<double>(lanes), kPeriod, kChordTolerance}});
  nurbs::BatchedChordLimited batch(channels);
  time_periods(
      st, CacheState::kWarm,
      [&] {
        batch.step();
        benchmark::DoNotOptimize(batch.period(0));
        if (!batch.finished()) return false;
        batch.reset();
        return true;
      },
      [] {});
  st.counters["lanes"] = static_cast<double>(lanes);
  st.counters["ns_per_channel_period"] = st.counters["ns_per_period"] / static_cast<double>(lanes);
  st.counters["p99_ns_per_channel_period"] = st.counters["p99_ns"] / static_cast<double>(lanes);
  hwy::SetSupportedTargetsForTest(0);
}

/// Parameters of a real run, so evaluation-only benchmarks see the same u sequence.
std::vector<double> run_parameters(const nurbs_io::LoadedCurve& loaded) {
  auto interp = nurbs::make_interpolator(nurbs::Variant::kChordLimited, loaded.curve,
                                         nurbs::InterpolationSettings<double>{kFeed, kPeriod, kChordTolerance});
  std::vector<double> u;
  while (!interp->finished()) u.push_back(interp->step().u_end);
  return u;
}

template <class Eval>
void bm_eval(benchmark::State& st, const nurbs_io::LoadedCurve* loaded, Eval eval) {
  const std::vector<double> us = run_parameters(*loaded);
  std::size_t i = 0;
  time_periods(
      st, CacheState::kWarm,
      [&] {
        benchmark::DoNotOptimize(eval(us[i]));
        if (++i == us.size()) i = 0;
        return false;  // evaluations only: no restart
      },
      [] {});
}

void bm_update(benchmark::State& st, const nurbs_io::LoadedCurve* loaded) {
  const std::vector<double> us = run_parameters(*loaded);
  std::vector<nurbs::Derivatives<2, double>> ds;
  for (double u : us) ds.push_back(nurbs::derivatives<2>(loaded->curve, u));
  const nurbs::ChordLimitedRule<double> rule(nurbs::InterpolationSettings<double>{kFeed, kPeriod, kChordTolerance});
  const nurbs::InterpolationSettings<double> s{kFeed, kPeriod, kChordTolerance};
  std::size_t i = 0;
  time_periods(
      st, CacheState::kWarm,
      [&] {
        std::uint32_t flags = 0;
        const auto g = nurbs::local_geometry(ds[i]);
        const double v = rule.feed(g, s, flags);
        benchmark::DoNotOptimize(rule.increment(g, v, kPeriod));
        if (++i == ds.size()) i = 0;
        return false;
      },
      [] {});
}

/// The chord-limited period of the core (eq. 10, 15-17, same floor) on a peer's evaluator.
class PeerChordLimited {
 public:
  PeerChordLimited(bench::PeerCurve& peer, double u_begin, double u_end)
      : peer_(peer), u_begin_(u_begin), u_end_(u_end), rho_c_(nurbs::critical_radius(kFeed, kPeriod, kChordTolerance)) {
    reset();
  }
  void reset() {
    u_ = u_begin_;
    d_ = peer_.derivatives(u_);
  }
  bool step() {
    const auto g = nurbs::local_geometry(d_);
    const double v = std::max(nurbs::chord_limited_feed(g, kFeed, rho_c_), kFeed * nurbs::kMinFeedFraction);
    u_ += nurbs::taylor2_increment(g, v, kPeriod);
    const bool last = !(u_ < u_end_);
    if (last) u_ = u_end_;
    d_ = peer_.derivatives(u_);
    benchmark::DoNotOptimize(d_);
    return last;
  }

 private:
  bench::PeerCurve& peer_;
  double u_begin_, u_end_, rho_c_, u_ = 0;
  nurbs::Derivatives<2, double> d_;
};

#if defined(__aarch64__)
constexpr const char* kTargetArch = "aarch64";
#elif defined(__x86_64__)
constexpr const char* kTargetArch = "x86_64";
#else
constexpr const char* kTargetArch = "unknown";
#endif

/// Whether this binary runs under an emulator, so its timings are no hardware figures:
/// qemu-user hands the host's /proc/cpuinfo through (an aarch64 binary reading an x86 CPU's
/// description), or NURBS_EMULATED says so (for emulators that describe a CPU of their own).
std::string emulation(const nurbs_io::CpuInfo& cpu) {
  if (const char* e = std::getenv("NURBS_EMULATED"); e && *e && std::string(e) != "0")
    return std::string("yes (NURBS_EMULATED=") + e + ")";
  if (cpu.arch != "unknown" && cpu.arch != kTargetArch)
    return std::string("yes (qemu-user: ") + kTargetArch + " code on an " + cpu.arch + " host)";
  return "no";
}

int simd_width_bits() {
#if defined(__AVX512F__)
  return 512;
#elif defined(__AVX2__) || defined(__AVX__)
  return 256;
#elif defined(__SSE2__) || defined(__ARM_NEON)
  return 128;
#else
  return 0;
#endif
}

template <class Scalar>
void register_periods(const nurbs_io::LoadedCurve* c, const char* scalar) {
  const std::string tail = std::string("/") + scalar + "/" + c->data.name + "/";
  for (CacheState cache : {CacheState::kWarm, CacheState::kCold, CacheState::kPolluted}) {
    const bool all_variants = cache == CacheState::kWarm;  // cold/polluted: the variant that matters
    auto add = [&](const char* variant, auto fn) {
      auto* b = benchmark::RegisterBenchmark(
                    (std::string("period/") + variant + tail + bench::cache_state_name(cache)).c_str(), fn, c, cache)
                    ->UseManualTime();
      if (cache == CacheState::kCold) b->Iterations(kColdIterations);
      if (cache == CacheState::kPolluted) b->Iterations(kPollutedIterations);
    };
    if (all_variants) {
      add("taylor1", bm_period<Scalar, nurbs::Taylor1Rule<Scalar>>);
      add("taylor2", bm_period<Scalar, nurbs::Taylor2Rule<Scalar>>);
    }
    add("chord-limited", bm_period<Scalar, nurbs::ChordLimitedRule<Scalar>>);
    if (all_variants) {
      add("taylor2-accel", bm_period<Scalar, nurbs::Taylor2AccelRule<Scalar>>);
      add("predictor-corrector", bm_period<Scalar, nurbs::PredictorCorrectorRule<Scalar>>);
      add("chord-exact", bm_period<Scalar, nurbs::ChordExactRule<Scalar>>);
    }
  }
}

/// Most curves nurbs-bench times in one run: each registers some 30 benchmarks and their names,
/// whatever the filter selects (BenchOutput.AProgramOfTooManyMovesIsRefusedBeforeRegistering).
constexpr std::size_t kMaxBenchmarkedCurves = 1000;

void register_all() {
  if (curves().curves.size() > kMaxBenchmarkedCurves)
    throw std::invalid_argument("--curve: " + std::to_string(curves().curves.size()) +
                                " curves (each move of a program is one) are more than the " +
                                std::to_string(kMaxBenchmarkedCurves) +
                                " a run times: give a file of fewer moves (nurbs-verify measures whole programs)");
  for (const auto& c : curves().curves) {
    register_periods<double>(&c, "double");
    register_periods<float>(&c, "float");
    const std::string& name = c.data.name;
    benchmark::RegisterBenchmark(("breakdown/C/" + name).c_str(), [&c](benchmark::State& st) {
      bm_eval(st, &c, [&](double u) { return nurbs::point(c.curve, u); });
    })->UseManualTime();
    benchmark::RegisterBenchmark(("breakdown/C_C1_C2-A2.3/" + name).c_str(), [&c](benchmark::State& st) {
      bm_eval(st, &c, [&](double u) { return nurbs::derivatives<2>(c.curve, u); });
    })->UseManualTime();
    benchmark::RegisterBenchmark(("breakdown/C_C1_C2-span-polynomials/" + name).c_str(), [&c](benchmark::State& st) {
      const nurbs::SpanPolynomials<double> poly(c.curve);
      bm_eval(st, &c,
              [&](double u) { return poly.derivatives(u, nurbs::find_span(c.curve.knots(), c.curve.degree(), u)); });
    })->UseManualTime();
    benchmark::RegisterBenchmark(("period/lookahead/double/" + name + "/warm").c_str(), [&c](benchmark::State& st) {
      bm_lookahead_period(st, &c);
    })->UseManualTime();
    benchmark::RegisterBenchmark(("plan/lookahead/" + name).c_str(), [&c](benchmark::State& st) {
      bm_lookahead_plan(st, &c);
    })->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("breakdown/update/" + name).c_str(), [&c](benchmark::State& st) {
      bm_update(st, &c);
    })->UseManualTime();
    for (const auto target : hwy::SupportedAndGeneratedTargets()) {
      if (target == HWY_SCALAR || target == HWY_EMU128) continue;
      hwy::SetSupportedTargetsForTest(target);
      const std::string lanes = std::to_string(nurbs::batched_lane_width());
      hwy::SetSupportedTargetsForTest(0);
      benchmark::RegisterBenchmark(
          ("batched/" + std::string(hwy::TargetName(target)) + "-" + lanes + "lanes/" + name).c_str(),
          [&c, target](benchmark::State& st) { bm_batched(st, &c, target); })
          ->UseManualTime();
    }
    for (const auto& plugin : g_plugins)
      for (CacheState cache : {CacheState::kWarm, CacheState::kCold, CacheState::kPolluted}) {
        auto* b = benchmark::RegisterBenchmark(
                      ("period/" + plugin->name() + "/double/" + name + "/" + bench::cache_state_name(cache)).c_str(),
                      bm_plugin_period, &c, plugin.get(), cache)
                      ->UseManualTime();
        if (cache == CacheState::kCold) b->Iterations(kColdIterations);
        if (cache == CacheState::kPolluted) b->Iterations(kPollutedIterations);
      }
    for (const auto& peer : bench::available_peers()) {
      benchmark::RegisterBenchmark(("peer/" + peer.name + "/eval/" + name).c_str(), [&c, peer](benchmark::State& st) {
        auto p = peer.make(c.data);
        bm_eval(st, &c, [&](double u) { return p->derivatives(u); });
      })->UseManualTime();
      benchmark::RegisterBenchmark(("peer/" + peer.name + "/period/" + name).c_str(), [&c, peer](benchmark::State& st) {
        auto p = peer.make(c.data);
        PeerChordLimited interp(*p, c.curve.u_begin(), c.curve.u_end());
        time_periods(
            st, CacheState::kWarm,
            [&] {
              if (!interp.step()) return false;
              interp.reset();
              return true;
            },
            [] {});
      })->UseManualTime();
    }
  }
}

}  // namespace

/// Takes this tool's own option `name` at argv[i] (before Google Benchmark sees the rest),
/// as "--name=VALUE" or "--name VALUE", removing it from argv. Returns whether it was there;
/// a "--name" with no value after it is `value` "" (refused by the caller).
bool take_own_option(int& argc, char** argv, int i, const std::string& name, std::string& value) {
  const std::string a = argv[i];
  int used = 0;
  if (a.rfind(name + "=", 0) == 0) {
    value = a.substr(name.size() + 1), used = 1;
  } else if (a == name) {
    value = i + 1 < argc ? argv[i + 1] : "", used = i + 1 < argc ? 2 : 1;
  } else {
    return false;
  }
  for (int j = i; j + used < argc; ++j) argv[j] = argv[j + used];
  argc -= used;
  return true;
}

/// --curve's list: FILE[,FILE...], no item empty. Returns false (said on stderr) if one is.
bool add_curve_files(const std::string& list) {
  if (const std::size_t item = nurbs_io::empty_list_item(list, ',')) {
    std::fprintf(stderr, "nurbs-bench: --curve: item %zu of '%s' is empty (a typo: the list would run without it)\n",
                 item, list.c_str());
    return false;
  }
  for (std::size_t at = 0; at <= list.size();) {
    const std::size_t comma = std::min(list.find(',', at), list.size());
    if (comma > at) g_curve_files.push_back(list.substr(at, comma - at));
    at = comma + 1;
  }
  return true;
}

/// This tool's own options, printed before Google Benchmark's (--help).
void print_own_help() {
  std::printf(
      "nurbs-bench: ns per interpolation period of every variant, the batched lanes, plug-ins and the peer\n"
      "libraries (SISL, OpenCASCADE, Eigen), in one harness; Google Benchmark's flags follow.\n"
      "  --curve FILE[,FILE...]   benchmark these curve JSON / G-code / DXF files instead of data/curves\n"
      "  --data-dir DIR           where curves/ lives (default: the bundled data)\n"
      "  --plugin PATH.so[:NAME]  also time this plug-in (nurbs_interp/plugin.h); repeat it for several\n"
      "Each also as --option=VALUE. Exit codes: 0, 1 a plug-in's periods failed (an error, no timing), 2 bad\n"
      "input. A '***WARNING*** Library was built as DEBUG' line comes from Debian's libbenchmark, which is\n"
      "built so: it is the library's build, not the suite's (this one: %s).\n\n",
      NURBS_BUILD_TYPE);
}

/// Takes this tool's own options out of argv, before Google Benchmark's flags: --data-dir DIR
/// (where curves/ lives), --curve FILE[,FILE...] (these curve / G-code / DXF files instead),
/// --plugin PATH.so[:NAME] (repeatable), each also as --option=VALUE. False (said on stderr)
/// for a bad value.
bool take_own_options(int& argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) print_own_help();
  try {
    for (int i = 1; i < argc;) {
      std::string value;
      if (take_own_option(argc, argv, i, "--plugin", value)) {
        g_plugins.push_back(nurbs_plugin::load_plugin(value));
      } else if (take_own_option(argc, argv, i, "--data-dir", value)) {
        g_data_dir = value;
      } else if (take_own_option(argc, argv, i, "--curve", value)) {
        if (!add_curve_files(value)) return false;
      } else {
        ++i;
      }
    }
    nurbs_plugin::refuse_shared_names(g_plugins);
  } catch (const nurbs_plugin::PluginError& e) {
    std::fprintf(stderr, "nurbs-bench: %s\n", e.what());
    return false;
  }
  return true;
}

/// Most periods of a plug-in's trial run (its period cap applies first).
constexpr std::size_t kTrialMaxPeriods = 10'000'000;

/// Each plug-in over each curve once, in a child process, before anything is timed: a call that
/// never returns, a crash or an exit() is one line each (BenchOutput.APluginThatHangsOrCrashesIsRefusedBeforeTiming);
/// how many there were. Its other faults are the benchmark's own errors (bm_plugin_period).
int plugins_that_end_their_process() {
  int ended = 0;
  for (const auto& plugin : g_plugins)
    for (const auto& c : curves().curves) {
      const nurbs_plugin::PluginRunSettings settings{{kFeed, kPeriod, kChordTolerance, 0, 0, 0, 0, 0},
                                                     kTrialMaxPeriods,
                                                     nurbs_verify::gates::kPluginCallTimeLimitS,
                                                     "nurbs-bench",
                                                     nullptr,
                                                     [](const nurbs::Period<double>&) {}};
      try {
        const nurbs_plugin::PluginRun run = nurbs_plugin::run_plugin(*plugin, c, settings, true);
        if (!run.ended_its_process) continue;
        std::fprintf(stderr, "nurbs-bench: FAIL %s on %s: %s (its trial run in a child, before timing)\n",
                     plugin->name().c_str(), c.data.name.c_str(), run.fault.value_or("").c_str());
        ++ended;
      } catch (const nurbs_plugin::PluginError&) {  // create() refusing is the benchmark's error
      }
    }
  return ended;
}

int main(int argc, char** argv) {
  if (!take_own_options(argc, argv)) return 2;
  bench::BenchmarkOut out;
  try {
    out = bench::take_benchmark_out(argc, argv);
  } catch (const nurbs_io::OutputError& e) {
    std::fprintf(stderr, "nurbs-bench: %s\n", e.what());
    return 2;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  try {
    register_all();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nurbs-bench: %s\n", e.what());
    return 2;
  }
  benchmark::AddCustomContext("nurbs_compiler", __VERSION__);
  benchmark::AddCustomContext("nurbs_flags", NURBS_CXX_FLAGS);
  benchmark::AddCustomContext("nurbs_build_type", NURBS_BUILD_TYPE);
  // Debian builds libbenchmark without NDEBUG; its warning is printed after this context.
  benchmark::AddCustomContext("nurbs_library_warning",
                              "a '***WARNING*** Library was built as DEBUG' line below is about libbenchmark's own "
                              "build, not this " NURBS_BUILD_TYPE " build");
  const nurbs_io::CpuInfo cpu = nurbs_io::cpu_info();
  const std::string emulated = emulation(cpu);
  benchmark::AddCustomContext("nurbs_cpu", cpu.model);
  benchmark::AddCustomContext("nurbs_emulated", emulated);
  if (emulated != "no")
    std::fprintf(stderr, "nurbs-bench: emulated run, %s: its timings are not the target's\n", emulated.c_str());
  benchmark::AddCustomContext("nurbs_simd_width_bits", std::to_string(simd_width_bits()));
  benchmark::AddCustomContext("nurbs_commit", NURBS_GIT_COMMIT);
  benchmark::AddCustomContext("nurbs_target", kTargetArch);
  benchmark::AddCustomContext("nurbs_batched_target", nurbs::batched_target_name());
  benchmark::AddCustomContext("nurbs_batched_lanes", std::to_string(nurbs::batched_lane_width()));
  std::fprintf(stderr, "nurbs-bench: batched variant dispatches to %s, %zu lanes of double\n",
               nurbs::batched_target_name(), nurbs::batched_lane_width());
  std::string names;
  for (const auto& c : curves().curves) names += (names.empty() ? "" : ", ") + c.data.name;
  benchmark::AddCustomContext("nurbs_curves", names + (g_curve_files.empty() ? " (data/curves)" : ""));
  benchmark::AddCustomContext("nurbs_feed_mm_s", std::to_string(kFeed));
  benchmark::AddCustomContext("nurbs_period_s", std::to_string(kPeriod));
  benchmark::AddCustomContext("nurbs_chord_tol_mm", std::to_string(kChordTolerance));
  benchmark::AddCustomContext("nurbs_clock_overhead_ns", std::to_string(bench::clock_overhead_ns()));
  std::string missing;
  for (const auto& m : bench::missing_peers()) missing += (missing.empty() ? "" : ", ") + m;
  benchmark::AddCustomContext("nurbs_missing_peers", missing.empty() ? "none" : missing);
  std::string plugins;
  for (const auto& p : g_plugins)
    plugins += (plugins.empty() ? "" : ", ") + p->name() + " " + p->path() + " sha256 " + p->sha256();
  benchmark::AddCustomContext("nurbs_plugins", plugins.empty() ? "none" : plugins);
  // What the run reads, which --benchmark_out may not replace.
  std::vector<std::string> inputs = g_curve_files;
  if (g_curve_files.empty())
    for (const char* name : {"paper-table1", "butterfly", "circle-r10"})
      inputs.push_back(g_data_dir + "/curves/" + name + ".json");
  for (const auto& p : g_plugins) inputs.push_back(p->path());
  if (plugins_that_end_their_process() > 0) return 1;
  try {
    bench::run_benchmarks(out, inputs);
  } catch (const nurbs_io::OutputError& e) {
    std::fprintf(stderr, "nurbs-bench: %s\n", e.what());
    return 2;
  }
  benchmark::Shutdown();
  if (g_plugin_failures > 0) {
    std::fprintf(stderr, "nurbs-bench: %d plug-in benchmark(s) are errors, not timings (see error_message)\n",
                 g_plugin_failures.load());
    return 1;
  }
  return 0;
}
