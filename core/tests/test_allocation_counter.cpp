// The counter the no-allocation checks rest on: if it missed allocations, every
// "the per-period call allocated" assertion would pass vacuously.
#include <gtest/gtest.h>

#include <memory>
#include <thread>
#include <vector>

#include "allocation_counter.hpp"

TEST(AllocationCounter, CountsEveryOperatorNewOfThisThreadOnly) {
  const std::size_t before = nurbs_testing::thread_allocations();
  auto one = std::make_unique<double>(1.0);
  std::vector<int> many;
  many.reserve(64);
  EXPECT_EQ(nurbs_testing::thread_allocations() - before, 2u);
  std::size_t in_other_thread = 0;
  std::vector<int> kept;  // filled by the other thread, so its allocation cannot be elided
  // std::thread's own state may allocate here; what the other thread does must not count.
  const std::size_t before_thread = nurbs_testing::thread_allocations();
  std::thread other([&] {
    const std::size_t start = nurbs_testing::thread_allocations();
    kept.reserve(100);
    in_other_thread = nurbs_testing::thread_allocations() - start;
  });
  other.join();
  const std::size_t in_this_thread = nurbs_testing::thread_allocations() - before_thread;
  EXPECT_EQ(in_other_thread, 1u);
  EXPECT_LE(in_this_thread, 1u);
}
