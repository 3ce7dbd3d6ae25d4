// nurbs-bench-reference: what the reference costs a step, certified tier beside the 50-digit one
// it is cross-checked with (docs/timing.md). Each bundled curve is run once by chord-limited at
// 30 mm/s, T = 1 ms, e_max = 1 um (the issue #36 workload); every iteration measures the next of
// its steps, as nurbs-verify does: arc length, chord error, evaluation error, curvature. The
// steps/s counter is the figure; the ratio of the two tiers' is the speed-up.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>
#include <vector>

#include "benchmark_out.hpp"
#include "bundled_data.hpp"
#include "nurbs_io/curve_file.hpp"
#include "nurbs_verify/measurement.hpp"

namespace {

/// The issue #36 run: chord-limited, 30 mm/s, 1 ms, 1 um.
nurbs_verify::RunConfig workload() {
  nurbs_verify::RunConfig c;
  c.source = nurbs_verify::CoreSource{nurbs::Variant::kChordLimited};
  c.feed_mm_s = 30;
  c.period_s = 1e-3;
  c.chord_tol_mm = 1e-3;
  return c;
}

struct Workload {
  explicit Workload(const std::string& name)
      : curve(nurbs_io::load_curve(bench::bundled_data_dir() + "/curves/" + name + ".json")),
        reference(nurbs_verify::make_reference(curve.data)),
        certified(nurbs_verify::make_certified(curve.data)),
        periods(nurbs_verify::run_core(curve, workload())) {}
  nurbs_io::LoadedCurve curve;
  nurbs_verify::ReferenceCurve reference;
  nurbs_verify::CertifiedCurve certified;
  std::vector<nurbs_verify::CommandedPeriod> periods;
};

template <bool kCertified>
void bm_step(benchmark::State& state, const std::string& name) {
  const Workload w(name);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& p = w.periods[k];
    k = k + 1 < w.periods.size() ? k + 1 : 0;
    if constexpr (kCertified)
      benchmark::DoNotOptimize(nurbs_verify::measure_step(w.certified, w.reference, p, 1e-3));
    else
      benchmark::DoNotOptimize(nurbs_verify::measure_step(w.reference, p, 1e-3));
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

int main(int argc, char** argv) {
  for (const char* name : {"paper-table1", "butterfly", "circle-r10", "line-3d"}) {
    benchmark::RegisterBenchmark((std::string("reference/certified/") + name).c_str(), bm_step<true>, name)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark((std::string("reference/mp50/") + name).c_str(), bm_step<false>, name)
        ->Unit(benchmark::kMicrosecond);
  }
  try {
    const bench::BenchmarkOut out = bench::take_benchmark_out(argc, argv);
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
    std::vector<std::string> inputs;
    for (const char* name : {"paper-table1", "butterfly", "circle-r10", "line-3d"})
      inputs.push_back(bench::bundled_data_dir() + "/curves/" + name + ".json");
    bench::run_benchmarks(out, inputs);
  } catch (const nurbs_io::OutputError& e) {
    std::fprintf(stderr, "nurbs-bench-reference: %s\n", e.what());
    return 2;
  }
  benchmark::Shutdown();
  return 0;
}
