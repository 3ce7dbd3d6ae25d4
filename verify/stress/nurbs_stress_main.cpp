// nurbs-stress: the seeded stress suite. Runs --count random cases of stream --seed through
// every variant (and the batched one) and checks the invariants of every period; prints
// each failure with the seed and case that replay it (--case) and, with --save-failures,
// writes the failing curve as a curve file. --shard K/N runs the K-th of N contiguous blocks
// of the cases and --json writes the result nurbs-merge reads. Exit codes: 0 all cases pass,
// 1 a failure, 2 bad input.

#include <signal.h>
#include <unistd.h>
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <string>
#include <system_error>
#include <thread>
#include <tuple>
#include <vector>

#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>

#include "allocation_counter.hpp"
#include "isolated_case.hpp"
#include "nurbs_io/list_options.hpp"
#include "nurbs_io/output_file.hpp"
#include "nurbs_io/tool_stdout.hpp"
#include "nurbs_io/whole_number_option.hpp"
#include "nurbs_plugin/call_watch.hpp"
#include "nurbs_plugin/host.hpp"
#include "nurbs_plugin/stdout_capture.hpp"
#include "nurbs_verify/sweep.hpp"
#include "stress.hpp"

namespace {

/// Most threads a run may ask for (cases are independent; beyond the machine's cores it only costs memory).
constexpr unsigned kMaxThreads = 1024;
/// The longest --plugin-time-limit, s: an hour a call (a NaN or 1e308 is no limit).
constexpr double kMaxPluginTimeLimitS = 3600;
/// Most cases one call may run: 10^9 is about a year of this 2-core machine (3-6 ms a case).
constexpr std::uint64_t kMaxCases = 1'000'000'000;

struct StressOptions {
  std::uint64_t seed = 1, count = 1000, first = 0;
  std::uint64_t sweep_first = 0, sweep_count = 0;  ///< the whole sweep's cases; first/count are this shard's
  std::optional<std::uint64_t> single;             ///< --case
  std::vector<nurbs::Variant> variants;
  bool batched = false;
  unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  std::string save_dir;
  bool quiet = false;
  /// --plugin PATH.so[:NAME], each case through each
  std::vector<std::shared_ptr<const nurbs_plugin::Plugin>> plugins;
  double plugin_time_limit_s = nurbs_verify::gates::kPluginCallTimeLimitS;  ///< --plugin-time-limit
  bool isolate = false;              ///< --isolate: each case's plug-ins in a child process
  bool fail_on_allocations = false;  ///< --fail-on-allocations: a plug-in's allocations in step() fail its case
  std::string replay_options;        ///< --variant, --plugin and --class as given, for the replay commands
  bool classic = true, curl = true;  ///< --class: which of a case's curves run
  nurbs_verify::Shard shard;
  std::string json_out, command;
};

/// Where the sweep's own lines go: the tool's stdout, which a plug-in's prints never reach
/// (nurbs_io/tool_stdout.hpp; set in main once the plug-ins are loaded).
std::FILE* g_out = stdout;

/// A failed case as the result file records it.
struct CaseFailure {
  std::uint64_t index = 0;
  std::string description;
  std::vector<nurbs_stress::Failure> failures;
};

/// What a call measured.
struct StressResult {
  std::uint64_t failed_cases = 0;
  std::vector<CaseFailure> listed;  ///< the kMaxListedFailures lowest failed cases, by case index
  nurbs_stress::StressFigures figures;
  std::size_t printed_lines = 0;  ///< what the plug-ins printed on stdout (captured, not shown)

  static bool by_index(const CaseFailure& a, const CaseFailure& b) { return a.index < b.index; }

