# The plug-in ABI (include/nurbs_interp/plugin.h): one C99 header, all a plug-in builds against.
add_library(nurbs_plugin_abi INTERFACE)
add_library(nurbs::plugin_abi ALIAS nurbs_plugin_abi)
set_target_properties(nurbs_plugin_abi PROPERTIES EXPORT_NAME plugin_abi)
target_include_directories(nurbs_plugin_abi INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
