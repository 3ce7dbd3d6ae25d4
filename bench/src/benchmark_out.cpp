#include "benchmark_out.hpp"

#include <cstring>

#include "nurbs_io/tool_stdout.hpp"

namespace bench {
namespace {

/// Takes "--name=VALUE" at argv[i] out of argv; whether it was there.
bool take(int& argc, char** argv, int i, const char* name, std::string& value) {
  const std::size_t n = std::strlen(name);
  if (std::strncmp(argv[i], name, n) != 0 || argv[i][n] != '=') return false;
  value = argv[i] + n + 1;
  for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
  --argc;
  return true;
}

/// Shows every report on the display and writes it to the file, as Google Benchmark does with
/// its own --benchmark_out.
class TeeReporter : public benchmark::BenchmarkReporter {
 public:
  TeeReporter(benchmark::BenchmarkReporter* display, benchmark::BenchmarkReporter* file)
      : display_(display), file_(file) {}
  bool ReportContext(const Context& context) override {
    const bool shown = display_->ReportContext(context);
    return file_->ReportContext(context) && shown;
  }
  void ReportRuns(const std::vector<Run>& runs) override {
    display_->ReportRuns(runs);
    file_->ReportRuns(runs);
  }
  void Finalize() override {
    display_->Finalize();
    file_->Finalize();
  }

 private:
  benchmark::BenchmarkReporter* display_;
  benchmark::BenchmarkReporter* file_;
};

/// The file's reporter for --benchmark_out_format. Google Benchmark deprecates its CSV reporter
/// but still offers it (its own --benchmark_out_format=csv): kept, its warning quiet.
std::unique_ptr<benchmark::BenchmarkReporter> file_reporter(const std::string& format) {
  if (format == "json") return std::make_unique<benchmark::JSONReporter>();
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
  if (format == "csv") return std::make_unique<benchmark::CSVReporter>();
#pragma GCC diagnostic pop
  return std::make_unique<benchmark::ConsoleReporter>(benchmark::ConsoleReporter::OO_None);
}

}  // namespace

BenchmarkOut take_benchmark_out(int& argc, char** argv) {
  BenchmarkOut out;
  for (int i = 1; i < argc;)
    if (!take(argc, argv, i, "--benchmark_out", out.path) && !take(argc, argv, i, "--benchmark_out_format", out.format))
      ++i;
  if (out.format != "json" && out.format != "csv" && out.format != "console")
    throw nurbs_io::OutputError("--benchmark_out_format: '" + out.format + "' is not json, csv or console");
  return out;
}

std::size_t run_benchmarks(const BenchmarkOut& out, const std::vector<std::string>& inputs) {
  benchmark::BenchmarkReporter* display = benchmark::CreateDefaultDisplayReporter();
  display->SetOutputStream(&nurbs_io::tool_cout());  // a plug-in's prints are not the table's
  if (out.path.empty()) {
    const std::size_t ran = benchmark::RunSpecifiedBenchmarks(display);
    if (ran == 0) throw nurbs_io::OutputError("--benchmark_filter: no benchmark matched (nothing was measured)");
    return ran;
  }
  nurbs_io::refuse_collisions({{"--benchmark_out", out.path}}, inputs);
  nurbs_io::OutputFile file(out.path, "--benchmark_out");
  const auto reporter = file_reporter(out.format);
  reporter->SetOutputStream(&file.stream());
  reporter->SetErrorStream(&file.stream());
  TeeReporter tee(display, reporter.get());
  const std::size_t ran = benchmark::RunSpecifiedBenchmarks(&tee);
  if (ran == 0) throw nurbs_io::OutputError("--benchmark_filter: no benchmark matched: " + out.path + " not written");
  file.commit();
  return ran;
}

}  // namespace bench
