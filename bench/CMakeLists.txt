find_package(benchmark REQUIRED)

# One benchmark program per kernel family: bench/bench_<family>.cpp.
file(GLOB RELMC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${RELMC_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE relmc::engine benchmark::benchmark)
  if(RELMC_BUILD_TESTS)
    # Smoke run: every benchmark compiles and runs once at minimal time (no timing is judged here).
    add_test(NAME smoke_${name} COMMAND ${name} --benchmark_min_time=0.001)
    set_tests_properties(smoke_${name} PROPERTIES LABELS bench_smoke)
  endif()
endforeach()

# bench_study finds studies/default.toml in the source tree; its smoke run uses a tiny study instead.
target_compile_definitions(bench_study PRIVATE RELMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(RELMC_BUILD_TESTS)
  set_tests_properties(smoke_bench_study PROPERTIES
    ENVIRONMENT "RELMC_BENCH_STUDY=${CMAKE_CURRENT_SOURCE_DIR}/studies/smoke_study.toml")
  # The SciPy baseline of bench_truth (bench/baselines/truth_scipy.py) on 2 samples.
  add_test(NAME smoke_truth_scipy
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/baselines/truth_scipy.py
                   ${CMAKE_CURRENT_BINARY_DIR}/smoke_truth_scipy.json --samples 2)
  set_tests_properties(smoke_truth_scipy PROPERTIES LABELS bench_smoke)
endif()

# The C++ batch path the Python module is measured against (bench/python/bench_python.py, docs/python.md "Speed").
add_executable(python_batch_baseline ${CMAKE_CURRENT_SOURCE_DIR}/python/batch_baseline.cpp)
target_link_libraries(python_batch_baseline PRIVATE relmc::engine)
if(RELMC_BUILD_TESTS AND RELMC_PYTHON_MODULE)
  # Smoke run of the comparison on 2000 deputies (no timing is judged here).
  add_test(NAME smoke_bench_python COMMAND ${RELMC_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/bench_python.py
                                           $<TARGET_FILE:python_batch_baseline> --n 2000 --times 10 --repeats 1)
  set_tests_properties(smoke_bench_python PROPERTIES LABELS "bench_smoke;python"
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
endif()

# Writer rank or parallel HDF5 (docs/cluster.md): a program of its own, linked to Debian's MPI build of HDF5
# (libhdf5-openmpi-dev) and not to the engine, whose serial HDF5 cannot share a program with it.
if(RELMC_MPI AND MPI_CXX_FOUND)
  find_path(RELMC_HDF5_MPI_INCLUDE H5FDmpio.h PATHS /usr/include/hdf5/openmpi NO_DEFAULT_PATH)
  find_library(RELMC_HDF5_MPI_LIBRARY NAMES hdf5_openmpi)
  if(RELMC_HDF5_MPI_INCLUDE AND RELMC_HDF5_MPI_LIBRARY)
    add_executable(bench_parallel_hdf5 ${CMAKE_CURRENT_SOURCE_DIR}/parallel_hdf5/bench_parallel_hdf5.cpp)
    target_include_directories(bench_parallel_hdf5 PRIVATE ${RELMC_HDF5_MPI_INCLUDE})
    target_link_libraries(bench_parallel_hdf5 PRIVATE ${RELMC_HDF5_MPI_LIBRARY} MPI::MPI_CXX z)
    if(RELMC_BUILD_TESTS)
      # Smoke run on 2 ranks and 4 small chunks: every mode runs and its file holds exactly the rows written.
      add_test(NAME smoke_bench_parallel_hdf5
               COMMAND ${RELMC_MPIEXEC} --oversubscribe -np 2 $<TARGET_FILE:bench_parallel_hdf5>
                       ${CMAKE_CURRENT_BINARY_DIR} 4 64)
      set_tests_properties(smoke_bench_parallel_hdf5 PROPERTIES LABELS "bench_smoke;mpi"
        ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
    endif()
  else()
    message(STATUS "relmc: bench_parallel_hdf5 not built (libhdf5-openmpi-dev not found)")
  endif()
endif()
