# `cmake --install BUILD --prefix PREFIX`: the headers, the libraries and a package
# configuration, so that another project's
#   find_package(nurbs_interp CONFIG REQUIRED)   (CMAKE_PREFIX_PATH=PREFIX)
# gives nurbs::core (header-only, with the flags its results depend on), nurbs::plugin_abi
# (nurbs_interp/plugin.h), nurbs::io (curve files, toolpaths, streams) and nurbs::batched.
# Component "development"; the tools and their libraries are the "bundle" component
# (cmake/bundle.cmake), installed too by a plain `cmake --install`.
include(CMakePackageConfigHelpers)
set(_nurbs_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/nurbs_interp)
install(TARGETS nurbs_core nurbs_plugin_abi nurbs_io nurbs_batched EXPORT nurbs_interpTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/core/include/ ${PROJECT_SOURCE_DIR}/plugin/include/
                  ${PROJECT_SOURCE_DIR}/io/include/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT development)
install(EXPORT nurbs_interpTargets NAMESPACE nurbs:: DESTINATION ${_nurbs_cmake_dir} COMPONENT development)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/nurbs_interpConfig.cmake.in
  ${PROJECT_BINARY_DIR}/nurbs_interpConfig.cmake INSTALL_DESTINATION ${_nurbs_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/nurbs_interpConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/nurbs_interpConfig.cmake ${PROJECT_BINARY_DIR}/nurbs_interpConfigVersion.cmake
  DESTINATION ${_nurbs_cmake_dir} COMPONENT development)
