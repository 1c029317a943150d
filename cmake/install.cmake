# Install rules and the exported CMake package of the library (stobench::observers,
# stobench::plants), and a Debian package of them (CPack): what a controller's build needs,
# nothing of the benchmark.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(STOBENCH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/stobench)

install(TARGETS stobench_observers stobench_plants EXPORT stobench_targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(room IN ITEMS estimators plants)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${room}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/stobench/${room}
          COMPONENT development FILES_MATCHING PATTERN "*.h")
endforeach()
install(EXPORT stobench_targets NAMESPACE stobench:: FILE stobench-targets.cmake DESTINATION ${STOBENCH_CMAKE_DIR}
        COMPONENT development)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/stobench-config.cmake.in
                              ${PROJECT_BINARY_DIR}/stobench-config.cmake INSTALL_DESTINATION ${STOBENCH_CMAKE_DIR})
# Semantic versioning: before 1.0 a minor release may break the interface, after it a major one.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(stobench_compatibility SameMinorVersion)
else()
  set(stobench_compatibility SameMajorVersion)
endif()
write_basic_package_version_file(${PROJECT_BINARY_DIR}/stobench-config-version.cmake
                                 COMPATIBILITY ${stobench_compatibility})
install(FILES ${PROJECT_BINARY_DIR}/stobench-config.cmake ${PROJECT_BINARY_DIR}/stobench-config-version.cmake
        DESTINATION ${STOBENCH_CMAKE_DIR} COMPONENT development)

# `cpack -G DEB` in the build folder writes stobench-dev_<version>_<arch>.deb; installed with
# `apt install ./stobench-dev_*.deb`, find_package(stobench) finds it under /usr.
# The package holds the library only: packaging must not build the whole bench first.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
set(CPACK_PACKAGE_NAME stobench-dev)
set(CPACK_PACKAGE_VENDOR stobench)
set(CPACK_PACKAGE_CONTACT "stobench maintainers <stobench@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "velocity observers for mechanical systems with friction (C++ headers, static library, CMake package)")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_COMPONENTS_ALL development)
set(CPACK_DEB_COMPONENT_INSTALL OFF)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libeigen3-dev (>= 3.4), nlohmann-json3-dev (>= 3.10)")
include(CPack)
