#include "cyclictest_baseline.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include <nlohmann/json.hpp>

namespace nurbs_cyclic {

std::optional<CyclictestResult> run_cyclictest(std::uint64_t period_ns, double seconds, const RealtimeRequest& request,
                                               std::string& error) {
  char dir_template[] = "/tmp/nurbs-cyclictest.XXXXXX";
  if (!mkdtemp(dir_template)) {
    error = "cannot make a temporary folder for cyclictest's output";
    return std::nullopt;
  }
  const std::string dir = dir_template, json_path = dir + "/cyclictest.json";
  CyclictestResult r;
  r.command = "cyclictest -t1 -q -i " + std::to_string(std::max<std::uint64_t>(1, period_ns / 1000)) + " -D " +
              std::to_string(static_cast<long>(std::ceil(seconds))) + " -h " + std::to_string(kCyclictestHistogramUs);
  r.command += request.realtime ? " -m -p " + std::to_string(request.priority) : " -p 0";
  if (request.cpu >= 0) r.command += " -a " + std::to_string(request.cpu);
  const std::string shell = r.command + " --json=" + json_path + " >/dev/null 2>" + dir + "/stderr.txt";
  const int status = std::system(shell.c_str());
  std::ifstream in(json_path);
  nlohmann::json doc;
  if (status == 0 && in) doc = nlohmann::json::parse(in, nullptr, false);
  std::ifstream err_in(dir + "/stderr.txt");
  std::string first_line;
  std::getline(err_in, first_line);
  std::remove(json_path.c_str());
  std::remove((dir + "/stderr.txt").c_str());
  rmdir(dir.c_str());
  if (status != 0 || doc.is_discarded() || !doc.contains("thread") || !doc["thread"].contains("0")) {
    error = "cyclictest " + std::string(status == 127 * 256 ? "not found (Debian's rt-tests)" : "failed") +
            (first_line.empty() ? "" : ": " + first_line);
    return std::nullopt;
  }
  const auto& t = doc["thread"]["0"];
  r.cycles = t.value("cycles", std::uint64_t{0});
  r.min_us = t.value("min", 0.0);
  r.avg_us = t.value("avg", 0.0);
  r.max_us = t.value("max", 0.0);
  if (t.contains("histogram"))
    for (const auto& [bin, count] : t["histogram"].items()) {
      const auto b = static_cast<std::size_t>(std::stoul(bin));
      if (r.histogram_us.size() <= b) r.histogram_us.resize(b + 1, 0);
      r.histogram_us[b] = count.get<std::uint64_t>();
    }
  r.p99_us = cyclictest_percentile_us(r.histogram_us, r.cycles, r.max_us, 0.99);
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
