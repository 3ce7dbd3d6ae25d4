#pragma once
// Counts the heap allocations of the calling thread, the same way in every tool: every malloc,
// calloc, realloc and aligned allocation (operator new included), of C and C++ code alike, a
// plug-in's too (allocation_counter.cpp interposes glibc's allocator in whatever links
// nurbs::allocation_counter). In a sanitized build the sanitizer owns malloc: there it counts
// operator new only (counts_c_allocations() says which). A test or a stress run on several
// threads proves of each thread's periods that they do not allocate.
#include <cstddef>

namespace nurbs_testing {
std::size_t thread_allocations() noexcept;
/// True when thread_allocations() sees C's malloc family, false when operator new's only.
bool counts_c_allocations() noexcept;
}  // namespace nurbs_testing
