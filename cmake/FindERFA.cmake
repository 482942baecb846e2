# ERFA (Essential Routines for Fundamental Astronomy, the BSD-licensed derivative of IAU SOFA; Debian package
# liberfa-dev) ships no CMake package: this module finds its header and library and defines the imported target
# relmc::erfa. relmc uses it for the Earth rotation angle, time scales and the Sun and Moon ephemerides
# (kernels/include/relmc/kernels/forces/epoch.hpp, ephemerides.hpp).
find_path(ERFA_INCLUDE_DIR NAMES erfa.h)
find_library(ERFA_LIBRARY NAMES erfa)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(ERFA REQUIRED_VARS ERFA_INCLUDE_DIR ERFA_LIBRARY)
if(ERFA_FOUND AND NOT TARGET relmc::erfa)
  add_library(relmc::erfa UNKNOWN IMPORTED)
  set_target_properties(relmc::erfa PROPERTIES IMPORTED_LOCATION "${ERFA_LIBRARY}"
                                               INTERFACE_INCLUDE_DIRECTORIES "${ERFA_INCLUDE_DIR}")
endif()
mark_as_advanced(ERFA_INCLUDE_DIR ERFA_LIBRARY)
