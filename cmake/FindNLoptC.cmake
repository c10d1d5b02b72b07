# modalkin::NLoptC: NLopt's C library (Debian: libnlopt-dev, pulled in by libnlopt-cxx-dev).
if(NOT TARGET modalkin::NLoptC)
  find_path(MODALKIN_NLOPT_INCLUDE_DIR nlopt.h REQUIRED)
  find_library(MODALKIN_NLOPT_LIBRARY NAMES nlopt REQUIRED)
  add_library(modalkin::NLoptC UNKNOWN IMPORTED)
  set_target_properties(modalkin::NLoptC PROPERTIES
    IMPORTED_LOCATION "${MODALKIN_NLOPT_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${MODALKIN_NLOPT_INCLUDE_DIR}")
endif()
