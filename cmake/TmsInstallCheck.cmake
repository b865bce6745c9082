# Run by ctest (test tms_install_consumer): installs this build into a fresh prefix, then configures,
# builds and runs tests/install as an outside project would, with only that prefix to find tms in.
# Inputs (-D): TMS_BUILD_DIR, TMS_CONSUMER_SOURCE_DIR, TMS_WORK_DIR, TMS_CONFIG, TMS_GENERATOR,
# TMS_CXX_COMPILER, TMS_CXX_LAUNCHER (may be empty).
foreach(_var TMS_BUILD_DIR TMS_CONSUMER_SOURCE_DIR TMS_WORK_DIR TMS_GENERATOR TMS_CXX_COMPILER)
  if(NOT DEFINED ${_var} OR "${${_var}}" STREQUAL "")
    message(FATAL_ERROR "TmsInstallCheck.cmake: -D${_var}=... is required")
  endif()
endforeach()
if(NOT TMS_CONFIG)
  set(TMS_CONFIG Release)
endif()

set(_prefix "${TMS_WORK_DIR}/prefix")
set(_build "${TMS_WORK_DIR}/build")
file(REMOVE_RECURSE "${_prefix}" "${_build}")

function(tms_step what)
  message(STATUS "install check: ${what}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _out)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "install check: ${what} failed (${_rc}):\n${_out}")
  endif()
  set(_tms_step_output "${_out}" PARENT_SCOPE)
endfunction()

tms_step("install into ${_prefix}"
  "${CMAKE_COMMAND}" --install "${TMS_BUILD_DIR}" --prefix "${_prefix}" --config "${TMS_CONFIG}"
  --component tms_development)

set(_launcher "")
if(TMS_CXX_LAUNCHER)
  set(_launcher "-DCMAKE_CXX_COMPILER_LAUNCHER=${TMS_CXX_LAUNCHER}")
endif()
tms_step("configure the consumer"
  "${CMAKE_COMMAND}" -S "${TMS_CONSUMER_SOURCE_DIR}" -B "${_build}" -G "${TMS_GENERATOR}"
  "-DCMAKE_BUILD_TYPE=${TMS_CONFIG}" "-DCMAKE_CXX_COMPILER=${TMS_CXX_COMPILER}" ${_launcher}
  "-DCMAKE_PREFIX_PATH=${_prefix}" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
tms_step("build the consumer" "${CMAKE_COMMAND}" --build "${_build}" --config "${TMS_CONFIG}")

find_program(_exe tms_consumer PATHS "${_build}" "${_build}/${TMS_CONFIG}" NO_DEFAULT_PATH NO_CACHE)
if(NOT _exe)
  message(FATAL_ERROR "install check: the consumer built no executable tms_consumer under ${_build}")
endif()
tms_step("run ${_exe}" "${_exe}")
message(STATUS "install check: the consumer printed: ${_tms_step_output}")
if(NOT _tms_step_output MATCHES "two-sphere collision")
  message(FATAL_ERROR "install check: expected a line with 'two-sphere collision', got:\n${_tms_step_output}")
endif()
