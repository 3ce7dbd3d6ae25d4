# nurbs-report is a Python program for Debian's interpreter (python3-matplotlib,
# python3-numpy, python3-scipy): the launcher and its package nurbs_report/ land beside the
# other tools (configure_file re-copies a module when it changes).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
configure_file(nurbs-report ${PROJECT_BINARY_DIR}/bin/nurbs-report COPYONLY)
file(GLOB _report_modules CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/nurbs_report/*.py)
foreach(_module ${_report_modules})
  get_filename_component(_name ${_module} NAME)
  configure_file(${_module} ${PROJECT_BINARY_DIR}/bin/nurbs_report/${_name} COPYONLY)
endforeach()
# cmake --install: the launcher and its package side by side in bin/, as in the build tree
# (component "report"; not in the target bundle, whose board need not have matplotlib).
install(PROGRAMS nurbs-report DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT report)
install(FILES ${_report_modules} DESTINATION ${CMAKE_INSTALL_BINDIR}/nurbs_report COMPONENT report)
if(NURBS_BUILD_TESTS)
  add_test(NAME report_tests
    COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/tests -v)
  set_tests_properties(report_tests PROPERTIES LABELS report
    ENVIRONMENT "NURBS_REPORT=${PROJECT_BINARY_DIR}/bin/nurbs-report")
endif()