  void add(CaseFailure f) {
    ++failed_cases;
    if (listed.size() == nurbs_verify::kMaxListedFailures) {  // a max-heap by index: drop the highest
      if (f.index > listed.front().index) return;
      std::pop_heap(listed.begin(), listed.end(), by_index);
      listed.pop_back();
    }
    listed.push_back(std::move(f));
    std::push_heap(listed.begin(), listed.end(), by_index);
  }
};

/// The variants named (default: every variant, lookahead and batched); false for an unknown name.
bool variants_of(const std::vector<std::string>& names, StressOptions& o) {
  o.batched = names.empty();
  if (names.empty()) {
    o.variants.assign(nurbs::kAllVariants.begin(), nurbs::kAllVariants.end());
    o.variants.push_back(nurbs::Variant::kLookahead);
  }
  for (const auto& name : names) {
    if (name == "none") continue;  // --plugin alone: no built-in variant
    if (name == "batched") {
      o.batched = true;
    } else if (auto v = nurbs::parse_variant(name)) {
      o.variants.push_back(*v);
    } else {
      std::fprintf(stderr, "nurbs-stress: --variant: unknown variant '%s' (%s, batched)\n", name.c_str(),
                   nurbs::variant_names().c_str());
      return false;
    }
  }
  return true;
}

/// The options whose text matters beyond its value: names, the class, the shard.
struct GivenValues {
  std::vector<std::string> variant_names, plugin_names;
  std::string case_class = "both";
  std::optional<std::string> shard;  ///< given, if only as --shard '' (which is no shard: refused)
};

using nurbs_io::kWholeNumber;

void add_options(CLI::App& app, StressOptions& o, GivenValues& g) {
  app.add_option("--seed", o.seed, "Stream of cases (any 64-bit number)")->check(kWholeNumber);
  app.add_option("--count", o.count, "Cases to run")->check(kWholeNumber);
  app.add_option("--first", o.first, "Index of the first case")->check(kWholeNumber);
  app.add_option("--case", o.single, "Run only this case, and describe it")->check(kWholeNumber);
  app.add_option("--variant", g.variant_names, "Variants (default: every variant and batched)")->delimiter(',');
  app.add_option("--plugin", g.plugin_names,
                 "Also run each case through this plug-in, PATH.so[:NAME] (nurbs_interp/plugin.h); with --plugin "
                 "and no --variant, only the plug-ins run; repeat it for several");
  app.add_option("--class", g.case_class,
                 "Which curves of each case run: both (default), classic (the degenerate curve alone) or curl (its "
                 "curl companion alone: a loop inside one period, docs/stress.md)")
      ->check(CLI::IsMember({"both", "classic", "curl"}));
  app.add_option("--threads", o.threads, "Threads (cases are independent)");
  app.add_option("--save-failures", o.save_dir, "Write each failing case's curve to DIR/stress-SEED-CASE.json");
  app.add_flag("--quiet", o.quiet, "Only failures and the summary (no progress lines on stderr)");
  app.add_option("--shard", g.shard,
                 "Run shard K of N (K from 0): the K-th of N contiguous blocks of the cases, for nurbs-merge");
  app.add_option("--json", o.json_out,
                 "Write the result (cases, failures with their replay commands, worst figures, times) as JSON");
  app.add_option("--plugin-time-limit", o.plugin_time_limit_s,
                 "Seconds one call of a plug-in may take (default 10): beyond, the case fails naming the call and "
                 "period, and the sweep goes on")
      ->check(CLI::Validator(
          [](const std::string& text) -> std::string {
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            if (end == text.c_str() || *end || !(v > 0 && v <= kMaxPluginTimeLimitS))
              return "'" + text.substr(0, 40) + "' is not a time from 0 to " +
                     std::to_string(static_cast<int>(kMaxPluginTimeLimitS)) + " s";
            return "";
          },
          "SECONDS"));
  app.add_flag("--isolate", o.isolate,
               "Run each case's plug-ins in a child process: a crash, an exit() or a call that does not return "
               "there fails the case, and the sweep goes on (default: in this process, where a crash ends the "
               "sweep naming the case)");
  app.add_flag("--fail-on-allocations", o.fail_on_allocations,
               "A plug-in's heap allocations in step() fail its case (default: counted and reported apart, the "
               "verdict is the geometry's)");
}

/// The variants, the case class and the plug-ins, loaded; the replay's options as given.
bool apply_sources(const GivenValues& g, StressOptions& o) {
  std::vector<std::string> variant_names = g.variant_names;
  if (!variant_names.empty()) o.replay_options += " --variant " + CLI::detail::join(variant_names, ",");
  for (const auto& spec : g.plugin_names) o.replay_options += " --plugin " + spec;
  if (g.case_class != "both") o.replay_options += " --class " + g.case_class;
  o.classic = g.case_class != "curl";
  o.curl = g.case_class != "classic";
  if (!g.plugin_names.empty() && variant_names.empty()) variant_names = {"none"};
  if (!variants_of(variant_names, o)) return false;
  try {
    for (const auto& spec : g.plugin_names) o.plugins.push_back(nurbs_plugin::load_plugin(spec));
    nurbs_plugin::refuse_shared_names(o.plugins);
  } catch (const nurbs_plugin::PluginError& e) {
    std::fprintf(stderr, "nurbs-stress: %s\n", e.what());
    return false;
  }
  return true;
}

/// Threads, cases and the shard within their limits; then this shard's block of the cases.
bool apply_ranges(const GivenValues& g, StressOptions& o) {
  if (o.threads > kMaxThreads) {
    std::fprintf(stderr, "nurbs-stress: --threads: %u is more than %u\n", o.threads, kMaxThreads);
    return false;
  }
  if (o.count > kMaxCases) {
    std::fprintf(stderr, "nurbs-stress: --count: %llu cases is more than %llu (shard a longer run with --first)\n",
                 static_cast<unsigned long long>(o.count), static_cast<unsigned long long>(kMaxCases));
    return false;
  }
  if (o.count == 0 || o.first + o.count < o.first) {  // before sharding: a shard may hold no case
    std::fprintf(stderr, "nurbs-stress: --count: %llu cases from --first %llu is no range of case indices\n",
                 static_cast<unsigned long long>(o.count), static_cast<unsigned long long>(o.first));
    return false;
  }
  if (o.single) {
    if (g.shard) {
      std::fprintf(stderr, "nurbs-stress: --shard: a single --case is no sweep to shard\n");
      return false;
    }
    o.first = *o.single;
    o.count = 1;
    o.threads = 1;
  }
  o.sweep_first = o.first;
  o.sweep_count = o.count;
  try {
    if (g.shard) o.shard = nurbs_verify::parse_shard(*g.shard);
    std::vector<std::string> inputs;
    for (const auto& p : o.plugins) inputs.push_back(p->path());
    if (!o.json_out.empty()) nurbs_io::refuse_collisions({{"--json", o.json_out}}, inputs);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nurbs-stress: %s\n", e.what());
    return false;
  }
  std::tie(o.first, o.count) = nurbs_verify::shard_block(o.shard, o.sweep_first, o.sweep_count);
  if (o.threads == 0) o.threads = 1;
  return true;
}

/// Parses the command line; returns the exit code when the call ends here.
std::optional<int> parse_options(int argc, char** argv, StressOptions& o) {
  CLI::App app{
      "nurbs-stress: random valid curves with planted degeneracies through every interpolator variant;\n"
      "checks no NaN/inf, u strictly increasing, exact end, no stall, feed <= commanded, no allocation per\n"
      "period, batched lanes equal to their scalar twin. Exit 0 pass, 1 a failure, 2 bad input."};
  GivenValues given;
  add_options(app, o, given);
  try {
    nurbs_io::refuse_empty_list_items(app, argc, argv);
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "nurbs-stress: %s (see --help)\n", e.what());
    return 2;
  }
  if (!o.save_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.save_dir, ec);
    if (ec) {
      std::fprintf(stderr, "nurbs-stress: --save-failures: cannot create '%s': %s\n", o.save_dir.c_str(),
                   ec.message().c_str());
      return 2;
    }
  }
  o.command = nurbs_verify::sweep_command("nurbs-stress", argc, argv, {"--shard", "--json", "--threads"}, {"--quiet"});
  if (!apply_sources(given, o) || !apply_ranges(given, o)) return 2;
  if (o.isolate) o.replay_options += " --isolate";
  if (app.count("--plugin-time-limit")) {  // a replay holds the plug-in to the same limit
    char limit[32];
    std::snprintf(limit, sizeof limit, "%.17g", o.plugin_time_limit_s);
    o.replay_options += std::string(" --plugin-time-limit ") + limit;
  }
  return std::nullopt;
}

