add_subdirectory(reference)

# Every pass/fail tolerance (nurbs_verify/gates.hpp): nurbs-verify, nurbs-stress, the baseline tests.
add_library(nurbs_gates INTERFACE)
add_library(nurbs::gates ALIAS nurbs_gates)
target_include_directories(nurbs_gates INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include/gates)

# Measurement of core runs against the reference, and their JSON / CSV output.
string(TOUPPER "${CMAKE_BUILD_TYPE}" _build_type)
add_library(nurbs_verification STATIC
  src/measurement.cpp
  src/jerk_time_bound.cpp
  src/run_gates.cpp
  src/run_output.cpp
  src/run_plan.cpp
  src/output_files.cpp
  src/plan_output.cpp
  src/run_source.cpp
  src/sweep.cpp
  # A recorded stream's reading, its matching to the path and the program's figures (issue #47).
  stream/src/path_joints.cpp
  stream/src/stream_path.cpp
  stream/src/stream_match.cpp
  stream/src/recorded.cpp
  stream/src/program_figures.cpp
  stream/src/stream_output.cpp)
add_library(nurbs::verification ALIAS nurbs_verification)
target_include_directories(nurbs_verification PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include/verification
                                                     ${CMAKE_CURRENT_SOURCE_DIR}/stream/include
                                              PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(nurbs_verification
  PUBLIC nurbs::core nurbs::batched nurbs::io nurbs::reference nurbs::gates nurbs::plugin_host Threads::Threads
         nlohmann_json::nlohmann_json)
target_compile_definitions(nurbs_verification PRIVATE
  NURBS_GIT_COMMIT="${NURBS_GIT_COMMIT}" NURBS_VERSION="${PROJECT_VERSION}"
  NURBS_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  NURBS_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  NURBS_CXX_FLAGS="${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_build_type}}")

add_executable(nurbs-verify src/nurbs_verify_main.cpp src/verify_options.cpp)
target_link_libraries(nurbs-verify PRIVATE nurbs::verification nurbs::allocation_counter CLI11::CLI11)

# The seeded stress suite (nurbs-stress): random degenerate curves through every variant.
add_library(nurbs_stress STATIC stress/stress.cpp)
target_include_directories(nurbs_stress PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/stress)
target_link_libraries(nurbs_stress
  PUBLIC nurbs::core nurbs::batched nurbs::io nurbs::plugin_host nurbs::verification PRIVATE nurbs::gates)
add_executable(nurbs-stress stress/nurbs_stress_main.cpp stress/isolated_case.cpp)
target_link_libraries(nurbs-stress PRIVATE nurbs_stress nurbs::allocation_counter CLI11::CLI11 Threads::Threads)

# nurbs-merge: shard results of one sweep checked and merged into the unsharded run's result.
add_library(nurbs_merge STATIC merge/merge.cpp)
target_include_directories(nurbs_merge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/merge)
target_link_libraries(nurbs_merge PUBLIC nurbs::verification nurbs::io nlohmann_json::nlohmann_json)
add_executable(nurbs-merge merge/nurbs_merge_main.cpp)
target_link_libraries(nurbs-merge PRIVATE nurbs_merge nurbs::io CLI11::CLI11)
if(NURBS_BUILD_TESTS)
  add_executable(stress_tests stress/test_stress.cpp)
  target_link_libraries(stress_tests PRIVATE nurbs_stress nurbs::allocation_counter nurbs::reference GTest::gtest_main)
  include(GoogleTest)
  gtest_discover_tests(stress_tests DISCOVERY_TIMEOUT 60)
  # 10^4 random steps in both reference tiers (~50 s release): not under the sanitizers or qemu,
  # and alone, so that its load does not starve the tests that time a real-time loop.
  # The arc screen against the reference on 10^4 stress curves (~15 s release) runs beside them.
  add_executable(certified_random_tests stress/test_certified_random.cpp stress/test_arc_screen.cpp)
  target_link_libraries(certified_random_tests PRIVATE nurbs_stress nurbs::reference GTest::gtest_main)
  target_compile_definitions(certified_random_tests PRIVATE NURBS_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  gtest_discover_tests(certified_random_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS heavy RUN_SERIAL TRUE)
endif()
