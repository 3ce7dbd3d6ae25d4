# One libFuzzer binary per reader (ci/fuzz runs each; seeds in data/).
foreach(_reader json gcode dxf)
  add_executable(fuzz-${_reader} fuzz_reader.cpp)
  target_link_libraries(fuzz-${_reader} PRIVATE nurbs::io)
  target_link_options(fuzz-${_reader} PRIVATE -fsanitize=fuzzer)
endforeach()
target_compile_definitions(fuzz-json PRIVATE NURBS_FUZZ_READER=0)
target_compile_definitions(fuzz-gcode PRIVATE NURBS_FUZZ_READER=1)
target_compile_definitions(fuzz-dxf PRIVATE NURBS_FUZZ_READER=2)