std::string replay_command(const StressOptions& o, std::uint64_t index) {
  return "nurbs-stress --seed " + std::to_string(o.seed) + " --case " + std::to_string(index) + o.replay_options;
}

/// A case and its curl companion in one line.
std::string describe_with_companion(const nurbs_stress::StressCase& c, const nurbs_stress::StressCase& curl) {
  return nurbs_stress::describe(c) + " | " + nurbs_stress::describe(curl);
}

/// A failing case on stdout: what broke, the command that replays it, and its saved curves.
void print_failure(const StressOptions& o, const nurbs_stress::StressCase& c, const nurbs_stress::StressCase& curl,
                   const std::vector<nurbs_stress::Failure>& failures) {
  std::fprintf(g_out, "FAIL %s\n", describe_with_companion(c, curl).c_str());
  for (const auto& f : failures) std::fprintf(g_out, "  %s: %s\n", f.variant.c_str(), f.what.c_str());
  std::fprintf(g_out, "  replay: %s\n", replay_command(o, c.index).c_str());
  if (o.save_dir.empty()) return;
  for (const auto* k : {&c, &curl}) {
    const std::string path = o.save_dir + "/" + k->curve.name + ".json";
    try {
      nurbs_io::write_file(path, nurbs_io::curve_to_json(k->curve), "--save-failures");
    } catch (const nurbs_io::OutputError& e) {  // the case has failed already; its curve is only lost
      std::fprintf(stderr, "nurbs-stress: %s\n", e.what());
      continue;
    }
    std::fprintf(g_out, "  curve: %s (feed %.17g mm/s, period %.17g s, chord tolerance %.17g mm)\n", path.c_str(),
                 k->feed_mm_s, k->period_s, k->chord_tol_mm);
  }
}

