add_executable(io_tests test_curve_file.cpp)
target_link_libraries(io_tests PRIVATE nurbs::io GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(io_tests DISCOVERY_TIMEOUT 60)
