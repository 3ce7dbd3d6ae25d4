# The independent reference (50-digit Boost.Multiprecision, CGAL distances) and the
# measurement of interpolator runs against it.
add_library(nurbs_reference STATIC
  src/reference_curve.cpp
  src/arc_length.cpp
  src/chord_error.cpp)
add_library(nurbs::reference ALIAS nurbs_reference)
target_include_directories(nurbs_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The reference reads curve files' numbers (nurbs::io) but never core's evaluation.
target_link_libraries(nurbs_reference PUBLIC nurbs::io Boost::boost PRIVATE CGAL::CGAL)
