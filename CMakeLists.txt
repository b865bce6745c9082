# tms: a header-only C++20 DEM library for sintering of powder compacts under heat.
# Targets: tms::tms (the headers), tms::openmp (host backend), tms::cuda (CUDA/Thrust backend, with
# TMS_ENABLE_CUDA), tms::mpi (the distributed layer over MPI, with TMS_ENABLE_MPI) and tms::cuda_on_cpu (the CUDA backend's source compiled by the host compiler over
# Thrust's OpenMP device system, whenever the CCCL headers are found). Optional components, each made
# only when its dependency is found: tms::benchmark (Google Benchmark) and tms::toml (toml++). The
# library's targets carry usage requirements only: no global flags, no warnings (those are set on our
# own tests and examples).
cmake_minimum_required(VERSION 3.21...3.25)

# The version lives in one place: include/tms/config.hpp.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/include/tms/config.hpp" _tms_version_lines
     REGEX "^#define TMS_VERSION_(MAJOR|MINOR|PATCH) [0-9]+$")
foreach(_part MAJOR MINOR PATCH)
  string(REGEX REPLACE ".*TMS_VERSION_${_part} ([0-9]+).*" "\\1" _tms_${_part} "${_tms_version_lines}")
endforeach()

project(tms
  VERSION ${_tms_MAJOR}.${_tms_MINOR}.${_tms_PATCH}
  DESCRIPTION "Header-only DEM library for sintering of powder compacts under heat"
  LANGUAGES CXX)

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(CMakeDependentOption)

# ---- options ------------------------------------------------------------------------------------
option(TMS_ENABLE_CUDA "Build the CUDA (Thrust) backend target tms::cuda and its tests" OFF)
set(TMS_ENABLE_MPI OFF CACHE STRING
    "Build tms::mpi (tms/distributed/: domain decomposition over MPI) and its tests: ON, OFF, or AUTO (where MPI is found)")
