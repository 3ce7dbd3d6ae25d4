include(GoogleTest)

add_executable(verify_tests
  test_reference_vs_core.cpp
  test_reference_truth.cpp
  test_certified.cpp
  test_certified_zeros.cpp
  test_certified_helix.cpp
  test_jerk_time_bound.cpp
  test_run_gates.cpp
  test_foot_point.cpp
  test_recorded.cpp
  test_stream_match.cpp)
target_link_libraries(verify_tests PRIVATE nurbs::verification GTest::gtest_main)
target_compile_definitions(verify_tests PRIVATE NURBS_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(verify_tests DISCOVERY_TIMEOUT 120)

# Accuracy regression against data/baselines, the slowest suite: labelled so that
# `ctest -L baseline` runs it alone and `ctest -LE baseline` skips it (the sanitizer job).
add_executable(baseline_tests test_baselines.cpp)
target_link_libraries(baseline_tests PRIVATE nurbs::verification GTest::gtest_main)
target_compile_definitions(baseline_tests PRIVATE NURBS_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(baseline_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS baseline)

add_executable(cli_tests test_cli.cpp test_sweep.cpp)
target_link_libraries(cli_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE NURBS_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  NURBS_VERIFY_BIN="$<TARGET_FILE:nurbs-verify>" NURBS_STRESS_BIN="$<TARGET_FILE:nurbs-stress>"
  NURBS_C_PLUGIN="$<TARGET_FILE:c_taylor2>" NURBS_BAD_PLUGIN="$<TARGET_FILE:misbehaving>"
  NURBS_NO_ENTRY_PLUGIN="$<TARGET_FILE:no_entry>" NURBS_MERGE_BIN="$<TARGET_FILE:nurbs-merge>"
  NURBS_ALLOCATING_PLUGIN="$<TARGET_FILE:allocating_taylor2>" NURBS_EXITS_ON_LOAD="$<TARGET_FILE:exits_on_load>"
  NURBS_ABORTS_ON_LOAD="$<TARGET_FILE:aborts_on_load>" NURBS_LOUD_PLUGIN="$<TARGET_FILE:loud>"
  NURBS_COUNTS_C_ALLOCATIONS=$<IF:$<BOOL:${NURBS_SANITIZE}>,0,1>)  # a sanitizer owns malloc
add_dependencies(cli_tests nurbs-verify nurbs-stress nurbs-merge c_taylor2 misbehaving no_entry allocating_taylor2
  exits_on_load aborts_on_load loud)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "cli")
