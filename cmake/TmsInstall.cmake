# Install rules: the headers (include/ and each backend's include tree land in one include folder),
# the exported targets tms::tms, tms::openmp, tms::cuda_on_cpu and tms::cuda (those that were
# configured), and tmsConfig.cmake + tmsConfigVersion.cmake for find_package(tms).
include(CMakePackageConfigHelpers)

set(TMS_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/tms" CACHE STRING
    "Where tmsConfig.cmake is installed, relative to the prefix")

set(_tms_header_patterns FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h" PATTERN "*.cuh" PATTERN "*.inl")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
        COMPONENT tms_development ${_tms_header_patterns})
install(DIRECTORY "${PROJECT_SOURCE_DIR}/backends/openmp/" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
        COMPONENT tms_development ${_tms_header_patterns})
if(TARGET tms_cuda OR TARGET tms_cuda_on_cpu)
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/backends/cuda/" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
          COMPONENT tms_development ${_tms_header_patterns})
endif()

install(TARGETS ${_tms_exported} EXPORT tmsTargets)
install(EXPORT tmsTargets NAMESPACE tms:: DESTINATION "${TMS_INSTALL_CMAKEDIR}"
        COMPONENT tms_development)

# What tmsConfig.cmake must find again for the targets that were exported.
set(TMS_CONFIG_HAS_CUDA OFF)
if(TARGET tms_cuda)
  set(TMS_CONFIG_HAS_CUDA ON)
endif()
configure_package_config_file("${CMAKE_CURRENT_LIST_DIR}/tmsConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/tmsConfig.cmake" INSTALL_DESTINATION "${TMS_INSTALL_CMAKEDIR}")
# 0.x: a minor version may break the interface, so only the same minor version is compatible.
write_basic_package_version_file("${PROJECT_BINARY_DIR}/tmsConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES "${PROJECT_BINARY_DIR}/tmsConfig.cmake" "${PROJECT_BINARY_DIR}/tmsConfigVersion.cmake"
        DESTINATION "${TMS_INSTALL_CMAKEDIR}" COMPONENT tms_development)
