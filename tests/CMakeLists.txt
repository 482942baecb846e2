find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per header under test: tests/<lib>/<area>/test_<concept>.cpp for relmc/<lib>/<area>/<concept>.hpp.
file(GLOB_RECURSE RELMC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${RELMC_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE relmc::engine GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE RELMC_BINARY_DIR="${PROJECT_BINARY_DIR}"
                                             RELMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(name STREQUAL "test_nystrom_methods" OR name STREQUAL "test_hdf5_journal" OR name STREQUAL "test_truth_drift")
    # The tableaus, the journaling HDF5 driver and the truth's drift are the engine's internals (engine/src), tested
    # on their own.
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
  endif()
  if(name STREQUAL "test_truth_default_study")
    # The default study's 10240 samples against the long-double reference, label `accuracy`; 640 s measured at
    # load ~10 on 2 cores, hence the long timeout.
    target_link_libraries(${name} PRIVATE OpenMP::OpenMP_CXX)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS accuracy TIMEOUT 1800)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
  endif()
endforeach()

# Command-line tests drive the built relmc binary.
file(GLOB RELMC_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script ${RELMC_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli_${name} COMMAND bash ${script} $<TARGET_FILE:relmc> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_${name} PROPERTIES LABELS cli)
endforeach()

# In a sanitizer build, LeakSanitizer ignores Open MPI's own start-up allocations (tests/lsan_openmpi.supp). The
# slow unwinder is needed for the suppressions to see them: the fast one stops in Open MPI's frames (built without
# frame pointers) and leaves stacks of "<unknown module>" that no library pattern matches.
set(RELMC_LSAN_MPI "")
if(RELMC_SANITIZE)
  set(RELMC_LSAN_MPI
      ";LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_openmpi.supp:print_suppressions=0;ASAN_OPTIONS=fast_unwind_on_malloc=0")
endif()
# MPI tests (tests/mpi/*.sh): mpirun -np 2 and an oversubscribed -np 4, only in a build with MPI. Open MPI refuses to
# run as root without the two variables (CI containers run as root). Label mpi; one at a time (RUN_SERIAL): each
# already runs 2-4 ranks on the machine's cores.
if(TARGET relmc_mpi)
  file(GLOB RELMC_MPI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/*.sh)
  list(FILTER RELMC_MPI_TESTS EXCLUDE REGEX "/lib\\.sh$")
  foreach(script ${RELMC_MPI_TESTS})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME ${name} COMMAND bash ${script} $<TARGET_FILE:relmc> ${PROJECT_SOURCE_DIR} ${RELMC_MPIEXEC})
    set_tests_properties(${name} PROPERTIES LABELS mpi RUN_SERIAL TRUE TIMEOUT 900
                         ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1${RELMC_LSAN_MPI}")
  endforeach()
  # Kill / resume at random under MPI (tests/stress/, label stress): 3 trials take ~3 min here, so they are not part
  # of the default run: configure with -DRELMC_STRESS_TESTS=ON, then `ctest -L stress` (RELMC_MPI_KILL_TRIALS for more).
  option(RELMC_STRESS_TESTS "Register the long kill / resume stress tests (label stress)" OFF)
  set(RELMC_STRESS_SCRIPTS "")
  if(RELMC_STRESS_TESTS)
    file(GLOB RELMC_STRESS_SCRIPTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stress/*.sh)
  endif()
  foreach(script ${RELMC_STRESS_SCRIPTS})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME stress_${name} COMMAND bash ${script} $<TARGET_FILE:relmc> ${PROJECT_SOURCE_DIR} ${RELMC_MPIEXEC})
    set_tests_properties(stress_${name} PROPERTIES LABELS stress RUN_SERIAL TRUE TIMEOUT 1800
                         ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1${RELMC_LSAN_MPI}")
  endforeach()
endif()

# The include direction of docs/architecture.md over every #include line (its rules are that page's tables).
add_test(NAME include_direction COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_include_direction.py
                                        ${PROJECT_SOURCE_DIR})
set_tests_properties(include_direction PROPERTIES LABELS unit)
# Every repository path the tree's comments, docs and scripts cite names a file (a move leaves none behind).
add_test(NAME repo_paths COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_repo_paths.py
                                 ${PROJECT_SOURCE_DIR})
set_tests_properties(repo_paths PROPERTIES LABELS unit)

# Every C++ file follows .clang-format (scripts/format.sh --check: one line against the style fails it).
if(RELMC_CLANG_FORMAT)
  add_test(NAME format_check COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/format.sh --check ${RELMC_CLANG_FORMAT})
  set_tests_properties(format_check PROPERTIES LABELS unit)
endif()

# Post-processing script check (Debian's python3 has h5py and matplotlib; pyenv's may not).
add_test(NAME py_plot_study COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/py/test_plot_study.py
                                    $<TARGET_FILE:relmc> ${PROJECT_SOURCE_DIR})
set_tests_properties(py_plot_study PROPERTIES LABELS python)

# The Python module (python/, docs/python.md) against the relmc command, bit for bit, and its refusals (pytest).
if(RELMC_PYTHON_MODULE)
  add_test(NAME py_module COMMAND ${RELMC_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                                  ${CMAKE_CURRENT_SOURCE_DIR}/py/test_relmc_module.py)
  # journal_stop leaves a file inside an unfinished commit, which relmc.open must finish.
  add_executable(journal_stop tools/journal_stop.cpp)
  target_link_libraries(journal_stop PRIVATE relmc::engine)
  target_include_directories(journal_stop PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
  set_tests_properties(py_module PROPERTIES LABELS python TIMEOUT 900 ENVIRONMENT
                       "PYTHONPATH=${PROJECT_BINARY_DIR}/python;RELMC=$<TARGET_FILE:relmc>;RELMC_SOURCE=${PROJECT_SOURCE_DIR};RELMC_JOURNAL_STOP=$<TARGET_FILE:journal_stop>")
endif()

# The gravity field against an independent mpmath sum of explicit Legendre polynomials; gravity_probe prints relmc's
# accelerations for the script's points.
add_executable(gravity_probe tools/gravity_probe.cpp)
target_link_libraries(gravity_probe PRIVATE relmc::kernels)
add_test(NAME py_gravity_field COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/py/check_gravity_field.py
                                       $<TARGET_FILE:gravity_probe> ${PROJECT_SOURCE_DIR})
set_tests_properties(py_gravity_field PROPERTIES LABELS python TIMEOUT 600)

# The truth under two-body + J2 + exponential drag in every integrator against SciPy's DOP853 on forces written
# out in the script.
add_test(NAME py_truth_drag_scipy COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/py/check_truth_drag_scipy.py
                                          $<TARGET_FILE:relmc>)
set_tests_properties(py_truth_drag_scipy PROPERTIES LABELS python TIMEOUT 600)

# Octave 7 (Debian's) reads the result file with its own `load`; only where octave is installed.
find_program(RELMC_OCTAVE octave)
if(RELMC_OCTAVE)
  add_test(NAME octave_readback COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/octave/run_octave_readback.sh
                                        $<TARGET_FILE:relmc> ${PROJECT_SOURCE_DIR} ${RELMC_OCTAVE})
  set_tests_properties(octave_readback PROPERTIES LABELS octave)
endif()

# The start-up CPU check (engine/src/run/cpu_check.cpp) refuses to run a program built for a feature this CPU lacks:
# avx5124fmaps, which only Intel's Knights Mill (2017) had. main() must never be reached.
add_executable(cpu_check_refuses ${PROJECT_SOURCE_DIR}/engine/src/run/cpu_check.cpp cpu_check/reached_main.cpp)
relmc_cpu_check_properties(${PROJECT_SOURCE_DIR}/engine/src/run/cpu_check.cpp avx5124fmaps)
add_test(NAME cpu_check_refuses_missing_feature COMMAND cpu_check_refuses)
set_tests_properties(cpu_check_refuses_missing_feature PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "built for RELMC_ARCH=${RELMC_ARCH} but this CPU lacks avx5124fmaps\\."
  FAIL_REGULAR_EXPRESSION "main reached")

# The installed package (cmake --install) used by a consumer project with find_package(relmc), and relmc used
# through add_subdirectory: tests/consumer/check_package.cmake.
if(RELMC_INSTALL)
  foreach(mode find_package add_subdirectory)
    add_test(NAME package_${mode}
             COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DRELMC_BINARY_DIR=${PROJECT_BINARY_DIR}
                     -DRELMC_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_${mode}
                     -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check_package.cmake)
    set_tests_properties(package_${mode} PROPERTIES LABELS package)
  endforeach()
endif()