set_property(CACHE TMS_ENABLE_MPI PROPERTY STRINGS ON OFF AUTO)
option(TMS_BUILD_TESTS "Build the doctest suites and header checks" ${PROJECT_IS_TOP_LEVEL})
option(TMS_BUILD_EXAMPLES "Build the example programs (build/bin/tms-*)" ${PROJECT_IS_TOP_LEVEL})
option(TMS_BUILD_BENCHMARKS "Build the Google Benchmark drivers" ${PROJECT_IS_TOP_LEVEL})
option(TMS_INSTALL "Generate the install and export rules" ON)
option(TMS_USE_CCACHE "Use ccache as compiler launcher when it is found (top-level builds)" ON)
option(TMS_WARNINGS_AS_ERRORS "Turn warnings into errors on tms's own tests and examples" OFF)
set(TMS_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the packed beds (packed-bed-*.txt) read by the benchmarks; TMS_DATA_DIR overrides at run time")

# ---- top-level conveniences (never imposed on a parent project) ---------------------------------
if(PROJECT_IS_TOP_LEVEL)
  get_property(_tms_multi_config GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
  if(NOT _tms_multi_config AND NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (Release, Debug, RelWithDebInfo, MinSizeRel)" FORCE)
  endif()
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
  set(CMAKE_CXX_EXTENSIONS OFF)
  if(TMS_USE_CCACHE)
    find_program(TMS_CCACHE_PROGRAM ccache)
    if(TMS_CCACHE_PROGRAM)
      if(NOT CMAKE_CXX_COMPILER_LAUNCHER)
        set(CMAKE_CXX_COMPILER_LAUNCHER "${TMS_CCACHE_PROGRAM}")
      endif()
      if(NOT CMAKE_CUDA_COMPILER_LAUNCHER)
        set(CMAKE_CUDA_COMPILER_LAUNCHER "${TMS_CCACHE_PROGRAM}")
      endif()
    endif()
  endif()
endif()

if(TMS_ENABLE_CUDA)
  if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
    set(CMAKE_CUDA_ARCHITECTURES 90 CACHE STRING "CUDA architectures (90: H100/H200)")
  endif()
  if(NOT DEFINED CMAKE_CUDA_RUNTIME_LIBRARY)
    # Static cudart: binaries need only the driver on the machine that runs them.
    set(CMAKE_CUDA_RUNTIME_LIBRARY Static CACHE STRING "CUDA runtime library (Static, Shared, None)")
  endif()
  enable_language(CUDA)
  find_package(CUDAToolkit REQUIRED)
endif()

# ---- dependencies -------------------------------------------------------------------------------
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.3 NO_MODULE QUIET)
if(NOT Eigen3_FOUND)
  message(FATAL_ERROR "tms needs Eigen 3.3 or later (Debian: libeigen3-dev; scripts/install-deps installs it)")
endif()

# Thrust/CCCL: from the CUDA toolkit when present (CUDA 13 keeps it in include/cccl).
set(_tms_cccl_hints /usr/local/cuda/include/cccl)
if(DEFINED ENV{CUDA_PATH})
  list(PREPEND _tms_cccl_hints "$ENV{CUDA_PATH}/include/cccl")
endif()
if(CUDAToolkit_INCLUDE_DIRS)
  list(TRANSFORM CUDAToolkit_INCLUDE_DIRS APPEND "/cccl" OUTPUT_VARIABLE _tms_cccl_toolkit)
  list(PREPEND _tms_cccl_hints ${_tms_cccl_toolkit})
endif()
find_path(TMS_CCCL_INCLUDE_DIR NAMES thrust/version.h HINTS ${_tms_cccl_hints} NO_DEFAULT_PATH
          DOC "Folder holding thrust/, cub/ and cuda/ (CCCL)")
cmake_dependent_option(TMS_ENABLE_THRUST_OMP
  "Build tms::cuda_on_cpu (the CUDA backend over Thrust's OpenMP device system) and its tests" ON
  "TMS_CCCL_INCLUDE_DIR" OFF)

# The optional components' dependencies (CMAKE_DISABLE_FIND_PACKAGE_<name>=ON leaves one out).
find_package(benchmark CONFIG QUIET)     # Google Benchmark: tms::benchmark
find_package(tomlplusplus CONFIG QUIET)  # toml++: tms::toml

# ---- library targets ----------------------------------------------------------------------------
add_library(tms INTERFACE)
add_library(tms::tms ALIAS tms)
target_compile_features(tms INTERFACE cxx_std_20)
target_include_directories(tms INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tms INTERFACE Eigen3::Eigen)

add_library(tms_openmp INTERFACE)
add_library(tms::openmp ALIAS tms_openmp)
set_target_properties(tms_openmp PROPERTIES EXPORT_NAME openmp)
target_include_directories(tms_openmp INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/backends/openmp>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tms_openmp INTERFACE tms OpenMP::OpenMP_CXX)
# OpenMP::OpenMP_CXX flags apply to C++ sources only; a .cu file that uses the host backend (the CUDA
# tests compare with it) passes them to nvcc's host compiler.
target_compile_options(tms_openmp INTERFACE
  "$<$<AND:$<COMPILE_LANGUAGE:CUDA>,$<CUDA_COMPILER_ID:NVIDIA>>:-Xcompiler=${OpenMP_CXX_FLAGS}>")
set(_tms_exported tms tms_openmp)

if(TMS_ENABLE_THRUST_OMP)
  add_library(tms_cuda_on_cpu INTERFACE)
  add_library(tms::cuda_on_cpu ALIAS tms_cuda_on_cpu)
  set_target_properties(tms_cuda_on_cpu PROPERTIES EXPORT_NAME cuda_on_cpu)
  target_include_directories(tms_cuda_on_cpu INTERFACE
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/backends/cuda>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_include_directories(tms_cuda_on_cpu SYSTEM INTERFACE "${TMS_CCCL_INCLUDE_DIR}")
  target_compile_definitions(tms_cuda_on_cpu INTERFACE THRUST_DEVICE_SYSTEM=THRUST_DEVICE_SYSTEM_OMP)
  target_link_libraries(tms_cuda_on_cpu INTERFACE tms OpenMP::OpenMP_CXX)
  list(APPEND _tms_exported tms_cuda_on_cpu)
endif()

# Optional components: a header that needs a component's dependency is listed here; it is compiled
# alone against its component's target (tests/headers) and installed only with that component.
set(TMS_BENCHMARK_HEADERS tms/benchmark/timing.hpp)
set(TMS_TOML_HEADERS tms/io/scenario_toml.hpp)
file(GLOB TMS_MPI_HEADERS CONFIGURE_DEPENDS RELATIVE "${PROJECT_SOURCE_DIR}/include"
     "${PROJECT_SOURCE_DIR}/include/tms/distributed/*.hpp")
set(_tms_components "")
if(TARGET benchmark::benchmark)
  add_library(tms_benchmark INTERFACE)  # the timed loops of tms/benchmark/timing.hpp
  add_library(tms::benchmark ALIAS tms_benchmark)
  set_target_properties(tms_benchmark PROPERTIES EXPORT_NAME benchmark)
  target_link_libraries(tms_benchmark INTERFACE tms benchmark::benchmark)
  list(APPEND _tms_components benchmark)
endif()
if(TARGET tomlplusplus::tomlplusplus)
  add_library(tms_toml INTERFACE)  # scenarios read from TOML: tms/io/scenario_toml.hpp
  add_library(tms::toml ALIAS tms_toml)
  set_target_properties(tms_toml PROPERTIES EXPORT_NAME toml)
  target_link_libraries(tms_toml INTERFACE tms tomlplusplus::tomlplusplus)
  list(APPEND _tms_components toml)
endif()

set(_tms_with_mpi OFF)
if(TMS_ENABLE_MPI STREQUAL "AUTO")  # the cuda preset's: the CUDA ranks' build where MPI is installed
  find_package(MPI QUIET COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(_tms_with_mpi ON)
  else()
    message(STATUS "tms: TMS_ENABLE_MPI=AUTO: no MPI found (scripts/install-deps --mpi): tms::mpi is not built")
  endif()
elseif(TMS_ENABLE_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)  # Debian: libopenmpi-dev openmpi-bin (scripts/install-deps --mpi)
  set(_tms_with_mpi ON)
endif()
if(_tms_with_mpi)
  add_library(tms_mpi INTERFACE)  # the distributed layer: tms/distributed/*.hpp
  add_library(tms::mpi ALIAS tms_mpi)
  set_target_properties(tms_mpi PROPERTIES EXPORT_NAME mpi)
  target_link_libraries(tms_mpi INTERFACE tms MPI::MPI_CXX)
  list(APPEND _tms_components mpi)
endif()

if(TMS_ENABLE_CUDA)
  add_library(tms_cuda INTERFACE)
  add_library(tms::cuda ALIAS tms_cuda)
  set_target_properties(tms_cuda PROPERTIES EXPORT_NAME cuda)
  if("cuda_std_20" IN_LIST CMAKE_CUDA_COMPILE_FEATURES)
    target_compile_features(tms_cuda INTERFACE cuda_std_20)
  else()  # CMake 3.25 does not know that nvcc 12+ has C++20
    target_compile_options(tms_cuda INTERFACE $<$<COMPILE_LANGUAGE:CUDA>:-std=c++20>)
  endif()
  target_include_directories(tms_cuda INTERFACE
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/backends/cuda>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  if(TMS_CCCL_INCLUDE_DIR)
    target_include_directories(tms_cuda SYSTEM INTERFACE "${TMS_CCCL_INCLUDE_DIR}")
  endif()
  # TMS_LAMBDA is a __host__ __device__ lambda; constexpr std:: helpers are called from kernels.
  target_compile_options(tms_cuda INTERFACE
    $<$<COMPILE_LANGUAGE:CUDA>:--extended-lambda --expt-relaxed-constexpr>)
  target_link_libraries(tms_cuda INTERFACE tms CUDA::toolkit)
  # Threads per particle in tms::Cuda's default fused pass (backends/cuda/tms/backend/cuda.hpp).
  set(TMS_CUDA_FUSED_LANES 2 CACHE STRING "Threads per particle in tms::Cuda's fused pass: 1, 2, 4, 8, 16 or 32")
  if(NOT TMS_CUDA_FUSED_LANES MATCHES "^(1|2|4|8|16|32)$")
    message(FATAL_ERROR "TMS_CUDA_FUSED_LANES=${TMS_CUDA_FUSED_LANES}: allowed: 1, 2, 4, 8, 16 or 32")
  endif()
  if(NOT TMS_CUDA_FUSED_LANES EQUAL 2)
    target_compile_definitions(tms_cuda INTERFACE TMS_CUDA_FUSED_LANES=${TMS_CUDA_FUSED_LANES})
  endif()
  list(APPEND _tms_exported tms_cuda)
endif()

# ---- install and export -------------------------------------------------------------------------
if(TMS_INSTALL)
  include(TmsInstall)
endif()

# ---- our own programs ---------------------------------------------------------------------------
if(TMS_BUILD_TESTS OR TMS_BUILD_EXAMPLES OR TMS_BUILD_BENCHMARKS)
  include(TmsWarnings)
  include(TmsCaseList)
endif()

if(TMS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TMS_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(TMS_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# Everything the CUDA build produces, in one target (`cmake --build --preset cuda` builds only this).
if(TMS_ENABLE_CUDA)
  add_custom_target(tms_cuda_binaries)
  foreach(_t tms_tests_cuda tms_bench_cuda tms_tests_mpi_cuda)
    if(TARGET ${_t})
      add_dependencies(tms_cuda_binaries ${_t})
    endif()
  endforeach()
endif()

if(PROJECT_IS_TOP_LEVEL)
  list(JOIN _tms_components ", " _tms_components_text)
  if(NOT _tms_components)
    set(_tms_components_text "none (no Google Benchmark, no toml++)")
  endif()
  message(STATUS "tms ${PROJECT_VERSION}: build type ${CMAKE_BUILD_TYPE}; CUDA ${TMS_ENABLE_CUDA}; "
                 "Thrust-OMP ${TMS_ENABLE_THRUST_OMP}; MPI ${_tms_with_mpi}; tests ${TMS_BUILD_TESTS}; "
                 "examples ${TMS_BUILD_EXAMPLES}; benchmarks ${TMS_BUILD_BENCHMARKS}; "
                 "optional components: ${_tms_components_text}")
endif()
