# The core is header-only: templates over the scalar type, free of I/O.
add_library(nurbs_core INTERFACE)
add_library(nurbs::core ALIAS nurbs_core)
set_target_properties(nurbs_core PROPERTIES EXPORT_NAME core)
target_include_directories(nurbs_core INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(nurbs_core INTERFACE cxx_std_17)
# The flags results depend on travel with the target to every consumer (the suite's own build
# sets them globally too): no FMA contraction, so a period is bit-equal on every architecture
# and to the accuracy baselines; and, on GCC, no SLP vectorization of the evaluation (the
# timings of docs/timing.md).
target_compile_options(nurbs_core INTERFACE -ffp-contract=off $<$<CXX_COMPILER_ID:GNU>:-fno-tree-slp-vectorize>)

# The batched (SIMD) interpolator: Google Highway kernels compiled for every target and
# dispatched at run time, so one binary uses AVX-512, AVX2 or SSE4 (NEON on aarch64).

add_library(nurbs_batched STATIC src/batched.cpp src/batched_kernel.cc)
add_library(nurbs::batched ALIAS nurbs_batched)
set_target_properties(nurbs_batched PROPERTIES EXPORT_NAME batched)
target_include_directories(nurbs_batched PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(nurbs_batched PUBLIC nurbs::core PRIVATE hwy::hwy)
# No SVE: the kernel keeps vectors in arrays (the Estrin tree's coefficients, the x, y, z, w
# components), and SVE's sizeless vector types cannot be array elements. aarch64 runs NEON
# (2 lanes of double), which every Cortex-A53/A72/A76 controller board has and none of them
# has SVE. PUBLIC, so that every translation unit that lists Highway's targets (the tests,
# nurbs-bench) lists the same ones the kernel was compiled for.
target_compile_definitions(nurbs_batched PUBLIC
  "HWY_DISABLED_TARGETS=(HWY_SVE|HWY_SVE2|HWY_SVE_256|HWY_SVE2_128)")

# The per-thread heap-allocation counter (malloc's family; operator new under sanitizers) that
# core_tests, stress_tests, nurbs-stress, nurbs-verify, nurbs-bench and nurbs-cyclic link in: one
# count for all. An object library, so its replacements of the allocator reach the executable.
add_library(nurbs_allocation_counter OBJECT testing/allocation_counter.cpp)
add_library(nurbs::allocation_counter ALIAS nurbs_allocation_counter)
target_include_directories(nurbs_allocation_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/testing)
