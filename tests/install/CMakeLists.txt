# A tiny outside project: what a user writes to use an installed tms. Built and run by the ctest test
# tms_install_consumer (cmake/TmsInstallCheck.cmake) against a fresh install prefix.
#   tms_consumer            find_package(tms COMPONENTS openmp): two spheres collide;
#   tms_consumer_benchmark  with COMPONENTS benchmark: bench_own_law.cpp, the README's benchmark of a
#                           law of one's own on a shared packed bed (tms::benchmark, Google Benchmark);
#   tms_consumer_toml       with COMPONENTS toml: a scenario read from TOML (tms::toml, toml++);
#   tms_consumer_mpi        with COMPONENTS mpi: distributed.cpp, a DistributedSimulation against a plain
#                           Simulation (tms::mpi, MPI).
cmake_minimum_required(VERSION 3.21)
project(tms_consumer LANGUAGES CXX)

option(TMS_CONSUMER_WITH_BENCHMARK "Also build the program that needs the component benchmark" OFF)
option(TMS_CONSUMER_WITH_TOML "Also build the program that needs the component toml" OFF)
option(TMS_CONSUMER_WITH_MPI "Also build the program that needs the component mpi" OFF)

find_package(tms 0.1 REQUIRED COMPONENTS openmp)

# Without COMPONENTS, tms looks for no optional dependency and makes no optional target.
foreach(_target benchmark::benchmark tomlplusplus::tomlplusplus tms::benchmark tms::toml tms::mpi MPI::MPI_CXX)
  if(TARGET ${_target})
    message(FATAL_ERROR "find_package(tms COMPONENTS openmp) made ${_target}: an optional component was set up unasked")
  endif()
endforeach()

add_executable(tms_consumer main.cpp)
target_link_libraries(tms_consumer PRIVATE tms::openmp)

set(_components "")
if(TMS_CONSUMER_WITH_BENCHMARK)
  list(APPEND _components benchmark)
endif()
if(TMS_CONSUMER_WITH_TOML)
  list(APPEND _components toml)
endif()
if(TMS_CONSUMER_WITH_MPI)
  list(APPEND _components mpi)
endif()
if(_components)
  find_package(tms 0.1 REQUIRED COMPONENTS ${_components})
endif()

if(TMS_CONSUMER_WITH_BENCHMARK)
  add_executable(tms_consumer_benchmark bench_own_law.cpp)
  target_link_libraries(tms_consumer_benchmark PRIVATE tms::openmp tms::benchmark)
endif()
if(TMS_CONSUMER_WITH_TOML)
  add_executable(tms_consumer_toml scenario_toml.cpp)
  target_link_libraries(tms_consumer_toml PRIVATE tms::toml)
endif()
if(TMS_CONSUMER_WITH_MPI)
  add_executable(tms_consumer_mpi distributed.cpp)
  target_link_libraries(tms_consumer_mpi PRIVATE tms::openmp tms::mpi)
endif()
