# Curve files in and out (JSON), and toolpaths in (G-code NURBS blocks, DXF splines).
# Kept out of core/, which is free of I/O.
add_library(nurbs_io STATIC
  src/curve_file.cpp src/toolpath.cpp src/gcode_reader.cpp src/dxf_reader.cpp src/read_file.cpp src/bounded_json.cpp
  src/cpu_info.cpp src/output_file.cpp src/tool_stdout.cpp src/child_process.cpp src/position_stream.cpp
  src/exact_moves.cpp src/canonical_moves.cpp)
add_library(nurbs::io ALIAS nurbs_io)
set_target_properties(nurbs_io PROPERTIES EXPORT_NAME io)
target_include_directories(nurbs_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(nurbs_io PUBLIC nurbs::core PRIVATE nlohmann_json::nlohmann_json)

if(NURBS_BUILD_TOOLS OR NURBS_BUILD_TESTS)
  add_executable(nurbs-convert src/nurbs_convert_main.cpp)
  target_link_libraries(nurbs-convert PRIVATE nurbs::io CLI11::CLI11)
endif()
