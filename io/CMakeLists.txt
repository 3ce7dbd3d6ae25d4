# Curve files in and out (JSON). Kept out of core/, which is free of I/O.
add_library(nurbs_io STATIC src/curve_file.cpp)
add_library(nurbs::io ALIAS nurbs_io)
target_include_directories(nurbs_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nurbs_io PUBLIC nurbs::core PRIVATE nlohmann_json::nlohmann_json)
