# The relmc Python module (docs/python.md): relmc._core, a pybind11 extension over relmc::engine, and the pure-Python
# package around it (python/relmc/). Built with the default targets into ${PROJECT_BINARY_DIR}/python/relmc, which the
# tests put on PYTHONPATH; `cmake --install` (component python) copies the package into the site-packages directory of
# the python3 it was built for (Debian: /usr/local/lib/python3.11/dist-packages, on the system python3's sys.path).
# The interpreter: RELMC_PYTHON_EXECUTABLE, default the system's /usr/bin/python3 where it exists (a pyenv python3
# earlier on PATH has no Debian numpy, h5py or pybind11).
if(NOT DEFINED RELMC_PYTHON_EXECUTABLE)
  if(EXISTS /usr/bin/python3)
    set(RELMC_PYTHON_EXECUTABLE /usr/bin/python3)
  else()
    find_program(RELMC_PYTHON_EXECUTABLE python3)
  endif()
endif()
set(RELMC_PYTHON_EXECUTABLE ${RELMC_PYTHON_EXECUTABLE} CACHE FILEPATH "The python3 the relmc module is built for")
set(Python_EXECUTABLE ${RELMC_PYTHON_EXECUTABLE})
find_package(Python COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
if(Python_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(WARNING "relmc: no Python module (needs python3-dev and pybind11-dev: scripts/install-deps.sh installs them)")
  set(RELMC_PYTHON_MODULE OFF PARENT_SCOPE)
  return()
endif()
set(RELMC_PYTHON_MODULE ON PARENT_SCOPE)
set(RELMC_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)
message(STATUS "relmc: Python module for ${Python_EXECUTABLE} (Python ${Python_VERSION}, pybind11 ${pybind11_VERSION})")

set(RELMC_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/relmc)
set(RELMC_PYTHON_PACKAGE_DIR ${RELMC_PYTHON_PACKAGE_DIR} PARENT_SCOPE)
# NO_EXTRAS: no link-time optimization of the module (the engine it calls is not LTO-built; GCC warns on serial LTO).
pybind11_add_module(relmc_python MODULE NO_EXTRAS ${CMAKE_CURRENT_SOURCE_DIR}/src/module.cpp)
target_link_libraries(relmc_python PRIVATE relmc::engine)
set_target_properties(relmc_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${RELMC_PYTHON_PACKAGE_DIR})
# The package's Python files beside the extension, refreshed at every build.
file(GLOB RELMC_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/relmc/*)
set(copied)
foreach(f ${RELMC_PYTHON_FILES})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${RELMC_PYTHON_PACKAGE_DIR}/${name} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f}
                     ${RELMC_PYTHON_PACKAGE_DIR}/${name} DEPENDS ${f} VERBATIM)
  list(APPEND copied ${RELMC_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(relmc_python_files ALL DEPENDS ${copied})
add_dependencies(relmc_python relmc_python_files)

if(RELMC_INSTALL)
  if(NOT DEFINED RELMC_PYTHON_INSTALL_DIR)
    # The interpreter's own package directory under the prefix (Debian's python3: /usr/local/lib/python3.X/dist-packages
    # for /usr/local), so that it imports the module without PYTHONPATH; else the prefix's standard site-packages.
    execute_process(COMMAND ${Python_EXECUTABLE} -c [=[
import sys, sysconfig
p = sys.argv[1].rstrip("/")
on_path = [d for d in sys.path if d.startswith(p + "/lib/") and d.endswith(("dist-packages", "site-packages"))]
print(on_path[0] if on_path else sysconfig.get_path("platlib", "posix_prefix", vars={"base": p, "platbase": p}))
]=] ${CMAKE_INSTALL_PREFIX}
                    OUTPUT_VARIABLE RELMC_PYTHON_INSTALL_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
  endif()
  set(RELMC_PYTHON_INSTALL_DIR ${RELMC_PYTHON_INSTALL_DIR} CACHE PATH "Where cmake --install puts the relmc package")
  install(TARGETS relmc_python LIBRARY DESTINATION ${RELMC_PYTHON_INSTALL_DIR}/relmc COMPONENT python)
  install(FILES ${RELMC_PYTHON_FILES} DESTINATION ${RELMC_PYTHON_INSTALL_DIR}/relmc COMPONENT python)
  message(STATUS "relmc: cmake --install puts the Python module in ${RELMC_PYTHON_INSTALL_DIR}")
endif()
