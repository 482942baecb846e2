# cmake -DMODE=find_package|add_subdirectory -DRELMC_BINARY_DIR=... -DRELMC_SOURCE_DIR=... -DWORK_DIR=...
#       -DCMAKE_CXX_COMPILER=... -P check_package.cmake
# find_package:     cmake --install the built relmc into WORK_DIR/prefix, check what is there, then configure, build
#                   and run the consumer project (tests/consumer) against it with find_package(relmc); its compile
#                   commands must not point into the source tree.
# add_subdirectory: configure the consumer project with relmc as a subdirectory and compile its main.cpp (the cheap
#                   half: building relmc a second time would take minutes).
# The consumer is built without optimization (no CMAKE_BUILD_TYPE) to keep the test fast.
cmake_minimum_required(VERSION 3.25)
foreach(var MODE RELMC_BINARY_DIR RELMC_SOURCE_DIR WORK_DIR CMAKE_CXX_COMPILER)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "check_package.cmake: -D${var}=... is required")
  endif()
endforeach()

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}")
  endif()
  message(STATUS "ok: ${what}")
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(consumer_args -S ${RELMC_SOURCE_DIR}/tests/consumer -B ${WORK_DIR}/build -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER})

if(MODE STREQUAL "find_package")
  set(prefix ${WORK_DIR}/prefix)
  run("cmake --install" ${CMAKE_COMMAND} --install ${RELMC_BINARY_DIR} --prefix ${prefix})
  foreach(f bin/relmc lib/librelmc_kernels.a lib/librelmc_engine.a include/relmc/kernels/models/cw.hpp
            include/relmc/engine/results/version.hpp lib/cmake/relmc/relmcConfig.cmake lib/cmake/relmc/relmcTargets.cmake)
    if(NOT EXISTS ${prefix}/${f})
      message(FATAL_ERROR "cmake --install did not install ${f}")
    endif()
  endforeach()
  run("installed relmc runs" ${prefix}/bin/relmc models)
  run("consumer configure (find_package)" ${CMAKE_COMMAND} ${consumer_args} -DCMAKE_PREFIX_PATH=${prefix})
  run("consumer build" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
  run("consumer runs" ${WORK_DIR}/build/consumer)
  if(NOT run_output MATCHES "consumer: ok")
    message(FATAL_ERROR "consumer output:\n${run_output}")
  endif()
  file(READ ${WORK_DIR}/build/compile_commands.json commands)
  string(FIND "${commands}" "${RELMC_SOURCE_DIR}/kernels/include" in_source)
  if(NOT in_source EQUAL -1)
    message(FATAL_ERROR "the installed package points into the source tree:\n${commands}")
  endif()
elseif(MODE STREQUAL "add_subdirectory")
  run("consumer configure (add_subdirectory)" ${CMAKE_COMMAND} ${consumer_args} -DRELMC_SOURCE=${RELMC_SOURCE_DIR})
  run("consumer main.cpp compiles" ${CMAKE_COMMAND} --build ${WORK_DIR}/build --target main.cpp.o)
else()
  message(FATAL_ERROR "check_package.cmake: MODE must be find_package or add_subdirectory, not '${MODE}'")
endif()
file(REMOVE_RECURSE ${WORK_DIR})
