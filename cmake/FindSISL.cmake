# Finds SINTEF's SISL (Debian libsisl-dev ships a static library and headers, no CMake
# config). Defines SISL::SISL and SISL_FOUND.
find_path(SISL_INCLUDE_DIR sisl.h)
if(CMAKE_CROSSCOMPILING AND CMAKE_LIBRARY_ARCHITECTURE)
  # Debian's libsisl-dev puts the host's libsisl.a in /usr/lib (no multiarch directory):
  # a cross build takes only a library built for its target.
  find_library(SISL_LIBRARY NAMES sisl PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} NO_DEFAULT_PATH)
else()
  find_library(SISL_LIBRARY NAMES sisl)
endif()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SISL REQUIRED_VARS SISL_LIBRARY SISL_INCLUDE_DIR)
if(SISL_FOUND AND NOT TARGET SISL::SISL)
  add_library(SISL::SISL UNKNOWN IMPORTED)
  set_target_properties(SISL::SISL PROPERTIES IMPORTED_LOCATION "${SISL_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${SISL_INCLUDE_DIR}")
endif()
mark_as_advanced(SISL_INCLUDE_DIR SISL_LIBRARY)
