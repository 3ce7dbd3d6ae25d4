// nurbs-stress: the seeded stress suite. Runs --count random cases of stream --seed through
// every variant (and the batched one) and checks the invariants of every period; prints
// each failure with the seed and case that replay it (--case) and, with --save-failures,
// writes the failing curve as a curve file. Exit codes: 0 all cases pass, 1 a failure,
// 2 bad input.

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
#include <vector>

#include <CLI/CLI.hpp>

#include "allocation_counter.hpp"
#include "nurbs_verify/plugin.hpp"
#include "stress.hpp"

namespace {

/// Most threads a run may ask for (cases are independent; beyond the machine's cores it only costs memory).
constexpr unsigned kMaxThreads = 1024;
/// Most cases one call may run: 10^9 is about a year of this 2-core machine (3-6 ms a case).
constexpr std::uint64_t kMaxCases = 1'000'000'000;

struct StressOptions {
  std::uint64_t seed = 1, count = 1000, first = 0;
  std::int64_t single = -1;  ///< --case, or -1
  std::vector<nurbs::Variant> variants;
  bool batched = false;
  unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  std::string save_dir;
  bool quiet = false;
  std::vector<std::unique_ptr<nurbs_verify::Plugin>> plugins;  ///< --plugin PATH.so[:NAME], each case through each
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

/// Parses the command line; returns the exit code when the call ends here.
std::optional<int> parse_options(int argc, char** argv, StressOptions& o) {
  CLI::App app{
      "nurbs-stress: random valid curves with planted degeneracies through every interpolator variant;\n"
      "checks no NaN/inf, u strictly increasing, exact end, no stall, feed <= commanded, no allocation per\n"
      "period, batched lanes equal to their scalar twin. Exit 0 pass, 1 a failure, 2 bad input."};
  std::vector<std::string> variant_names;
  // CLI11 reads "-1" into an unsigned number as 2^64 - 1 and clamps 2^64: both are refused here.
  const CLI::Validator unsigned_number(
      [](std::string& v) -> std::string {
        errno = 0;
        char* end = nullptr;
        std::strtoull(v.c_str(), &end, 10);
        if (v.empty() || v.find('-') != std::string::npos || end != v.c_str() + v.size())
          return "'" + v.substr(0, 40) + "' is not a whole number >= 0";
        if (errno == ERANGE) return "'" + v.substr(0, 40) + "' does not fit in 64 bits";
        return "";
      },
      "UINT");
  app.add_option("--seed", o.seed, "Stream of cases (any 64-bit number)")->check(unsigned_number);
  app.add_option("--count", o.count, "Cases to run")->check(unsigned_number);
  app.add_option("--first", o.first, "Index of the first case")->check(unsigned_number);
  app.add_option("--case", o.single, "Run only this case, and describe it")->check(unsigned_number);
  app.add_option("--variant", variant_names, "Variants (default: every variant and batched)")->delimiter(',');
  std::vector<std::string> plugin_names;
  app.add_option("--plugin", plugin_names,
                 "Also run each case through this plug-in, PATH.so[:NAME] (nurbs_interp/plugin.h); with --plugin "
                 "and no --variant, only the plug-ins run")
      ->delimiter(',');
  app.add_option("--threads", o.threads, "Threads (cases are independent)");
  app.add_option("--save-failures", o.save_dir, "Write each failing case's curve to DIR/stress-SEED-CASE.json");
  app.add_flag("--quiet", o.quiet, "Only failures and the summary (no progress lines on stderr)");
  try {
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
  if (!plugin_names.empty() && variant_names.empty()) variant_names = {"none"};
  if (!variants_of(variant_names, o)) return 2;
  for (const auto& spec : plugin_names) {
    const auto parsed = nurbs_verify::parse_plugin_variant("plugin:" + spec);
    try {
      o.plugins.push_back(std::make_unique<nurbs_verify::Plugin>(parsed->first, parsed->second));
    } catch (const nurbs_verify::PluginError& e) {
      std::fprintf(stderr, "nurbs-stress: --plugin: %s\n", e.what());
      return 2;
    }
  }
  if (o.threads > kMaxThreads) {
    std::fprintf(stderr, "nurbs-stress: --threads: %u is more than %u\n", o.threads, kMaxThreads);
    return 2;
  }
  if (o.count > kMaxCases) {
    std::fprintf(stderr, "nurbs-stress: --count: %llu cases is more than %llu (shard a longer run with --first)\n",
                 static_cast<unsigned long long>(o.count), static_cast<unsigned long long>(kMaxCases));
    return 2;
  }
  if (o.count == 0 || o.first + o.count < o.first) {
    std::fprintf(stderr, "nurbs-stress: --count: %llu cases from --first %llu is no range of case indices\n",
                 static_cast<unsigned long long>(o.count), static_cast<unsigned long long>(o.first));
    return 2;
  }
  if (o.single >= 0) {
    o.first = static_cast<std::uint64_t>(o.single);
    o.count = 1;
    o.threads = 1;
  }
  if (o.threads == 0) o.threads = 1;
  return std::nullopt;
}

/// A failing case on stdout: what broke, the command that replays it, and its saved curve.
void print_failure(const StressOptions& o, const nurbs_stress::StressCase& c,
                   const std::vector<nurbs_stress::Failure>& failures) {
  std::printf("FAIL %s\n", nurbs_stress::describe(c).c_str());
  for (const auto& f : failures) std::printf("  %s: %s\n", f.variant.c_str(), f.what.c_str());
  std::printf("  replay: nurbs-stress --seed %llu --case %llu\n", static_cast<unsigned long long>(o.seed),
              static_cast<unsigned long long>(c.index));
  if (!o.save_dir.empty()) {
    const std::string path = o.save_dir + "/" + c.curve.name + ".json";
    std::ofstream(path) << nurbs_io::curve_to_json(c.curve);
    std::printf("  curve: %s (feed %.17g mm/s, period %.17g s, chord tolerance %.17g mm)\n", path.c_str(), c.feed_mm_s,
                c.period_s, c.chord_tol_mm);
  }
}

/// Runs every case on o.threads threads; returns the number of failed cases.
std::uint64_t run_cases(const StressOptions& o) {
  std::mutex io;
  std::atomic<std::uint64_t> next{o.first}, failed_cases{0};
  const auto t0 = std::chrono::steady_clock::now();
  auto worker = [&] {
    for (std::uint64_t i; (i = next.fetch_add(1)) < o.first + o.count;) {
      const nurbs_stress::StressCase c = nurbs_stress::make_case(o.seed, i);
      auto failures = nurbs_stress::check_case(c, o.variants, o.batched, &nurbs_testing::thread_allocations);
      for (const auto& plugin : o.plugins)
        for (auto& f : nurbs_stress::check_plugin_case(c, *plugin, &nurbs_testing::thread_allocations))
          failures.push_back(std::move(f));
      // Progress every tenth of a long run (a 10^7 run is hours).
      if (!o.quiet && o.count >= 1000 && (i - o.first + 1) % (o.count / 10) == 0) {
        std::lock_guard<std::mutex> lock(io);
        std::fprintf(stderr, "nurbs-stress: case %llu of %llu checked, %llu failed so far, %.0f s\n",
                     static_cast<unsigned long long>(i - o.first + 1), static_cast<unsigned long long>(o.count),
                     static_cast<unsigned long long>(failed_cases.load()),
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      if (failures.empty() && o.single < 0) continue;
      std::lock_guard<std::mutex> lock(io);
      if (o.single >= 0) std::printf("%s\n", nurbs_stress::describe(c).c_str());
      if (failures.empty()) continue;
      ++failed_cases;
      print_failure(o, c, failures);
      std::fflush(stdout);
    }
  };
  std::vector<std::thread> pool;
  try {
    for (unsigned t = 0; t < o.threads; ++t) pool.emplace_back(worker);
  } catch (const std::system_error&) {  // the system starts fewer threads: go on with those
    if (pool.empty()) worker();
  }
  for (auto& t : pool) t.join();
  return failed_cases.load();
}

}  // namespace

int main(int argc, char** argv) {
  StressOptions options;
  if (const auto exit_code = parse_options(argc, argv, options)) return *exit_code;
  const auto t0 = std::chrono::steady_clock::now();
  const std::uint64_t failed = run_cases(options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("nurbs-stress: seed %llu, cases %llu..%llu: %llu failed, %.1f s (%u threads)\n",
              static_cast<unsigned long long>(options.seed), static_cast<unsigned long long>(options.first),
              static_cast<unsigned long long>(options.first + options.count - 1),
              static_cast<unsigned long long>(failed), seconds, options.threads);
  return failed ? 1 : 0;
}
