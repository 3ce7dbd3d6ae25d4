cmake_minimum_required(VERSION 3.22)
project(nurbs_interp VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every tool lands in <build>/bin (build/release/bin/nurbs-verify, ...).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)  # CMAKE_INSTALL_INCLUDEDIR and the rest: the targets' install interfaces

# Tests and tools default on only when this is the top-level project: a project that embeds
# the core (add_subdirectory, FetchContent) gets nurbs::core without their dependencies.
option(NURBS_BUILD_TESTS "Build the GoogleTest suites" ${PROJECT_IS_TOP_LEVEL})
option(NURBS_BUILD_TOOLS "Build nurbs-verify, nurbs-stress, nurbs-bench, nurbs-report (CGAL, Boost, CLI11, ...)"
       ${PROJECT_IS_TOP_LEVEL})
option(NURBS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NURBS_FUZZ "Build only the readers' libFuzzer harnesses (clang; preset 'fuzz', run by ci/fuzz)" OFF)

if(NURBS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "NURBS_FUZZ needs clang++ (libFuzzer): cmake --preset fuzz")
  endif()
  # Everything the harnesses link is instrumented; the harnesses add -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(NURBS_SANITIZE)
  # -O1, as the AddressSanitizer documentation advises for usable speed: the 50-digit
  # reference runs 3-5x slower at -O0, which made this job most of CI's time. Assertions stay
  # (Debug defines no NDEBUG). -g1: line tables are all a sanitizer's report names, and they
  # compile in two thirds of -g's time (the sanitized build was CI's longest phase).
  add_compile_options(-O1 -g1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)
# No fused multiply-add contraction anywhere: results must not depend on whether a target
# (AVX2, AVX-512, aarch64) has FMA, so the SIMD lanes equal the scalar code and the
# accuracy baselines hold on every architecture.
add_compile_options(-ffp-contract=off)
# GCC's straight-line vectorizer packs pairs of the evaluation's independent components
# (x, y) (z, w) into SSE registers and unpacks them for the scalar geometry that follows;
# on the period's dependency chain the shuffles cost more than the packed arithmetic
# saves (paper curve 27 -> 25 ns per period, nurbs-bench). Code that embeds core/ in its
# own build gets the same timings with the same flag.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-fno-tree-slp-vectorize)
  # GCC's notes that the aarch64 ABI of std::pair arguments changed in GCC 10.1 (CGAL's
  # headers) concern mixing objects built by GCC 9 and 10; everything here is built by one.
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "aarch64|arm64")
    add_compile_options(-Wno-psabi)
  endif()
endif()

# Every dependency here is REQUIRED: a missing one fails the configure step, naming the package
# (ci/install-deps installs them all). The one optional kind are nurbs-bench's peers (SISL,
# OpenCASCADE, Eigen; bench/CMakeLists.txt): a missing peer is announced and skipped.
# nurbs::core itself needs none of them.
find_package(Threads REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)   # curve files, --json (nurbs::io)
find_package(hwy REQUIRED)                   # Google Highway: the batched variant's SIMD
if(NURBS_BUILD_TOOLS OR NURBS_BUILD_TESTS)
  find_package(Boost 1.74 REQUIRED)            # Multiprecision and Math: header-only
  find_package(CGAL REQUIRED)                  # squared_distance in the reference
  find_library(MPFR_LIBRARY mpfr REQUIRED)     # the certified reference's wide intervals (MPFR)
  find_library(GMP_LIBRARY gmp REQUIRED)       # MPFR's integers
  find_package(CLI11 REQUIRED)                 # command lines
  find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 naming each plug-in measured
endif()
if(NURBS_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()

# The commit is part of every JSON context (a tarball without .git says "unknown").
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  OUTPUT_VARIABLE NURBS_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT NURBS_GIT_COMMIT)
  set(NURBS_GIT_COMMIT "unknown")
endif()
# Re-run the configure step (and so refresh the commit) when HEAD moves.
foreach(_git_file .git/HEAD .git/refs/heads/main .git/packed-refs)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${_git_file})
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${_git_file})
  endif()
endforeach()

if(NURBS_BUILD_TESTS)
  enable_testing()  # before any add_test, in every subdirectory
endif()

add_subdirectory(core)
add_subdirectory(plugin)
add_subdirectory(io)
if(NURBS_FUZZ)
  add_subdirectory(io/fuzz)
  return()  # the fuzz build is the readers alone
endif()
if(NURBS_BUILD_TOOLS OR NURBS_BUILD_TESTS)
  add_subdirectory(plugin/host)
  add_subdirectory(verify)
  add_subdirectory(reports)
  if(NOT NURBS_SANITIZE)  # timings under sanitizers mean nothing
    add_subdirectory(bench)
  endif()
  include(bundle)  # the self-contained archive for a target machine (cmake/bundle.cmake)
endif()
include(install)  # cmake --install: headers, libraries, tools, find_package(nurbs_interp) (cmake/install.cmake)

if(NURBS_BUILD_TESTS)
  # The example plug-ins, built in-tree for the tests (out of tree against the package: ci/test).
  add_subdirectory(examples/plugin-c)
  add_subdirectory(examples/plugin-misbehaving)
  add_subdirectory(core/tests)
  add_subdirectory(io/tests)
  add_subdirectory(verify/tests)
  # The Slurm sweep script's refusals, against stand-ins for a cluster that is down.
  add_test(NAME sweep_script_hostile COMMAND bash ${PROJECT_SOURCE_DIR}/batch/slurm/tests/hostile-sweeps)
  set_tests_properties(sweep_script_hostile PROPERTIES LABELS cli)
endif()
