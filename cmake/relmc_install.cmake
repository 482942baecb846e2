# cmake --install: the relmc command, the kernel and engine libraries with their headers, and the CMake package
# relmcConfig.cmake (find_package(relmc) -> relmc::kernels, relmc::engine, with their dependencies found again).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(RELMC_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/relmc)

install(TARGETS relmc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS relmc_kernels relmc_engine EXPORT relmcTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/kernels/include/ ${PROJECT_SOURCE_DIR}/engine/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
# The shipped coefficient files, found beside an installed relmc (truth_forces.hpp, relmc_data_dir).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/relmc/data)
install(EXPORT relmcTargets NAMESPACE relmc:: DESTINATION ${RELMC_INSTALL_CMAKEDIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/relmcConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/relmcConfig.cmake INSTALL_DESTINATION ${RELMC_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/relmcConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/relmcConfig.cmake ${PROJECT_BINARY_DIR}/relmcConfigVersion.cmake
        DESTINATION ${RELMC_INSTALL_CMAKEDIR})
