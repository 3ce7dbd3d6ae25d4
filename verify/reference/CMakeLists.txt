# The independent reference: the certified tier in intervals of doubles (Boost.Interval) and of
# MPFR's 134-bit numbers, the 50-digit Boost.Multiprecision cross-check by de Boor, Boost.Math
# quadrature, CGAL distances. It links no project library, so it shares no code with core.
add_library(nurbs_reference STATIC
  src/reference_curve.cpp
  src/closed_helix.cpp
  src/arc_length.cpp
  src/chord_error.cpp
  src/foot_point.cpp
  src/certified_curve.cpp
  src/certified_chord.cpp
  src/certified_arc_length.cpp
  src/certified_arc_bracket.cpp
  src/certified_step.cpp
  src/certified_model.cpp
  src/certified_foot.cpp
  src/certified_trig.cpp
  src/certified_helix.cpp
  src/path_distance.cpp)
# Interval arithmetic switches the rounding mode per operation: the compiler must not fold or
# move floating-point operations across those switches (interval.hpp). Each of these files holds
# the double and the MPFR instantiations of its templates: GCC's inliner, past its unit-growth
# limit, then left Boost's interval operators out of line in the double ones (13 % slower a step).
set(certified_sources src/certified_curve.cpp src/certified_chord.cpp src/certified_arc_length.cpp
  src/certified_arc_bracket.cpp src/certified_step.cpp src/certified_model.cpp src/certified_foot.cpp
  src/certified_trig.cpp src/certified_helix.cpp src/path_distance.cpp)
set_source_files_properties(${certified_sources} PROPERTIES COMPILE_OPTIONS
  "-frounding-math;$<$<CXX_COMPILER_ID:GNU>:--param=inline-unit-growth=400;--param=large-unit-insns=100000>")
add_library(nurbs::reference ALIAS nurbs_reference)
target_include_directories(nurbs_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nurbs_reference PUBLIC Boost::boost PRIVATE CGAL::CGAL ${MPFR_LIBRARY} ${GMP_LIBRARY})
