#include "cyclictest_baseline.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "nurbs_io/child_process.hpp"

namespace nurbs_cyclic {

namespace {

/// A folder of our own for cyclictest's files, under $TMPDIR (else /tmp); empty when none can be made.
std::string make_temp_folder() {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/nurbs-cyclictest.XXXXXX";
  return mkdtemp(pattern.data()) ? pattern : std::string();
}

std::string first_line_of(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line.substr(0, 200);
}

/// cyclictest's --json: its thread 0's figures and histogram. Throws on anything else.
void read_cyclictest_json(const std::string& path, CyclictestResult& r) {
  std::ifstream in(path);
  const auto doc = nlohmann::json::parse(in);
  const auto& t = doc.at("thread").at("0");
  r.cycles = t.value("cycles", std::uint64_t{0});
  r.min_us = t.value("min", 0.0);
  r.avg_us = t.value("avg", 0.0);
  r.max_us = t.value("max", 0.0);
  if (t.contains("histogram"))
    for (const auto& [bin, count] : t["histogram"].items()) {
      const auto b = static_cast<std::size_t>(std::stoul(bin));
      if (b > kCyclictestHistogramUs) throw std::out_of_range("histogram bin " + bin);
      if (r.histogram_us.size() <= b) r.histogram_us.resize(b + 1, 0);
      r.histogram_us[b] = count.get<std::uint64_t>();
    }
  r.p99_us = cyclictest_percentile_us(r.histogram_us, r.cycles, r.max_us, 0.99);
}

}  // namespace

std::optional<CyclictestResult> run_cyclictest(std::uint64_t period_ns, double seconds, const RealtimeRequest& request,
                                               std::string& error) {
  const std::string dir = make_temp_folder();
  if (dir.empty()) {
    error = "cannot make a temporary folder for cyclictest's output";
    return std::nullopt;
  }
  const std::string json_path = dir + "/cyclictest.json", stderr_path = dir + "/stderr.txt";
  for (const auto& path : {dir, json_path, stderr_path}) nurbs_io::remove_on_signal(path);
  std::vector<std::string> args = {"cyclictest",
                                   "-t1",
                                   "-q",
                                   "-i",
                                   std::to_string(std::max<std::uint64_t>(1, period_ns / 1000)),
                                   "-D",
                                   std::to_string(static_cast<long>(std::ceil(seconds))),
                                   "-h",
                                   std::to_string(kCyclictestHistogramUs)};
  if (request.realtime)
    args.insert(args.end(), {"-m", "-p", std::to_string(request.priority)});
  else
    args.insert(args.end(), {"-p", "0"});
  if (request.cpu >= 0) args.insert(args.end(), {"-a", std::to_string(request.cpu)});
  CyclictestResult r;
  for (const auto& a : args) r.command += (r.command.empty() ? "" : " ") + a;
  args.push_back("--json=" + json_path);
  int code = -1;
  try {
    nurbs_io::ChildProcess cyclictest(args, "", stderr_path);
    code = cyclictest.wait();
  } catch (const nurbs_io::SpawnError& e) {
    error = std::string(e.what()) + " (Debian's rt-tests)";
  }
  if (code == 0) try {
      read_cyclictest_json(json_path, r);
    } catch (const std::exception& e) {
      error = "cyclictest wrote no result nurbs-cyclic can read (" + std::string(e.what()).substr(0, 120) + ")";
    }
  else if (code > 0)
    error = "cyclictest failed (exit code " + std::to_string(code) + ")";
  if (const std::string why = first_line_of(stderr_path); !why.empty() && !error.empty()) error += ": " + why;
  for (const auto& path : {json_path, stderr_path, dir}) {
    if (std::remove(path.c_str()) != 0) rmdir(path.c_str());
    nurbs_io::unregister_removal(path);
  }
  if (!error.empty()) return std::nullopt;
  return r;
}

double cyclictest_percentile_us(const std::vector<std::uint64_t>& histogram_us, std::uint64_t cycles, double max_us,
                                double q) {
  if (cycles == 0) return 0;
  const auto need = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(q * static_cast<double>(cycles) + 0.5));
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < histogram_us.size(); ++b)
    if ((seen += histogram_us[b]) >= need) return std::min(max_us, static_cast<double>(b + 1));
  return max_us;
}

}  // namespace nurbs_cyclic
