# examples: every folder examples/<name>/ with a main.cpp becomes build/bin/tms-<name> ('_' -> '-'),
# built from all of that folder's .cpp files and linked to tms::openmp. examples/fast_firing/ is the
# application tms-fire; it alone needs toml++, CLI11 and fmt, and is skipped with a warning without them.
# In a CUDA build (TMS_ENABLE_CUDA) tms-fire is instead tms_example_fast_firing_cuda: the same .cpp
# files (host compiler, toml++) plus run_cuda.cu (nvcc, the CUDA path), with TMS_FIRE_WITH_CUDA, so
# that one binary has --backend openmp and --backend cuda; tms_cuda_binaries builds it too. With
# TMS_ENABLE_MPI (the mpi preset; AUTO in the cuda preset) tms-fire links tms::mpi and runs under mpirun
# (TMS_FIRE_WITH_MPI), with --backend cuda too in a CUDA build (one GPU per rank).
file(GLOB _tms_example_mains CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*/main.cpp")
list(SORT _tms_example_mains)

# `cmake --build --preset default` builds only this: the examples, not the tests.
add_custom_target(tms_examples)

function(tms_add_to_cuda_binaries target)
  if(TARGET tms_cuda_binaries)
    add_dependencies(tms_cuda_binaries ${target})
  endif()
endfunction()

function(tms_find_fire_dependencies out_var)
  set(_missing "")
  find_package(tomlplusplus CONFIG QUIET)
  if(NOT TARGET tomlplusplus::tomlplusplus)
    find_package(PkgConfig QUIET)
    if(PkgConfig_FOUND)
      pkg_check_modules(tomlplusplus QUIET IMPORTED_TARGET GLOBAL tomlplusplus)
      if(TARGET PkgConfig::tomlplusplus)
        add_library(tomlplusplus::tomlplusplus ALIAS PkgConfig::tomlplusplus)
      endif()
    endif()
  endif()
  if(NOT TARGET tomlplusplus::tomlplusplus)
    list(APPEND _missing "toml++ (libtomlplusplus-dev)")
  endif()
  find_package(CLI11 CONFIG QUIET)
  if(NOT TARGET CLI11::CLI11)
    list(APPEND _missing "CLI11 (libcli11-dev)")
  endif()
  find_package(fmt QUIET)
  if(NOT TARGET fmt::fmt)
    list(APPEND _missing "fmt (libfmt-dev)")
  endif()
  set(${out_var} "${_missing}" PARENT_SCOPE)
endfunction()

foreach(_main IN LISTS _tms_example_mains)
  get_filename_component(_dir "${_main}" DIRECTORY)
  get_filename_component(_name "${_dir}" NAME)
  if(_name STREQUAL "fast_firing")
    set(_program tms-fire)
  else()
    string(REPLACE "_" "-" _program "tms-${_name}")
  endif()
  set(_target tms_example_${_name})

  if(_name STREQUAL "fast_firing")
    tms_find_fire_dependencies(_missing)
    if(_missing)
      list(JOIN _missing ", " _missing)
      message(WARNING "${_program} is not built: missing ${_missing} (scripts/install-deps installs them)")
      continue()
    endif()
  endif()

  file(GLOB _sources CONFIGURE_DEPENDS "${_dir}/*.cpp")
  if(_name STREQUAL "fast_firing" AND TMS_ENABLE_CUDA AND CMAKE_CUDA_COMPILER AND TARGET tms::cuda)
    # toml++ stays in the host compiler's translation units: nvcc compiles only run_cuda.cu.
    set(_target tms_example_fast_firing_cuda)
    add_executable(${_target} ${_sources} "${_dir}/run_cuda.cu")
    target_link_libraries(${_target} PRIVATE tms::cuda)
    target_compile_definitions(${_target} PRIVATE TMS_FIRE_WITH_CUDA)
    # tms_cuda_binaries is made after this folder (top-level CMakeLists.txt): join it at the end (EVAL:
    # a deferred call's arguments are otherwise expanded only when it runs).
    cmake_language(EVAL CODE
      "cmake_language(DEFER DIRECTORY \"${PROJECT_SOURCE_DIR}\" CALL tms_add_to_cuda_binaries ${_target})")
  else()
    add_executable(${_target} ${_sources})
  endif()
  set_target_properties(${_target} PROPERTIES OUTPUT_NAME ${_program})
  target_include_directories(${_target} PRIVATE "${_dir}")
  target_link_libraries(${_target} PRIVATE tms::openmp)
  if(_name STREQUAL "fast_firing")
    target_link_libraries(${_target} PRIVATE tomlplusplus::tomlplusplus CLI11::CLI11 fmt::fmt)
    if(TARGET tms::mpi)  # TMS_ENABLE_MPI: under mpirun (fire_mpi.hpp; in a CUDA build on CUDA ranks too)
      target_link_libraries(${_target} PRIVATE tms::mpi)
      target_compile_definitions(${_target} PRIVATE TMS_FIRE_WITH_MPI)
    endif()
    if(TMS_INSTALL)
      install(TARGETS ${_target} RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}" COMPONENT tms_applications)
    endif()
  endif()
  tms_target_warnings(${_target})
  add_dependencies(tms_examples ${_target})
endforeach()
