// The counter the no-allocation checks rest on: if it missed allocations, every
// "the per-period call allocated" assertion would pass vacuously.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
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
  // std::thread's state and glibc's TLS vector for the new thread are allocated here; what the
  // other thread does must not count.
  const std::size_t before_thread = nurbs_testing::thread_allocations();
  std::thread other([&] {
    const std::size_t start = nurbs_testing::thread_allocations();
    kept.reserve(100);
    in_other_thread = nurbs_testing::thread_allocations() - start;
  });
  other.join();
  const std::size_t in_this_thread = nurbs_testing::thread_allocations() - before_thread;
  EXPECT_EQ(in_other_thread, 1u);
  EXPECT_LE(in_this_thread, 2u);
}

// A C plug-in's malloc counts like a C++ new (nurbs-stress and nurbs-bench see the same figure);
// a sanitized build, whose sanitizer owns malloc, says it does not see them.
TEST(AllocationCounter, CountsCsMallocFamilyWhereTheBuildCan) {
  if (!nurbs_testing::counts_c_allocations()) GTEST_SKIP() << "sanitized build: operator new only";
  void* (*volatile allocate)(std::size_t) = &std::malloc;  // volatile: the call cannot be elided
  void* (*volatile reallocate)(void*, std::size_t) = &std::realloc;
  int (*volatile aligned)(void**, std::size_t, std::size_t) = &posix_memalign;
  const std::size_t before = nurbs_testing::thread_allocations();
  void* p = allocate(40);
  p = reallocate(p, 4000);
  void* q = nullptr;
  ASSERT_EQ(aligned(&q, 64, 128), 0);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(q) % 64, 0u);
  EXPECT_EQ(nurbs_testing::thread_allocations() - before, 3u);
  std::free(p);
  std::free(q);
  EXPECT_EQ(aligned(&q, 3, 128), EINVAL);
}
