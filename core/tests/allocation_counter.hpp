#pragma once
// Counts every global operator new in the test binary (allocation_counter.cpp replaces
// the global allocation functions), so a test can prove a call does not allocate.
#include <cstddef>

namespace alloc_test {
std::size_t allocations();
}
