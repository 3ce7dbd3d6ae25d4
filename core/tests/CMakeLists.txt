add_executable(core_tests
  allocation_counter.cpp
  test_curve_validation.cpp
  test_evaluation.cpp
  test_interpolators.cpp
  test_batched.cpp
  test_feed_scan.cpp
  test_lookahead.cpp)
target_link_libraries(core_tests PRIVATE nurbs::core nurbs::batched hwy::hwy Boost::boost GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60)
