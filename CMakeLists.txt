cmake_minimum_required(VERSION 3.25)
project(relmc VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)

option(RELMC_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(RELMC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RELMC_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(RELMC_BUILD_BENCH "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(RELMC_INSTALL "Install rules for relmc, its libraries, headers and CMake package" ${PROJECT_IS_TOP_LEVEL})
include(relmc_arch) # RELMC_ARCH -> RELMC_ARCH_OPTIONS, RELMC_CPU_FEATURES
message(STATUS "relmc: ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}, ${CMAKE_BUILD_TYPE}, "
               "RELMC_ARCH=${RELMC_ARCH} (${RELMC_ARCH_OPTIONS}), RELMC_WERROR=${RELMC_WERROR}")

# Warnings for relmc's own code (this directory and below); third-party headers come in as system includes.
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow)
if(RELMC_WERROR)
  add_compile_options(-Werror)
endif()
if(RELMC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

message(STATUS "relmc: finding dependencies (Eigen, OpenMP, SUNDIALS, HDF5, fmt, toml++, CLI11, Random123, ERFA)")
include(relmc_dependencies) # every dependency as an imported target
message(STATUS "relmc: dependencies found: Eigen ${Eigen3_VERSION}, SUNDIALS ${SUNDIALS_VERSION}, "
               "HDF5 ${HDF5_VERSION}, fmt ${fmt_VERSION}, toml++ ${tomlplusplus_VERSION}, CLI11 ${CLI11_VERSION}, "
               "OpenMP ${OpenMP_CXX_VERSION}")

# Engine version and commit, stamped into every result file. The commit is read at every build, not at configure
# time (cmake/relmc_commit.cmake), into a generated header that only version.cpp includes.
find_package(Git QUIET)
set(RELMC_GENERATED_DIR ${PROJECT_BINARY_DIR}/generated)
add_custom_target(relmc_commit
  COMMAND ${CMAKE_COMMAND} -DGIT=${GIT_EXECUTABLE} -DSRC=${PROJECT_SOURCE_DIR}
          -DOUT=${RELMC_GENERATED_DIR}/relmc_commit.hpp -P ${PROJECT_SOURCE_DIR}/cmake/relmc_commit.cmake
  BYPRODUCTS ${RELMC_GENERATED_DIR}/relmc_commit.hpp
  COMMENT "relmc: source commit" VERBATIM)

# --- kernels: pure maths --------------------------------------------------------------------------
# Sources in the folders of docs/architecture.md (kernels/src/<area>/); their private headers are included by their
# path below kernels/src ("core/lane_ops.hpp"), so that a folder's private header is reached the same way from any.
file(GLOB_RECURSE RELMC_KERNEL_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/kernels/src/*.cpp)
add_library(relmc_kernels STATIC ${RELMC_KERNEL_SOURCES})
add_library(relmc::kernels ALIAS relmc_kernels)
set_target_properties(relmc_kernels PROPERTIES EXPORT_NAME kernels OUTPUT_NAME relmc_kernels)
target_include_directories(relmc_kernels PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/kernels/include>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                         PRIVATE ${PROJECT_SOURCE_DIR}/kernels/src)
# ERFA (time scales, Earth rotation, Sun and Moon) is private; users of the installed static library link it by name.
target_link_libraries(relmc_kernels PUBLIC Eigen3::Eigen mvec
                                    PRIVATE $<BUILD_INTERFACE:relmc::erfa> $<INSTALL_INTERFACE:erfa>)
# -march is public: the headers pass vector types by value (vector_math.hpp), whose ABI depends on it.
target_compile_options(relmc_kernels PUBLIC ${RELMC_ARCH_OPTIONS})
# The batch kernels' vector code (kernels/include/relmc/kernels/core/vector_math.hpp): -fno-math-errno lets the sqrt, fma and
# nearbyint lane loops compile to single vector instructions (nothing in relmc reads errno); atan2, cbrt, expm1, log1p
# come from glibc's libmvec. Never -ffast-math: several kernels rely on IEEE rounding (compensated sums).
# -Wno-psabi (for relmc's code only, not its users): GCC notes that passing 64-byte vectors by value changed ABI in
# GCC 4.6; every caller is compiled with the same compiler and -march.
target_compile_options(relmc_kernels PRIVATE -fno-math-errno)
target_compile_options(relmc_kernels PUBLIC $<BUILD_INTERFACE:-Wno-psabi>)

# --- engine: orchestration, truth, studies, output ------------------------------------------------
file(GLOB_RECURSE RELMC_ENGINE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/engine/src/*.cpp)
add_library(relmc_engine STATIC ${RELMC_ENGINE_SOURCES})
add_library(relmc::engine ALIAS relmc_engine)
set_target_properties(relmc_engine PROPERTIES EXPORT_NAME engine OUTPUT_NAME relmc_engine)
# sqrt without errno lets the truth's per-lane loops (CVODE's error weights and root functions) vectorize; nothing in
# relmc reads errno. Set for the whole engine, where it was a list of the truth's sources: every studies/*.toml gives
# the same bits either way (scripts/compare_builds.sh), and one rule for the library cannot fall out of step with
# the truth's files.
target_compile_options(relmc_engine PRIVATE -fno-math-errno)
# The Runge-Kutta-Nystrom chunk loops (16 lanes a component): full-width vectors where the machine has them (GCC prefers 256-bit
# vectors on AVX-512 machines unless told; a no-op without AVX-512).
set_source_files_properties(${PROJECT_SOURCE_DIR}/engine/src/truth/truth_nystrom.cpp PROPERTIES COMPILE_OPTIONS
                            -mprefer-vector-width=512)
target_include_directories(relmc_engine PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/engine/include>
                                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                        PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
# The shipped coefficient files (data/gravity) are found here unless RELMC_DATA_DIR says otherwise (truth_forces.hpp).
set_source_files_properties(${PROJECT_SOURCE_DIR}/engine/src/study/truth_forces.cpp PROPERTIES
                            COMPILE_DEFINITIONS "RELMC_DATA_DIR_DEFAULT=\"${PROJECT_SOURCE_DIR}/data\"")
# Only version.cpp sees the version and commit: a new commit recompiles one file, not every target.
# What besides the source decides the bits of a result (engine_build(), checked by --resume and merge): compiler,
# flags, RELMC_ARCH and the sanitizer build.
string(TOUPPER "${CMAKE_BUILD_TYPE}" _relmc_config)
string(STRIP "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_relmc_config}}" _relmc_flags)
string(REPLACE ";" " " _relmc_arch_flags "${RELMC_ARCH_OPTIONS}")
string(MD5 _relmc_features "${RELMC_CPU_FEATURES}") # what -march enabled (native differs from machine to machine)
string(SUBSTRING "${_relmc_features}" 0 12 _relmc_features)
# (No ';' in it: it is one element of a COMPILE_DEFINITIONS list.)
set(RELMC_BUILD_ID "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}, ${CMAKE_BUILD_TYPE} [${_relmc_flags}], \
RELMC_ARCH=${RELMC_ARCH} [${_relmc_arch_flags}] features ${_relmc_features}, sanitize=${RELMC_SANITIZE}")
set_source_files_properties(${PROJECT_SOURCE_DIR}/engine/src/results/version.cpp PROPERTIES
                            COMPILE_DEFINITIONS "RELMC_VERSION=\"${PROJECT_VERSION}\";RELMC_BUILD_ID=\"${RELMC_BUILD_ID}\""
                            INCLUDE_DIRECTORIES ${RELMC_GENERATED_DIR}
                            OBJECT_DEPENDS ${RELMC_GENERATED_DIR}/relmc_commit.hpp)
add_dependencies(relmc_engine relmc_commit)
# The start-up CPU check runs before any code compiled for RELMC_ARCH, so it is compiled for baseline x86-64 (the
# last -march wins); engine/src/run/cpu_check.cpp says why. Everything linking the engine keeps it.
relmc_cpu_check_properties(${PROJECT_SOURCE_DIR}/engine/src/run/cpu_check.cpp "${RELMC_CPU_FEATURES}")
target_link_options(relmc_engine INTERFACE "LINKER:--undefined=relmc_check_cpu")
# Public: what the engine's headers (hdf5_file.hpp) or its users (the CLI, tests: fmt, OpenMP, toml++, H5LT) use.
target_link_libraries(relmc_engine
  PUBLIC relmc::kernels hdf5::hdf5 hdf5::hdf5_hl fmt::fmt tomlplusplus::tomlplusplus OpenMP::OpenMP_CXX
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared ZLIB::ZLIB
          $<BUILD_INTERFACE:relmc::random123>)

# --- the relmc command ----------------------------------------------------------------------------
file(GLOB RELMC_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/engine/cli/*.cpp)
add_executable(relmc ${RELMC_CLI_SOURCES})
target_link_libraries(relmc PRIVATE relmc::engine CLI11::CLI11)

# --- MPI (optional): `mpirun -np N relmc run STUDY` (docs/cluster.md) ----------------------------------------------
# Only the relmc command links MPI (engine/mpi/, a library of its own): the installed engine package does not depend
# on it. Without MPI the command still runs every study in one process and says so in `relmc --version`.
option(RELMC_MPI "Build relmc with MPI support when CMake's FindMPI finds an MPI (Debian 12: libopenmpi-dev)" ON)
if(RELMC_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
if(RELMC_MPI AND MPI_CXX_FOUND)
  file(GLOB RELMC_MPI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/engine/mpi/src/*.cpp)
  add_library(relmc_mpi STATIC ${RELMC_MPI_SOURCES})
  target_include_directories(relmc_mpi PUBLIC ${PROJECT_SOURCE_DIR}/engine/mpi/include)
  target_link_libraries(relmc_mpi PUBLIC relmc::engine MPI::MPI_CXX)
  target_link_libraries(relmc PRIVATE relmc_mpi)
  target_compile_definitions(relmc PRIVATE RELMC_HAVE_MPI=1)
  set(RELMC_MPIEXEC ${MPIEXEC_EXECUTABLE})
  message(STATUS "relmc: MPI ${MPI_CXX_VERSION}, mpiexec ${MPIEXEC_EXECUTABLE}")
else()
  message(STATUS "relmc: built without MPI (RELMC_MPI=${RELMC_MPI}; libopenmpi-dev installs it on Debian 12)")
endif()

# --- the Python module (docs/python.md): relmc._core over relmc::engine and the relmc package ------------------------
option(RELMC_PYTHON "Build the relmc Python module (pybind11; Debian 12: pybind11-dev, python3-dev)" ON)
set(RELMC_PYTHON_MODULE OFF)
if(RELMC_PYTHON)
  # The extension is a shared object: the static libraries it links are compiled position-independent (in the relmc
  # executable the linker relaxes the GOT and thread-local accesses again).
  set_target_properties(relmc_kernels relmc_engine PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_subdirectory(python)
endif()

# Formatting with the repository's .clang-format (scripts/format.sh): `format` rewrites relmc's C++ files in place,
# `format-check` lists those that differ; ctest format_check (tests/CMakeLists.txt) runs the check in `make test`.
find_program(RELMC_CLANG_FORMAT NAMES clang-format clang-format-14)
if(RELMC_CLANG_FORMAT)
  add_custom_target(format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/format.sh ${RELMC_CLANG_FORMAT} VERBATIM)
  add_custom_target(format-check COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/format.sh --check ${RELMC_CLANG_FORMAT}
                    VERBATIM)
endif()

if(RELMC_INSTALL)
  include(relmc_install) # relmc, libraries, headers, relmcConfig.cmake exporting relmc::kernels / relmc::engine
endif()
if(RELMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(fuzz) # libFuzzer tests (label fuzz), only when clang++ is installed
endif()
if(RELMC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
message(STATUS "relmc: configured: relmc, relmc::kernels, relmc::engine; tests ${RELMC_BUILD_TESTS}, benchmarks "
               "${RELMC_BUILD_BENCH}, install rules ${RELMC_INSTALL}")