/// A plug-in's case on a thread of its own, each call within --plugin-time-limit: a call over it
/// is the case's failure and the sweep goes on (the call's thread is left with its own copies).
/// The case a thread's plug-in call is in (kNoCase outside one), and the sweep's seed: what a
/// crash inside the plug-in names (Cli.StressNamesTheCaseOfAPluginThatCrashes).
constexpr std::uint64_t kNoCase = ~std::uint64_t{0};
thread_local std::uint64_t t_plugin_case = kNoCase;
std::uint64_t g_seed = 0;

/// A fault inside a plug-in's call ends the sweep with one line naming the case (exit 1); one in
/// the tool's own code is the crash it is.
extern "C" void plugin_crashed(int sig) {
  if (t_plugin_case == kNoCase || !nurbs_plugin::plugin_call_in_progress()) {
    signal(sig, SIG_DFL);
    raise(sig);
    return;
  }
  char line[400];
  const int n = std::snprintf(line, sizeof line,
                              "nurbs-stress: FAIL a plug-in crashed with SIG%s in case %llu (plug-ins run in this "
                              "process; --isolate runs each case's in a child, and goes on): replay it with "
                              "nurbs-stress --seed %llu --case %llu --isolate\n",
                              sigabbrev_np(sig), static_cast<unsigned long long>(t_plugin_case),
                              static_cast<unsigned long long>(g_seed), static_cast<unsigned long long>(t_plugin_case));
  if (n > 0) [[maybe_unused]]
    const auto ignored = write(2, line, static_cast<std::size_t>(std::min(n, 399)));
  _exit(1);
}

void report_plugin_crashes(std::uint64_t seed) {
  g_seed = seed;
  struct sigaction action {};
  action.sa_handler = plugin_crashed;
  sigemptyset(&action.sa_mask);
  for (int s : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) sigaction(s, &action, nullptr);
}

/// The plug-in's case, each call watched (`on_exit`: what its exit() does).
nurbs_stress::CaseOutcome check_plugin_watched(const StressOptions& o, const nurbs_stress::StressCase& c,
                                               const std::shared_ptr<const nurbs_plugin::Plugin>& plugin,
                                               nurbs_plugin::CallWatch::Report on_exit) {
  auto job =
      std::make_shared<std::pair<nurbs_stress::StressCase, nurbs_stress::CaseOutcome>>(c, nurbs_stress::CaseOutcome{});
  const auto verdict =
      o.fail_on_allocations ? nurbs_stress::AllocationVerdict::kFailure : nurbs_stress::AllocationVerdict::kCounted;
  const auto hang = nurbs_plugin::run_watched(
      o.plugin_time_limit_s, on_exit, "nurbs-stress", [job, plugin, verdict](nurbs_plugin::CallWatch& watch) {
        t_plugin_case = job->first.index;
        job->second.failures = nurbs_stress::check_plugin_case(
            job->first, *plugin, &watch, &nurbs_testing::thread_allocations, &job->second.figures, verdict);
      });
  if (hang) return {{{plugin->name(), *hang}}, {}};
  return std::move(job->second);
}

