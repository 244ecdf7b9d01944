include(CMakePackageConfigHelpers)
set(REDMILL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/redmill)
install(EXPORT redmill-targets NAMESPACE redmill:: FILE redmill-targets.cmake
        DESTINATION ${REDMILL_CMAKE_DIR})
configure_package_config_file(cmake/redmill-config.cmake.in
  ${PROJECT_BINARY_DIR}/redmill-config.cmake INSTALL_DESTINATION ${REDMILL_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/redmill-config-version.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/redmill-config.cmake
              ${PROJECT_BINARY_DIR}/redmill-config-version.cmake
        DESTINATION ${REDMILL_CMAKE_DIR})
if(EXISTS ${PROJECT_SOURCE_DIR}/datasets)
  install(DIRECTORY datasets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/redmill/datasets
          PATTERN "*.py" EXCLUDE)
endif()
