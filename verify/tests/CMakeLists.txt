add_executable(verify_tests
  test_reference_vs_core.cpp
  test_reference_truth.cpp)
target_link_libraries(verify_tests PRIVATE nurbs::verification GTest::gtest_main)
target_compile_definitions(verify_tests PRIVATE NURBS_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
include(GoogleTest)
gtest_discover_tests(verify_tests DISCOVERY_TIMEOUT 120)