/// The plug-in's case, in this process or (--isolate) in a child of its own.
void check_plugin(const StressOptions& o, const nurbs_stress::StressCase& c,
                  const std::shared_ptr<const nurbs_plugin::Plugin>& plugin, std::vector<nurbs_stress::Failure>& found,
                  nurbs_stress::StressFigures& figures) {
  nurbs_stress::CaseOutcome outcome =
      o.isolate ? nurbs_stress::run_case_in_child(
                      plugin->name(), [&](auto on_exit) { return check_plugin_watched(o, c, plugin, on_exit); })
                : check_plugin_watched(o, c, plugin, &nurbs_plugin::report_and_exit);
  for (auto& f : outcome.failures) found.push_back(std::move(f));
  figures.fold(outcome.figures);
}

/// Runs every case on o.threads threads.
StressResult run_cases(const StressOptions& o) {
  std::mutex io;
  std::atomic<std::uint64_t> next{0};  // cases taken, from o.first: it cannot wrap (count <= kMaxCases)
  StressResult result;
  const auto t0 = std::chrono::steady_clock::now();
  auto worker = [&] {
    nurbs_stress::StressFigures figures;  // this thread's, folded in at the end
    for (std::uint64_t taken; (taken = next.fetch_add(1)) < o.count;) {
      const std::uint64_t i = o.first + taken;
      const nurbs_stress::StressCase c = nurbs_stress::make_case(o.seed, i);
      const nurbs_stress::StressCase curl = nurbs_stress::make_curl_case(o.seed, i);
      std::vector<nurbs_stress::Failure> failures;
      for (const auto* k : {&c, &curl}) {
        if (!(k == &curl ? o.curl : o.classic)) continue;
        const std::string prefix = k == &curl ? "curl companion " : "";
        auto found = nurbs_stress::check_case(*k, o.variants, o.batched, &nurbs_testing::thread_allocations, &figures);
        for (const auto& plugin : o.plugins) check_plugin(o, *k, plugin, found, figures);
        for (auto& f : found) failures.push_back({prefix + f.variant, std::move(f.what)});
      }
      // Progress every tenth of a long run (a 10^7 run is hours).
      if (!o.quiet && o.count >= 1000 && (i - o.first + 1) % (o.count / 10) == 0) {
        std::lock_guard<std::mutex> lock(io);
        std::fprintf(stderr, "nurbs-stress: case %llu of %llu checked, %llu failed so far, %.0f s\n",
                     static_cast<unsigned long long>(i - o.first + 1), static_cast<unsigned long long>(o.count),
                     static_cast<unsigned long long>(result.failed_cases),
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      if (failures.empty() && !o.single) continue;
      std::lock_guard<std::mutex> lock(io);
      if (o.single) std::fprintf(g_out, "%s\n", describe_with_companion(c, curl).c_str());
      if (failures.empty()) continue;
      print_failure(o, c, curl, failures);
      std::fflush(g_out);
      result.add({c.index, describe_with_companion(c, curl), std::move(failures)});
    }
    std::lock_guard<std::mutex> lock(io);
    result.figures.fold(figures);
  };
  std::vector<std::thread> pool;
  try {
    for (unsigned t = 0; t < o.threads; ++t) pool.emplace_back(worker);
  } catch (const std::system_error&) {  // the system starts fewer threads: go on with those
    if (pool.empty()) worker();
  }
  for (auto& t : pool) t.join();
  std::sort_heap(result.listed.begin(), result.listed.end(), StressResult::by_index);
  return result;
}

nlohmann::json worst_json(const nurbs_stress::Worst& w) {
  if (w.variant.empty()) return nullptr;
  return {{"value", w.value}, {"case", w.case_index}, {"variant", w.variant}};
}

nlohmann::json allocations_json(const nurbs_stress::StressFigures& f);

/// The result file nurbs-merge reads: the sweep's record, the cases covered, every failure with
/// its replay command, the counts and worst figures.
nlohmann::json result_json(const StressOptions& o, const StressResult& r, double wall_s) {
  nlohmann::json failures = nlohmann::json::array();
  for (const auto& f : r.listed) {
    nlohmann::json faults = nlohmann::json::array();
    for (const auto& x : f.failures) faults.push_back({{"variant", x.variant}, {"what", x.what}});
    failures.push_back({{"case", f.index},
                        {"description", f.description},
                        {"replay", replay_command(o, f.index)},
                        {"faults", faults}});
  }
  return {{"shard", nurbs_verify::shard_record("nurbs-stress", o.command, o.shard, o.threads, wall_s,
                                               nurbs_verify::process_cpu_seconds())},
          {"seed", o.seed},
          {"sweep", {{"first", o.sweep_first}, {"count", o.sweep_count}}},
          {"cases", {{"first", o.first}, {"count", o.count}}},
          {"failed_cases", r.failed_cases},
          {"failures", failures},
          {"plugin_printed_lines", r.printed_lines},
          {"figures",
           {{"runs", r.figures.runs},
            {"periods", r.figures.periods},
            {"arc_per_feed_period", worst_json(r.figures.arc_per_feed_period)},
            {"periods_per_stall_bound", worst_json(r.figures.periods_per_stall_bound)},
            {"plugin_allocations", allocations_json(r.figures)}}}};
}

/// Each plug-in's allocations in step(), and what counted them.
nlohmann::json allocations_json(const nurbs_stress::StressFigures& f) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [name, a] : f.plugin_allocations)
    out[name] = {{"runs", a.runs},
                 {"runs_allocating", a.runs_allocating},
                 {"allocations", a.allocations},
                 {"periods", a.periods},
                 {"per_period_max", worst_json(a.per_period)},
                 {"counted", nurbs_testing::counts_c_allocations() ? "malloc" : "operator new"}};
  return out;
}

