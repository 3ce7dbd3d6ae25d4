#pragma once
// A sum of many enclosures whose own rounding stays near one ulp of the total: each outward
// rounded addition widens a running sum by an ulp of it, so 10^4 pieces added in a row are
// 2e-12 relative wide from rounding alone, past the 1e-12 a length is decided at
// (CertifiedTier.SeededRandomCurvesStepsHoldTheFiftyDigitFigures). Added in pairs of equal
// counts (a binary counter's carries), the widening is one ulp a level, log2(n) in all.

#include <array>
#include <cstdint>

namespace nurbs_verify {

template <class I>
class PairwiseSum {
 public:
  void add(I x) {
    std::size_t level = 0;
    for (; count_ >> level & 1; ++level) x = levels_[level] + x;  // carry: two sums of 2^level each
    levels_[level] = x;
    ++count_;
  }
  /// The sum, the smallest partial sums first.
  I total() const {
    I sum(0.0);
    for (std::size_t level = 0; level < kLevels; ++level)
      if (count_ >> level & 1) sum += levels_[level];
    return sum;
  }

 private:
  static constexpr std::size_t kLevels = 64;
  std::array<I, kLevels> levels_{};
  std::uint64_t count_ = 0;
};

}  // namespace nurbs_verify
