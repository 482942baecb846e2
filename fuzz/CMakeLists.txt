# Fuzzing (libFuzzer). Two roles:
#  - standalone project (cmake -S fuzz -B build/fuzz -DCMAKE_CXX_COMPILER=clang++): builds the harnesses with
#    -fsanitize=fuzzer,address,undefined from the parser sources only (no HDF5, SUNDIALS or OpenMP needed);
#  - included from the main build (add_subdirectory): registers the ctest tests (label `fuzz`) that configure,
#    build (in BUILD/fuzz-clang) and run the standalone project through run_fuzz.sh, when clang++ is installed. A GCC-only machine
#    gets no fuzz tests and an unchanged build.
cmake_minimum_required(VERSION 3.20)

if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  project(relmc_fuzz CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "the fuzz harnesses need clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
  find_package(fmt REQUIRED)
  find_package(tomlplusplus 3 REQUIRED)
  get_filename_component(root ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
  list(APPEND CMAKE_MODULE_PATH ${root}/cmake)
  find_package(ERFA REQUIRED) # relmc::erfa: the epoch and ephemerides the study parser configures forces with
  file(GLOB_RECURSE kernel_sources ${root}/kernels/src/*.cpp)
  set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  add_library(relmc_fuzz_parsers STATIC ${kernel_sources} ${root}/engine/src/study/study.cpp
              ${root}/engine/src/study/study_parameters.cpp ${root}/engine/src/study/study_models_truth.cpp
              ${root}/engine/src/study/truth_integrator.cpp
              ${root}/engine/src/study/truth_forces.cpp
              ${root}/engine/src/study/parameter.cpp ${root}/engine/src/study/domains.cpp ${root}/engine/src/evaluate/case_values.cpp
              ${root}/engine/src/study/input_file.cpp
              ${root}/engine/cli/case_input.cpp)
  target_include_directories(relmc_fuzz_parsers PUBLIC ${root}/kernels/include ${root}/engine/include
                                                       ${root}/engine/cli
                                                PRIVATE ${root}/kernels/src ${root}/engine/src)
  target_compile_options(relmc_fuzz_parsers PUBLIC ${sanitizers} -fsanitize=fuzzer-no-link -Wno-psabi)
  target_link_libraries(relmc_fuzz_parsers PUBLIC Eigen3::Eigen fmt::fmt tomlplusplus::tomlplusplus relmc::erfa)
  target_link_options(relmc_fuzz_parsers PUBLIC ${sanitizers})
  foreach(target study case_input)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE relmc_fuzz_parsers)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
else()
  find_program(RELMC_CLANGXX NAMES clang++ clang++-14)
  if(RELMC_CLANGXX)
    foreach(target study case_input)
      add_test(NAME fuzz_${target}
               COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh ${RELMC_CLANGXX} ${CMAKE_BINARY_DIR}/fuzz-clang ${target} 60)
      set_tests_properties(fuzz_${target} PROPERTIES LABELS fuzz TIMEOUT 1200 RUN_SERIAL TRUE)
    endforeach()
  else()
    message(STATUS "clang++ not found: no fuzz tests (apt-get install clang)")
  endif()
endif()
