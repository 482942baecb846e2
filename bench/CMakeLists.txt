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
