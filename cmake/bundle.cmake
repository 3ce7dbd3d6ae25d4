# `cmake --build --preset <preset> --target bundle`: one archive a user copies to the machine
# that drives the axes, with nothing to install there:
#   nurbs-suite-<version>-<arch>-linux/bin/   nurbs-verify, nurbs-bench, nurbs-cyclic, nurbs-stress, nurbs-merge,
#                                             nurbs-convert
#                                      lib/   every shared library they need but glibc's
#                                             (Highway, Google Benchmark, libstdc++, libgcc_s; on
#                                             x86-64 also OpenCASCADE and TBB for the peers),
#                                             found through RUNPATH $ORIGIN/../lib
#                                      data/  the bundled curves, toolpaths and baselines
# The board needs only a glibc at least as new as the build's (Debian 12: 2.36). Static
# linking is not the route: Debian ships Highway and Google Benchmark as shared libraries
# only (no libhwy.a, no libbenchmark.a).
set(NURBS_BUNDLE_NAME "nurbs-suite-${PROJECT_VERSION}-${CMAKE_SYSTEM_PROCESSOR}-linux")
set(_nurbs_bundle_tools)
foreach(_tool nurbs-verify nurbs-bench nurbs-cyclic nurbs-stress nurbs-merge nurbs-convert)
  if(TARGET ${_tool})
    set_target_properties(${_tool} PROPERTIES INSTALL_RPATH "$ORIGIN/../lib")
    list(APPEND _nurbs_bundle_tools ${_tool})
  endif()
endforeach()

install(TARGETS ${_nurbs_bundle_tools} RUNTIME_DEPENDENCY_SET nurbs_bundle_libraries
  RUNTIME DESTINATION bin COMPONENT bundle)
set(_nurbs_bundle_search)
if(CMAKE_LIBRARY_ARCHITECTURE)
  set(_nurbs_bundle_search /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} /lib/${CMAKE_LIBRARY_ARCHITECTURE})
endif()
install(RUNTIME_DEPENDENCY_SET nurbs_bundle_libraries
  # glibc and the loader are the board's own: they must match its kernel.
  PRE_EXCLUDE_REGEXES "^ld-linux" "^libc\\.so" "^libm\\.so" "^libpthread\\.so" "^libdl\\.so" "^librt\\.so"
                      "^libresolv\\.so" "^linux-vdso"
  DIRECTORIES ${_nurbs_bundle_search}
  LIBRARY DESTINATION lib COMPONENT bundle)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/curves ${PROJECT_SOURCE_DIR}/data/toolpaths
                  ${PROJECT_SOURCE_DIR}/data/baselines
  DESTINATION data COMPONENT bundle)
install(FILES ${PROJECT_SOURCE_DIR}/data/README.md DESTINATION data COMPONENT bundle)
install(FILES ${PROJECT_SOURCE_DIR}/bench/README.md DESTINATION . RENAME README-bench.md COMPONENT bundle)

set(_nurbs_stage ${PROJECT_BINARY_DIR}/bundle)
add_custom_target(bundle
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${_nurbs_stage}
  COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${_nurbs_stage}/${NURBS_BUNDLE_NAME}
          --component bundle
  COMMAND ${CMAKE_COMMAND} -E chdir ${_nurbs_stage} ${CMAKE_COMMAND} -E tar czf
          ${PROJECT_BINARY_DIR}/${NURBS_BUNDLE_NAME}.tar.gz ${NURBS_BUNDLE_NAME}
  COMMAND ${CMAKE_COMMAND} -E echo "bundle: ${PROJECT_BINARY_DIR}/${NURBS_BUNDLE_NAME}.tar.gz"
  DEPENDS ${_nurbs_bundle_tools}
  VERBATIM)
