cmake_minimum_required(VERSION 3.25)
project(relmc VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(RELMC_NATIVE "Optimize for the building machine (-march=native)" ON)
option(RELMC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RELMC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RELMC_BUILD_BENCH "Build the Google Benchmark programs" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(RELMC_NATIVE)
  add_compile_options(-march=native)
endif()
if(RELMC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(SUNDIALS 6 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C HL)
find_package(fmt REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 REQUIRED)

# Engine version and commit, stamped into every result file.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE RELMC_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT RELMC_GIT_COMMIT)
  set(RELMC_GIT_COMMIT "unknown")
endif()

# --- kernels: pure maths --------------------------------------------------------------------------
file(GLOB RELMC_KERNEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/kernels/src/*.cpp)
add_library(relmc_kernels STATIC ${RELMC_KERNEL_SOURCES})
add_library(relmc::kernels ALIAS relmc_kernels)
target_include_directories(relmc_kernels PUBLIC ${CMAKE_SOURCE_DIR}/kernels/include)
target_link_libraries(relmc_kernels PUBLIC Eigen3::Eigen)
# The batch kernels' vector code (kernels/include/relmc/kernels/vector_math.hpp): -fno-math-errno lets the sqrt, fma and
# nearbyint lane loops compile to single vector instructions (nothing in relmc reads errno); atan2, cbrt, expm1, log1p
# come from glibc's libmvec. Never -ffast-math: several kernels rely on IEEE rounding (compensated sums).
# -Wno-psabi: GCC notes that passing 128-byte vectors by value changed ABI in GCC 4.6; every caller is compiled here.
target_compile_options(relmc_kernels PRIVATE -fno-math-errno -Wno-psabi)
target_link_libraries(relmc_kernels PUBLIC mvec)

# --- engine: orchestration, truth, studies, output ------------------------------------------------
file(GLOB RELMC_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/engine/src/*.cpp)
add_library(relmc_engine STATIC ${RELMC_ENGINE_SOURCES})
add_library(relmc::engine ALIAS relmc_engine)
# sqrt without errno lets the truth's per-lane loops (error weights) vectorize; nothing in relmc reads errno.
set_source_files_properties(${CMAKE_SOURCE_DIR}/engine/src/truth.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
# The DOP853 chunk loops (16 lanes a component): full-width vectors where the machine has them (GCC prefers 256-bit
# vectors on AVX-512 machines unless told; a no-op without AVX-512).
set_source_files_properties(${CMAKE_SOURCE_DIR}/engine/src/truth_dop853.cpp PROPERTIES COMPILE_OPTIONS
                            "-fno-math-errno;-mprefer-vector-width=512")
target_include_directories(relmc_engine PUBLIC ${CMAKE_SOURCE_DIR}/engine/include ${HDF5_INCLUDE_DIRS})
# Only version.cpp sees the version and commit: a new commit recompiles one file, not every target.
set_source_files_properties(${CMAKE_SOURCE_DIR}/engine/src/version.cpp PROPERTIES COMPILE_DEFINITIONS
                            "RELMC_VERSION=\"${PROJECT_VERSION}\";RELMC_GIT_COMMIT=\"${RELMC_GIT_COMMIT}\"")
target_link_libraries(relmc_engine PUBLIC relmc::kernels OpenMP::OpenMP_CXX
  SUNDIALS::cvode_shared SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared
  ${HDF5_LIBRARIES} ${HDF5_HL_LIBRARIES} fmt::fmt tomlplusplus::tomlplusplus)

# --- the relmc command ----------------------------------------------------------------------------
file(GLOB RELMC_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/engine/cli/*.cpp)
add_executable(relmc ${RELMC_CLI_SOURCES})
target_link_libraries(relmc PRIVATE relmc::engine CLI11::CLI11)

if(RELMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(fuzz) # libFuzzer tests (label fuzz), only when clang++ is installed
endif()
if(RELMC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
