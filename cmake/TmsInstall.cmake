# Install rules: the headers (include/ and each backend's include tree land in one include folder),
# the exported targets tms::tms, tms::openmp, tms::cuda_on_cpu and tms::cuda (those that were
# configured), the optional components tms::benchmark, tms::toml and tms::mpi (where their dependency was found:
# each in an export file of its own, with its headers), and tmsConfig.cmake + tmsConfigVersion.cmake
# for find_package(tms).
include(CMakePackageConfigHelpers)

set(TMS_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/tms" CACHE STRING
    "Where tmsConfig.cmake is installed, relative to the prefix")

# A component's headers are left out of the include tree and installed with the component.
set(_tms_header_patterns FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h" PATTERN "*.cuh" PATTERN "*.inl")
set(_tms_component_excludes "")
foreach(_header IN LISTS TMS_BENCHMARK_HEADERS TMS_TOML_HEADERS TMS_MPI_HEADERS)
  string(REGEX REPLACE "([.+])" "\\\\\\1" _escaped "${_header}")
  list(APPEND _tms_component_excludes REGEX "/include/${_escaped}$" EXCLUDE)
endforeach()
install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
        COMPONENT tms_development ${_tms_header_patterns} ${_tms_component_excludes})
install(DIRECTORY "${PROJECT_SOURCE_DIR}/backends/openmp/" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
        COMPONENT tms_development ${_tms_header_patterns})
if(TARGET tms_cuda OR TARGET tms_cuda_on_cpu)
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/backends/cuda/" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
          COMPONENT tms_development ${_tms_header_patterns})
endif()

install(TARGETS ${_tms_exported} EXPORT tmsTargets)
install(EXPORT tmsTargets NAMESPACE tms:: DESTINATION "${TMS_INSTALL_CMAKEDIR}"
        COMPONENT tms_development)

# tms_install_component(<name> <export file stem> <headers>...): target tms_<name>, exported as
# tms::<name> in <stem>.cmake (read by tmsConfig.cmake only when the component is asked for).
function(tms_install_component name stem)
  install(TARGETS tms_${name} EXPORT ${stem})
  install(EXPORT ${stem} NAMESPACE tms:: DESTINATION "${TMS_INSTALL_CMAKEDIR}" COMPONENT tms_development)
  foreach(_header IN LISTS ARGN)
    get_filename_component(_dir "${_header}" DIRECTORY)
    install(FILES "${PROJECT_SOURCE_DIR}/include/${_header}" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/${_dir}"
            COMPONENT tms_development)
  endforeach()
endfunction()

# What tmsConfig.cmake must find again for the targets that were exported.
set(TMS_CONFIG_HAS_CUDA OFF)
if(TARGET tms_cuda)
  set(TMS_CONFIG_HAS_CUDA ON)
endif()
set(TMS_CONFIG_HAS_BENCHMARK OFF)
if(TARGET tms_benchmark)
  set(TMS_CONFIG_HAS_BENCHMARK ON)
  tms_install_component(benchmark tmsBenchmarkTargets ${TMS_BENCHMARK_HEADERS})
endif()
set(TMS_CONFIG_HAS_TOML OFF)
if(TARGET tms_toml)
  set(TMS_CONFIG_HAS_TOML ON)
  tms_install_component(toml tmsTomlTargets ${TMS_TOML_HEADERS})
endif()
set(TMS_CONFIG_HAS_MPI OFF)
if(TARGET tms_mpi)
  set(TMS_CONFIG_HAS_MPI ON)
  tms_install_component(mpi tmsMpiTargets ${TMS_MPI_HEADERS})
endif()
configure_package_config_file("${CMAKE_CURRENT_LIST_DIR}/tmsConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/tmsConfig.cmake" INSTALL_DESTINATION "${TMS_INSTALL_CMAKEDIR}")
# 0.x: a minor version may break the interface, so only the same minor version is compatible.
write_basic_package_version_file("${PROJECT_BINARY_DIR}/tmsConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES "${PROJECT_BINARY_DIR}/tmsConfig.cmake" "${PROJECT_BINARY_DIR}/tmsConfigVersion.cmake"
        DESTINATION "${TMS_INSTALL_CMAKEDIR}" COMPONENT tms_development)
