# The core is header-only: templates over the scalar type, free of I/O.
add_library(nurbs_core INTERFACE)
add_library(nurbs::core ALIAS nurbs_core)
target_include_directories(nurbs_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(nurbs_core INTERFACE cxx_std_17)

# The batched (SIMD) interpolator: Google Highway kernels compiled for every target and
# dispatched at run time, so one binary uses AVX-512, AVX2 or SSE4 (NEON on aarch64).

add_library(nurbs_batched STATIC src/batched.cpp src/batched_kernel.cc)
add_library(nurbs::batched ALIAS nurbs_batched)
target_include_directories(nurbs_batched PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(nurbs_batched PUBLIC nurbs::core PRIVATE hwy::hwy)
