#pragma once
// Cycle times as nurbs-cyclic records them: fixed histograms allocated before the real-time loop
// (adding never allocates), percentiles exact to a bin, and the 1 us bins of cyclictest's -h.

#include <algorithm>
#include <cstdint>
#include <vector>

namespace nurbs_cyclic {

/// Fine bins, ns, up to kFineSpanNs: an interpolator's period is tens of ns.
inline constexpr std::uint64_t kFineBinNs = 10;
inline constexpr std::uint64_t kFineSpanNs = 1'000'000;
/// Coarse bins (cyclictest -h's 1 us), up to kCoarseSpanNs; longer times are overflows,
/// their maximum kept exactly.
inline constexpr std::uint64_t kCoarseBinNs = 1000;
inline constexpr std::uint64_t kCoarseSpanNs = 100'000'000;

class CycleHistogram {
 public:
  CycleHistogram() : fine_(kFineSpanNs / kFineBinNs, 0), coarse_(kCoarseSpanNs / kCoarseBinNs, 0) {}

  void add(std::uint64_t ns) noexcept {
    if (ns < kFineSpanNs) ++fine_[ns / kFineBinNs];
    if (ns < kCoarseSpanNs)
      ++coarse_[ns / kCoarseBinNs];
    else
      ++overflow_;
    ++count_;
    sum_ += ns;
    max_ = std::max(max_, ns);
    min_ = std::min(min_, ns);
  }

  std::uint64_t count() const noexcept { return count_; }
  std::uint64_t overflow() const noexcept { return overflow_; }
  std::uint64_t max() const noexcept { return max_; }
  std::uint64_t min() const noexcept { return count_ ? min_ : 0; }
  double mean() const noexcept { return count_ ? static_cast<double>(sum_) / static_cast<double>(count_) : 0; }

  /// The time at or below which at least a fraction q of the cycles fall, ns: a bin's upper
  /// edge (10 ns below 1 ms, 1 us above), never above the maximum.
  std::uint64_t percentile(double q) const noexcept {
    if (count_ == 0) return 0;
    const auto need = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(q * static_cast<double>(count_) + 0.5));
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < fine_.size(); ++b)
      if ((seen += fine_[b]) >= need) return std::min(max_, (b + 1) * kFineBinNs);
    seen = 0;
    for (std::size_t b = 0; b < coarse_.size(); ++b)
      if ((seen += coarse_[b]) >= need) return std::min(max_, (b + 1) * kCoarseBinNs);
    return max_;
  }

  /// Counts per 1 us bin from 0 up to the last non-empty one (overflows apart).
  std::vector<std::uint64_t> report_bins() const {
    std::size_t last = coarse_.size();
    while (last > 0 && coarse_[last - 1] == 0) --last;
    return {coarse_.begin(), coarse_.begin() + static_cast<std::ptrdiff_t>(last)};
  }

 private:
  std::vector<std::uint64_t> fine_, coarse_;
  std::uint64_t overflow_ = 0, count_ = 0, sum_ = 0, max_ = 0, min_ = UINT64_MAX;
};

}  // namespace nurbs_cyclic
