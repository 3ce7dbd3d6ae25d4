#pragma once
// Counts heap allocations made anywhere in the process (malloc, calloc, realloc and so
// every operator new, C and C++ peers alike), by interposing glibc's allocator in the
// benchmark binary. Lets each benchmark report allocations per period.
#include <cstddef>

namespace bench {
std::size_t heap_allocations() noexcept;
}
