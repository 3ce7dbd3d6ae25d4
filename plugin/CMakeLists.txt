# The plug-in ABI (include/nurbs_interp/plugin.h): one C99 header, all a plug-in builds against.
add_library(nurbs_plugin_abi INTERFACE)
add_library(nurbs::plugin_abi ALIAS nurbs_plugin_abi)
target_include_directories(nurbs_plugin_abi INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
