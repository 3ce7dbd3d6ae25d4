#include "allocation_counter.hpp"

#include <cerrno>
#include <cstdlib>
#include <new>

namespace {
thread_local std::size_t t_allocations = 0;
}

std::size_t nurbs_testing::thread_allocations() noexcept { return t_allocations; }

// AddressSanitizer interposes malloc itself (gcc says so by __SANITIZE_ADDRESS__, clang by
// __has_feature): then count the C++ allocations above it.
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define NURBS_UNDER_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define NURBS_UNDER_ASAN 1
#endif

#if defined(NURBS_UNDER_ASAN)
bool nurbs_testing::counts_c_allocations() noexcept { return false; }

void* operator new(std::size_t n) {
  ++t_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++t_allocations;
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#else
// glibc's allocator under its own names: the definitions below take the public ones for the
// whole process (the executable comes first in symbol lookup), and operator new calls malloc.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
}

bool nurbs_testing::counts_c_allocations() noexcept { return true; }

extern "C" {
void* malloc(std::size_t n) {
  ++t_allocations;
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  ++t_allocations;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  ++t_allocations;
  return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) {
  ++t_allocations;
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) { return memalign(alignment, n); }
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* p = memalign(alignment, n);
  if (!p && n != 0) return ENOMEM;
  *out = p;
  return 0;
}
}
#endif
