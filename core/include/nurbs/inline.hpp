#pragma once
// NURBS_ALWAYS_INLINE: for the few functions on the per-period path that GCC's size
// heuristics leave out of line although they run once per period from one call site
// (the call would cost a spill of every live register and a reload of the result).
// NURBS_COLD: a rare path kept out of line and out of the hot code's way (a bounded step).

#if defined(__GNUC__) || defined(__clang__)
#define NURBS_ALWAYS_INLINE inline __attribute__((always_inline))
#define NURBS_COLD __attribute__((noinline, cold))
#else
#define NURBS_ALWAYS_INLINE inline
#define NURBS_COLD
#endif
