# Finds SINTEF's SISL (Debian libsisl-dev ships a static library and headers, no CMake
# config). Defines SISL::SISL and SISL_FOUND.
find_path(SISL_INCLUDE_DIR sisl.h)
find_library(SISL_LIBRARY NAMES sisl)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SISL REQUIRED_VARS SISL_LIBRARY SISL_INCLUDE_DIR)
if(SISL_FOUND AND NOT TARGET SISL::SISL)
  add_library(SISL::SISL UNKNOWN IMPORTED)
  set_target_properties(SISL::SISL PROPERTIES IMPORTED_LOCATION "${SISL_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${SISL_INCLUDE_DIR}")
endif()
mark_as_advanced(SISL_INCLUDE_DIR SISL_LIBRARY)
