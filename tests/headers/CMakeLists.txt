# Every public header compiles alone: one generated translation unit per header, each including its
# header twice (the second include checks the guard), collected in OBJECT libraries that are part of
# the test build. include/tms/** is compiled against tms::tms alone (no backend leaks into it), except
# the headers of an optional component (TMS_BENCHMARK_HEADERS, TMS_TOML_HEADERS, TMS_MPI_HEADERS in the top-level
# CMakeLists.txt), each compiled against its component's target; each backend's headers against its
# own target; the CUDA backend's under the Thrust OpenMP flags.

# tms_add_header_checks(<target> <root> <link target> [EXCLUDE <header>...] [ONLY <header>...]):
# the headers tms/**/*.hpp under <root> (or only those listed), less those excluded.
function(tms_add_header_checks target root link)
  cmake_parse_arguments(PARSE_ARGV 3 _arg "" "" "EXCLUDE;ONLY")
  if(_arg_ONLY)
    set(_headers ${_arg_ONLY})
  else()
    file(GLOB_RECURSE _headers CONFIGURE_DEPENDS RELATIVE "${root}" "${root}/tms/*.hpp")
  endif()
  if(_arg_EXCLUDE)
    list(REMOVE_ITEM _headers ${_arg_EXCLUDE})
  endif()
  list(SORT _headers)
  set(_sources "")
  foreach(TMS_HEADER IN LISTS _headers)
    if(NOT EXISTS "${root}/${TMS_HEADER}")
      message(FATAL_ERROR "tests/headers: ${root}/${TMS_HEADER} (listed for ${target}) does not exist")
    endif()
    string(MAKE_C_IDENTIFIER "${TMS_HEADER}" _name)
    set(_tu "${CMAKE_CURRENT_BINARY_DIR}/${target}/${_name}.cpp")
    configure_file("${CMAKE_CURRENT_SOURCE_DIR}/header_check.cpp.in" "${_tu}" @ONLY)
    list(APPEND _sources "${_tu}")
  endforeach()
  if(_sources)
    add_library(${target} OBJECT ${_sources})
    target_link_libraries(${target} PRIVATE ${link})
    tms_target_warnings(${target})
  endif()
endfunction()

set(_tms_include "${PROJECT_SOURCE_DIR}/include")
tms_add_header_checks(tms_header_checks_core "${_tms_include}" tms::tms
                      EXCLUDE ${TMS_BENCHMARK_HEADERS} ${TMS_TOML_HEADERS} ${TMS_MPI_HEADERS})
if(TARGET tms::benchmark)
  tms_add_header_checks(tms_header_checks_benchmark "${_tms_include}" tms::benchmark ONLY ${TMS_BENCHMARK_HEADERS})
else()
  message(STATUS "tests/headers: no Google Benchmark: ${TMS_BENCHMARK_HEADERS} not checked")
endif()
if(TARGET tms::toml)
  tms_add_header_checks(tms_header_checks_toml "${_tms_include}" tms::toml ONLY ${TMS_TOML_HEADERS})
else()
  message(STATUS "tests/headers: no toml++: ${TMS_TOML_HEADERS} not checked")
endif()
if(TARGET tms::mpi)
  tms_add_header_checks(tms_header_checks_mpi "${_tms_include}" tms::mpi ONLY ${TMS_MPI_HEADERS})
endif()
tms_add_header_checks(tms_header_checks_openmp "${PROJECT_SOURCE_DIR}/backends/openmp" tms::openmp)
if(TARGET tms::cuda_on_cpu)
  tms_add_header_checks(tms_header_checks_thrust_omp "${PROJECT_SOURCE_DIR}/backends/cuda" tms::cuda_on_cpu)
endif()
