# A plug-in that misbehaves on purpose, one way per name: the suite's tests load it to show each
# misbehaviour caught (verify/tests/test_cli.cpp, Cli.APluginThatMisbehaves*).
cmake_minimum_required(VERSION 3.22)
project(nurbs_plugin_misbehaving LANGUAGES C)
if(NOT TARGET nurbs::plugin_abi)
  find_package(nurbs_interp CONFIG REQUIRED)
endif()
add_library(misbehaving MODULE misbehaving_plugin.c)
set_target_properties(misbehaving PROPERTIES PREFIX "lib" C_STANDARD 99 C_VISIBILITY_PRESET hidden)
target_link_libraries(misbehaving PRIVATE nurbs::plugin_abi m)
# The same, printing from a constructor, its entry and a thread of its own, outside every call.
find_package(Threads REQUIRED)
add_library(loud MODULE misbehaving_plugin.c)
target_compile_definitions(loud PRIVATE LOUD_OUTSIDE_CALLS)
set_target_properties(loud PROPERTIES PREFIX "lib" C_STANDARD 99 C_VISIBILITY_PRESET hidden)
target_link_libraries(loud PRIVATE nurbs::plugin_abi m Threads::Threads)
# A shared library without the entry symbol.
add_library(no_entry MODULE no_entry.c)
set_target_properties(no_entry PROPERTIES PREFIX "lib")
# The C example's taylor2 with a malloc in every step: its geometry sound, its allocations counted.
add_library(allocating_taylor2 MODULE allocating_taylor2.c ${CMAKE_CURRENT_SOURCE_DIR}/../plugin-c/taylor2_plugin.c
  ${CMAKE_CURRENT_SOURCE_DIR}/../plugin-c/scurve.c)
set_target_properties(allocating_taylor2 PROPERTIES PREFIX "lib" C_STANDARD 99 C_VISIBILITY_PRESET hidden)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/../plugin-c/taylor2_plugin.c
  PROPERTIES COMPILE_DEFINITIONS "nurbs_plugin_entry=c_taylor2_entry")  # this directory's targets only
target_link_libraries(allocating_taylor2 PRIVATE nurbs::plugin_abi m)
# Libraries that end the process while they are loaded: exit(0) or abort() in a constructor.
add_library(exits_on_load MODULE ends_on_load.c)
target_compile_definitions(exits_on_load PRIVATE ENDS_WITH_EXIT)
add_library(aborts_on_load MODULE ends_on_load.c)
foreach(t exits_on_load aborts_on_load)
  set_target_properties(${t} PROPERTIES PREFIX "lib" C_STANDARD 99 C_VISIBILITY_PRESET hidden)
  target_link_libraries(${t} PRIVATE nurbs::plugin_abi)
endforeach()
