add_executable(core_tests
  test_curve_validation.cpp
  test_evaluation.cpp
  test_interpolators.cpp
  test_batched.cpp
  test_feed_scan.cpp
  test_lookahead.cpp
  test_allocation_counter.cpp
  test_arc_bound.cpp)
target_link_libraries(core_tests PRIVATE
  nurbs::core nurbs::allocation_counter nurbs::batched hwy::hwy Boost::boost GTest::gtest_main Threads::Threads)
include(GoogleTest)
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60)
