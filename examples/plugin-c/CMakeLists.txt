# A plug-in in plain C, built against the installed nurbs_interp package:
#   cmake -S examples/plugin-c -B build-plugin -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-plugin
#   nurbs-verify --curve data/curves/paper-table1.json --variant taylor2,plugin:build-plugin/libc_taylor2.so ...
cmake_minimum_required(VERSION 3.22)
project(nurbs_plugin_c LANGUAGES C)
if(NOT TARGET nurbs::plugin_abi)  # standalone: the package; inside the suite's tree: its target
  find_package(nurbs_interp CONFIG REQUIRED)
endif()
add_library(c_taylor2 MODULE taylor2_plugin.c scurve.c)
set_target_properties(c_taylor2 PROPERTIES PREFIX "lib" C_STANDARD 99 C_STANDARD_REQUIRED ON C_VISIBILITY_PRESET hidden)
target_link_libraries(c_taylor2 PRIVATE nurbs::plugin_abi m)
