#pragma once
// Counts the global operator new calls of the calling thread (allocation_counter.cpp
// replaces the global allocation functions of whatever links nurbs::allocation_counter),
// so a test or a stress run on several threads proves of each thread's periods that they
// do not allocate.
#include <cstddef>

namespace nurbs_testing {
std::size_t thread_allocations();
}
