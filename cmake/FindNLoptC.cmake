# modalkin::NLoptC: NLopt's C library (Debian: libnlopt-dev). Sets MODALKIN_NLOPT_FOUND; never fails by
# itself, so that the package config can treat NLopt as the optional component `nlopt`.
if(NOT TARGET modalkin::NLoptC)
  find_path(MODALKIN_NLOPT_INCLUDE_DIR nlopt.h)
  find_library(MODALKIN_NLOPT_LIBRARY NAMES nlopt)
  if(MODALKIN_NLOPT_INCLUDE_DIR AND MODALKIN_NLOPT_LIBRARY)
    add_library(modalkin::NLoptC UNKNOWN IMPORTED)
    set_target_properties(modalkin::NLoptC PROPERTIES
      IMPORTED_LOCATION "${MODALKIN_NLOPT_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${MODALKIN_NLOPT_INCLUDE_DIR}")
  endif()
endif()
if(TARGET modalkin::NLoptC)
  set(MODALKIN_NLOPT_FOUND TRUE)
else()
  set(MODALKIN_NLOPT_FOUND FALSE)
endif()
