# nurbs-report is a Python program for Debian's interpreter (python3-matplotlib,
# python3-numpy, python3-scipy); the build puts it beside the other tools.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
configure_file(nurbs-report ${PROJECT_BINARY_DIR}/bin/nurbs-report COPYONLY)
if(NURBS_BUILD_TESTS)
  add_test(NAME report_tests
    COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/tests -v)
  set_tests_properties(report_tests PROPERTIES LABELS report
    ENVIRONMENT "NURBS_REPORT=${CMAKE_CURRENT_SOURCE_DIR}/nurbs-report")
endif()
