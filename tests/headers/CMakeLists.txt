# Every public header compiles alone: one generated translation unit per header, each including its
# header twice (the second include checks the guard), collected in OBJECT libraries that are part of
# the test build. include/tms/** is compiled against tms::tms alone (no backend leaks into it), each
# backend's headers against its own target; the CUDA backend's under the Thrust OpenMP flags.
function(tms_add_header_checks target root backend)
  file(GLOB_RECURSE _headers CONFIGURE_DEPENDS RELATIVE "${root}" "${root}/tms/*.hpp")
  list(SORT _headers)
  set(_sources "")
  foreach(TMS_HEADER IN LISTS _headers)
    string(MAKE_C_IDENTIFIER "${TMS_HEADER}" _name)
    set(_tu "${CMAKE_CURRENT_BINARY_DIR}/${target}/${_name}.cpp")
    configure_file("${CMAKE_CURRENT_SOURCE_DIR}/header_check.cpp.in" "${_tu}" @ONLY)
    list(APPEND _sources "${_tu}")
  endforeach()
  if(_sources)
    add_library(${target} OBJECT ${_sources})
    target_link_libraries(${target} PRIVATE ${backend})
    tms_target_warnings(${target})
  endif()
endfunction()

tms_add_header_checks(tms_header_checks_core "${PROJECT_SOURCE_DIR}/include" tms::tms)
tms_add_header_checks(tms_header_checks_openmp "${PROJECT_SOURCE_DIR}/backends/openmp" tms::openmp)
if(TARGET tms::cuda_on_cpu)
  tms_add_header_checks(tms_header_checks_thrust_omp "${PROJECT_SOURCE_DIR}/backends/cuda" tms::cuda_on_cpu)
endif()
