#pragma once
// The three cache states a period is timed in: warm (the loop's own data stay in cache),
// cold (the interpolator's and curve's data flushed from every cache level before each
// period), polluted (a buffer larger than the last-level cache swept before each period,
// as another task on the controller would).

#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace bench {

enum class CacheState { kWarm, kCold, kPolluted };

inline const char* cache_state_name(CacheState c) {
  switch (c) {
    case CacheState::kWarm: return "warm";
    case CacheState::kCold: return "cold";
    case CacheState::kPolluted: return "polluted";
  }
  return "?";
}

/// Evicts [p, p + bytes) from every cache level.
inline void flush_range(const void* p, std::size_t bytes) noexcept {
  const auto* c = static_cast<const char*>(p);
  for (std::size_t i = 0; i < bytes; i += 64) {
#if defined(__x86_64__) || defined(__i386__)
    _mm_clflush(c + i);
#elif defined(__aarch64__)
    asm volatile("dc civac, %0" ::"r"(c + i) : "memory");
#endif
  }
#if defined(__x86_64__) || defined(__i386__)
  _mm_mfence();
#elif defined(__aarch64__)
  asm volatile("dsb ish" ::: "memory");
#endif
}

/// A 32 MiB buffer (beyond this machine's last-level cache) to sweep.
class Polluter {
 public:
  Polluter() : buffer_(32u << 20, 1) {}
  void sweep() noexcept {
    for (std::size_t i = 0; i < buffer_.size(); i += 64) buffer_[i] = static_cast<std::uint8_t>(buffer_[i] + 1);
    sink_ = buffer_[buffer_.size() / 2];
  }

 private:
  std::vector<std::uint8_t> buffer_;
  volatile std::uint8_t sink_ = 0;
};

/// The one polluter of the process, made on first use (only polluted benchmarks pay for it).
inline Polluter& shared_polluter() {
  static Polluter polluter;
  return polluter;
}

}  // namespace bench
