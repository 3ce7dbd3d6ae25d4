#pragma once
// Per-period latency samples and their distribution. Google Benchmark's statistics work
// across repetitions; a real-time engineer needs the distribution across periods, so each
// benchmark records one sample per timed batch here and exports p50/p99/p99.9/max as
// counters.

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <vector>

namespace bench {

class LatencyRecorder {
 public:
  /// Samples are stored in a buffer allocated here, before timing starts.
  explicit LatencyRecorder(std::size_t capacity = 1u << 21) { samples_.reserve(capacity); }

  void add(double ns_per_period) noexcept {
    if (samples_.size() < samples_.capacity()) samples_.push_back(ns_per_period);
  }

  struct Summary {
    double p50 = 0, p99 = 0, p999 = 0, max = 0, mean = 0;
    std::size_t samples = 0;
  };

  Summary summary() {
    Summary s;
    s.samples = samples_.size();
    if (samples_.empty()) return s;
    std::sort(samples_.begin(), samples_.end());
    auto at = [&](double q) {
      return samples_[std::min(samples_.size() - 1, static_cast<std::size_t>(q * samples_.size()))];
    };
    s.p50 = at(0.5);
    s.p99 = at(0.99);
    s.p999 = at(0.999);
    s.max = samples_.back();
    double sum = 0;
    for (double v : samples_) sum += v;
    s.mean = sum / static_cast<double>(samples_.size());
    return s;
  }

 private:
  std::vector<double> samples_;
};

using Clock = std::chrono::steady_clock;

/// Cost of one pair of Clock::now() calls, ns (median of many), subtracted from samples.
inline double clock_overhead_ns() {
  static const double overhead = [] {
    std::vector<double> v;
    for (int i = 0; i < 20001; ++i) {
      const auto a = Clock::now();
      const auto b = Clock::now();
      v.push_back(std::chrono::duration<double, std::nano>(b - a).count());
    }
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  }();
  return overhead;
}

}  // namespace bench
