#pragma once
// --benchmark_out for the suite's Google Benchmark tools, written as every tool writes a file
// (nurbs_io/output_file.hpp): Google Benchmark opens the file itself when it starts, which
// truncated a tool's own input (a curve file became 0 bytes, even when the filter matched
// nothing) and never said that a write failed (/dev/full, exit 0). The tools take the option
// out of argv and write the file through a reporter of their own (BenchOutput.ABenchmarkOut...).

#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "nurbs_io/output_file.hpp"

namespace bench {

/// --benchmark_out=FILE and --benchmark_out_format=json|console|csv, taken out of argv (the
/// format is json by default, as Google Benchmark's); an unknown format throws OutputError.
struct BenchmarkOut {
  std::string path;
  std::string format = "json";
};
BenchmarkOut take_benchmark_out(int& argc, char** argv);

/// Runs the selected benchmarks, shown as Google Benchmark shows them and written to `out`
/// (if it names a file) once they have run. Refuses an output that is one of `inputs` before
/// anything runs. Throws OutputError (exit 2) for that, a failed write, or a filter that
/// matched no benchmark (nothing measured is no result). Returns how many ran.
std::size_t run_benchmarks(const BenchmarkOut& out, const std::vector<std::string>& inputs);

}  // namespace bench
