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
