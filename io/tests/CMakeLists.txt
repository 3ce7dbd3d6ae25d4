add_executable(io_tests test_curve_file.cpp test_toolpath.cpp test_output_file.cpp test_position_stream.cpp
  test_exact_moves.cpp test_canonical_moves.cpp)
target_link_libraries(io_tests PRIVATE nurbs::io GTest::gtest_main)
target_compile_definitions(io_tests PRIVATE NURBS_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
include(GoogleTest)
gtest_discover_tests(io_tests DISCOVERY_TIMEOUT 60)
