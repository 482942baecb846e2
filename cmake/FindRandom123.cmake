# Random123 (D. E. Shaw Research's counter-based random numbers, Debian package librandom123-dev) is header-only and
# ships no CMake package: this module finds its headers and defines the imported target relmc::random123.
find_path(Random123_INCLUDE_DIR NAMES Random123/philox.h)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(Random123 REQUIRED_VARS Random123_INCLUDE_DIR)
if(Random123_FOUND AND NOT TARGET relmc::random123)
  add_library(relmc::random123 INTERFACE IMPORTED)
  set_target_properties(relmc::random123 PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${Random123_INCLUDE_DIR}")
endif()
mark_as_advanced(Random123_INCLUDE_DIR)
