# The core is header-only: templates over the scalar type, free of I/O.
add_library(nurbs_core INTERFACE)
add_library(nurbs::core ALIAS nurbs_core)
target_include_directories(nurbs_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(nurbs_core INTERFACE cxx_std_17)
