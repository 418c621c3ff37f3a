# cmake --install: libraries, headers (with the generated version.h), the Fortran module, the
# CMake package (find_package(aerorom): aerorom::runtime, aerorom::fortran, aerorom::aerorom) and
# pkg-config files (aerorom: the C API; aerorom-fortran: the Fortran module). The CLI and the
# schemas are installed by tools/ and the top level.
include(CMakePackageConfigHelpers)
set(AEROROM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/aerorom)

install(TARGETS aerorom_runtime EXPORT aeroromRuntimeTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET aerorom_fortran)
  install(TARGETS aerorom_fortran EXPORT aeroromRuntimeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${PROJECT_BINARY_DIR}/include/aerorom/fortran/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/aerorom/fortran
    FILES_MATCHING PATTERN "*.mod")
endif()
install(FILES fortran/aerorom.f90 DESTINATION ${CMAKE_INSTALL_DATADIR}/aerorom/fortran)
install(TARGETS aerorom EXPORT aeroromToolchainTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/aerorom DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h" PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/include/aerorom/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/aerorom)

install(EXPORT aeroromRuntimeTargets NAMESPACE aerorom:: DESTINATION ${AEROROM_CMAKE_DIR})
install(EXPORT aeroromToolchainTargets NAMESPACE aerorom:: DESTINATION ${AEROROM_CMAKE_DIR})
configure_package_config_file(cmake/aeroromConfig.cmake.in ${PROJECT_BINARY_DIR}/aeroromConfig.cmake
  INSTALL_DESTINATION ${AEROROM_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/aeroromConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/aeroromConfig.cmake ${PROJECT_BINARY_DIR}/aeroromConfigVersion.cmake
  DESTINATION ${AEROROM_CMAKE_DIR})

# pkg-config files locate the prefix from their own directory, so the tree can be moved.
file(RELATIVE_PATH AEROROM_PC_PREFIX "/root/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/root")
string(REGEX REPLACE "/$" "" AEROROM_PC_PREFIX "${AEROROM_PC_PREFIX}")
foreach(pc aerorom aerorom-fortran)
  configure_file(cmake/${pc}.pc.in ${PROJECT_BINARY_DIR}/${pc}.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/${pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()