/// One line per plug-in that allocated in step(): its own figure, beside the geometric verdict.
void print_allocations(const StressOptions& o, const nurbs_stress::StressFigures& f) {
  for (const auto& [name, a] : f.plugin_allocations) {
    if (a.runs_allocating == 0) continue;
    std::fprintf(
        g_out,
        "nurbs-stress: %s allocated in step() in %llu of %llu runs: %llu allocations in %llu periods, at most "
        "%.3g per period (case %llu)%s\n",
        name.c_str(), static_cast<unsigned long long>(a.runs_allocating), static_cast<unsigned long long>(a.runs),
        static_cast<unsigned long long>(a.allocations), static_cast<unsigned long long>(a.periods), a.per_period.value,
        static_cast<unsigned long long>(a.per_period.case_index),
        o.fail_on_allocations ? "" : "; a real-time fault, not a geometric one (--fail-on-allocations fails it)");
  }
}

}  // namespace

int main(int argc, char** argv) {
  StressOptions options;
  if (const auto exit_code = parse_options(argc, argv, options)) return *exit_code;
  const auto t0 = std::chrono::steady_clock::now();
  g_out = nurbs_io::tool_stdout();
  std::optional<nurbs_plugin::PrintsDuring> prints;  // a plug-in's prints stay out of the sweep's lines
  if (!options.plugins.empty()) prints.emplace(), report_plugin_crashes(options.seed);
  StressResult result = run_cases(options);
  if (prints) {
    const auto during = prints->close();
    const auto loading = nurbs_plugin::printed_outside_runs();
    result.printed_lines = during.lines + loading.lines;
    const auto& first = !loading.first.empty() ? loading.first : during.first;
    if (result.printed_lines > 0)
      std::fprintf(
          g_out,
          "nurbs-stress: the plug-ins printed %zu lines on stdout, kept out of this output (the first: \"%s\")\n",
          result.printed_lines, first.empty() ? "" : first.front().c_str());
  }
  const std::uint64_t failed = result.failed_cases;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!options.json_out.empty()) {
    try {
      nurbs_io::write_file(options.json_out, result_json(options, result, seconds).dump(1) + "\n", "--json");
    } catch (const nurbs_io::OutputError& e) {
      std::fprintf(stderr, "nurbs-stress: %s\n", e.what());
      return 2;
    }
  }
  const std::string shard = options.shard.count > 1 ? " (shard " + std::to_string(options.shard.index) + "/" +
                                                          std::to_string(options.shard.count) + ")"
                                                    : "";
  print_allocations(options, result.figures);
  std::fprintf(g_out, "nurbs-stress: seed %llu, cases %llu..%llu%s: %llu failed, %.1f s (%u threads)\n",
               static_cast<unsigned long long>(options.seed), static_cast<unsigned long long>(options.first),
               static_cast<unsigned long long>(options.first + options.count) - 1, shard.c_str(),
               static_cast<unsigned long long>(failed), seconds, options.threads);
  return failed ? 1 : 0;
}
