# A tiny project using relmc the two ways a user can (tests/consumer/check_package.cmake drives it):
#   cmake -S tests/consumer -B b -DCMAKE_PREFIX_PATH=<install prefix>     find_package(relmc) on an installed tree
#   cmake -S tests/consumer -B b -DRELMC_SOURCE=<relmc source tree>       add_subdirectory(<relmc source tree>)
cmake_minimum_required(VERSION 3.25)
project(relmc_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

set(RELMC_SOURCE "" CACHE PATH "relmc source tree to use through add_subdirectory (empty: find_package(relmc))")
if(RELMC_SOURCE)
  add_subdirectory(${RELMC_SOURCE} relmc)
else()
  find_package(relmc 0.1 REQUIRED)
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE relmc::engine)
