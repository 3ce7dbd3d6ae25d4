# nurbs-bench: Google Benchmark timings per period, and the peer libraries beside ours.
find_package(benchmark REQUIRED)

add_executable(nurbs-bench
  src/nurbs_bench.cpp
  src/benchmark_out.cpp
  src/peer_registry.cpp)
target_link_libraries(nurbs-bench
  PRIVATE nurbs::allocation_counter nurbs::core nurbs::batched nurbs::io nurbs::plugin_host hwy::hwy
          benchmark::benchmark Threads::Threads)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _build_type)
target_compile_definitions(nurbs-bench PRIVATE
  NURBS_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  NURBS_GIT_COMMIT="${NURBS_GIT_COMMIT}" NURBS_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  NURBS_CXX_FLAGS="${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_build_type}}")

# Peers: each optional; a missing one is announced and only that peer is skipped.
find_package(SISL QUIET)
if(SISL_FOUND)
  target_sources(nurbs-bench PRIVATE src/peer_sisl.cpp)
  target_link_libraries(nurbs-bench PRIVATE SISL::SISL m)
  target_compile_definitions(nurbs-bench PRIVATE NURBS_HAVE_SISL)
else()
  message(STATUS "nurbs-bench: SISL not found (Debian libsisl-dev): the SISL peer is skipped")
endif()

find_package(OpenCASCADE QUIET COMPONENTS FoundationClasses ModelingData)
if(OpenCASCADE_FOUND)
  target_sources(nurbs-bench PRIVATE src/peer_occt.cpp)
  target_include_directories(nurbs-bench SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
  target_link_libraries(nurbs-bench PRIVATE TKernel TKMath TKG3d TKGeomBase)
  target_compile_definitions(nurbs-bench PRIVATE NURBS_HAVE_OCCT)
else()
  message(STATUS "nurbs-bench: OpenCASCADE not found (Debian libocct-modeling-data-dev): its peers are skipped")
endif()

find_package(Eigen3 3.3 QUIET NO_MODULE)
if(Eigen3_FOUND)
  target_sources(nurbs-bench PRIVATE src/peer_eigen.cpp)
  target_link_libraries(nurbs-bench PRIVATE Eigen3::Eigen)
  target_compile_definitions(nurbs-bench PRIVATE NURBS_HAVE_EIGEN)
else()
  message(STATUS "nurbs-bench: Eigen3 not found (Debian libeigen3-dev): the Eigen peer is skipped")
endif()

# nurbs-cyclic: the interpolators inside a periodic real-time thread (SCHED_FIFO, clock_nanosleep),
# beside cyclictest's latency and under stress-ng load.
add_executable(nurbs-cyclic
  src/cyclic/nurbs_cyclic_main.cpp
  src/cyclic/cyclic_loop.cpp
  src/cyclic/realtime.cpp
  src/cyclic/background_load.cpp
  src/cyclic/cyclictest_baseline.cpp)
target_include_directories(nurbs-cyclic PRIVATE src src/cyclic)
target_link_libraries(nurbs-cyclic
  PRIVATE nurbs::allocation_counter nurbs::core nurbs::batched nurbs::io CLI11::CLI11 nlohmann_json::nlohmann_json
          Threads::Threads)
target_compile_definitions(nurbs-cyclic PRIVATE NURBS_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  NURBS_GIT_COMMIT="${NURBS_GIT_COMMIT}")

# The kernels the instruction-count gate runs under callgrind. On x86-64 they are built
# for AVX2 + FMA (x86-64-v3): what a controller PC runs, and valgrind 3.19 cannot run
# AVX-512 code.
# The reference's cost a step, certified tier beside the 50-digit one (docs/timing.md).
add_executable(nurbs-bench-reference src/reference_tiers.cpp src/benchmark_out.cpp)
target_link_libraries(nurbs-bench-reference PRIVATE nurbs::verification nurbs::io benchmark::benchmark)
target_compile_definitions(nurbs-bench-reference PRIVATE NURBS_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(nurbs-period-kernels src/period_kernels.cpp)
target_link_libraries(nurbs-period-kernels PRIVATE nurbs::core nurbs::io)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_compile_options(nurbs-period-kernels PRIVATE -march=x86-64-v3)
endif()

if(NURBS_BUILD_TESTS)
  add_executable(bench_tests tests/test_bench_output.cpp)
  target_link_libraries(bench_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(bench_tests PRIVATE NURBS_BENCH_BIN="$<TARGET_FILE:nurbs-bench>"
    NURBS_C_PLUGIN="$<TARGET_FILE:c_taylor2>" NURBS_BAD_PLUGIN="$<TARGET_FILE:misbehaving>"
    NURBS_DATA_DIR="${PROJECT_SOURCE_DIR}/data" $<$<BOOL:${SISL_FOUND}>:NURBS_HAVE_SISL>)
  add_dependencies(bench_tests nurbs-bench c_taylor2 misbehaving)
  add_executable(cyclic_tests tests/test_cyclic.cpp)
  target_link_libraries(cyclic_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(cyclic_tests PRIVATE NURBS_CYCLIC_BIN="$<TARGET_FILE:nurbs-cyclic>"
                                                 NURBS_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  add_dependencies(cyclic_tests nurbs-cyclic)
  include(GoogleTest)
  gtest_discover_tests(bench_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS bench)
  gtest_discover_tests(cyclic_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cyclic)
endif()

# nurbs-bench-stream: samples per second of nurbs-verify --recorded per kind of move (docs/timing.md).
add_executable(nurbs-bench-stream src/stream_rate.cpp)
target_link_libraries(nurbs-bench-stream PRIVATE nurbs::verification nurbs::io CLI11::CLI11)
