# relmc's dependencies, each as an imported target (Debian 12 packages: scripts/install-deps.sh). relmcConfig.cmake
# finds the same ones for users of the installed package (cmake/relmcConfig.cmake.in).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)               # Eigen3::Eigen
find_package(OpenMP REQUIRED)                             # OpenMP::OpenMP_CXX
find_package(SUNDIALS 6 REQUIRED)                         # SUNDIALS::cvode_shared, ...
find_package(HDF5 REQUIRED COMPONENTS C HL)               # hdf5::hdf5, hdf5::hdf5_hl (CMake's FindHDF5)
find_package(ZLIB REQUIRED)                               # ZLIB::ZLIB (chunk_filter.cpp; HDF5 links it too)
find_package(fmt REQUIRED)                                # fmt::fmt
find_package(tomlplusplus 3 REQUIRED)                     # tomlplusplus::tomlplusplus
find_package(CLI11 REQUIRED)                              # CLI11::CLI11
find_package(Random123 REQUIRED)                          # relmc::random123 (cmake/FindRandom123.cmake)
find_package(ERFA REQUIRED)                               # relmc::erfa (cmake/FindERFA.cmake)
foreach(target Eigen3::Eigen OpenMP::OpenMP_CXX SUNDIALS::cvode_shared hdf5::hdf5 hdf5::hdf5_hl fmt::fmt
               tomlplusplus::tomlplusplus CLI11::CLI11)
  if(NOT TARGET ${target})
    message(FATAL_ERROR "relmc: the dependency target ${target} is missing")
  endif()
endforeach()
