# Run by ctest (test tms_install_consumer): installs this build into a fresh prefix, then configures,
# builds and runs tests/install as an outside project would, with only that prefix to find tms in:
# tms_consumer (no optional component), and, for each optional component this build has, the program
# that asks for it (tms_consumer_benchmark on a packed bed written here, tms_consumer_toml, tms_consumer_mpi); then, if
# TMS_EXAMPLE_SOURCE_DIR is given, examples/custom_model as a project of its own (a model composed
# outside the library, and its benchmark where the component benchmark is there).
# Inputs (-D): TMS_BUILD_DIR, TMS_CONSUMER_SOURCE_DIR, TMS_WORK_DIR, TMS_CONFIG, TMS_GENERATOR,
# TMS_CXX_COMPILER, TMS_CXX_LAUNCHER (may be empty), TMS_COMPONENTS (comma-separated: benchmark, toml,
# mpi; may be empty).
cmake_minimum_required(VERSION 3.21)  # script mode: this version's policies (IN_LIST)
include("${CMAKE_CURRENT_LIST_DIR}/TmsScriptArguments.cmake")
tms_require_arguments(TmsInstallCheck.cmake
  TMS_BUILD_DIR TMS_CONSUMER_SOURCE_DIR TMS_WORK_DIR TMS_GENERATOR TMS_CXX_COMPILER)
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
string(REPLACE "," ";" _components "${TMS_COMPONENTS}")
set(_with "")
foreach(_component IN LISTS _components)
  if(NOT _component MATCHES "^(benchmark|toml|mpi)$")
    message(FATAL_ERROR "install check: TMS_COMPONENTS=${TMS_COMPONENTS}: allowed: benchmark, toml, mpi")
  endif()
  string(TOUPPER "${_component}" _upper)
  list(APPEND _with "-DTMS_CONSUMER_WITH_${_upper}=ON")
endforeach()
tms_step("configure the consumer (optional components: ${TMS_COMPONENTS})"
  "${CMAKE_COMMAND}" -S "${TMS_CONSUMER_SOURCE_DIR}" -B "${_build}" -G "${TMS_GENERATOR}"
  "-DCMAKE_BUILD_TYPE=${TMS_CONFIG}" "-DCMAKE_CXX_COMPILER=${TMS_CXX_COMPILER}" ${_launcher} ${_with}
  "-DCMAKE_PREFIX_PATH=${_prefix}" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
set(_jobs 2)  # this check runs beside other tests: at most two compilers at once, unless told otherwise
if(DEFINED ENV{CMAKE_BUILD_PARALLEL_LEVEL})
  set(_jobs "$ENV{CMAKE_BUILD_PARALLEL_LEVEL}")
endif()
tms_step("build the consumer" "${CMAKE_COMMAND}" --build "${_build}" --config "${TMS_CONFIG}" --parallel ${_jobs})

# tms_run(<program> <expected regex> [arguments...]): runs a program the consumer built, from its
# build folder, and checks what it printed.
function(tms_run program expected)
  find_program(_exe ${program} PATHS "${_build}" "${_build}/${TMS_CONFIG}" NO_DEFAULT_PATH NO_CACHE)
  if(NOT _exe)
    message(FATAL_ERROR "install check: the consumer built no executable ${program} under ${_build}")
  endif()
  message(STATUS "install check: run ${_exe} ${ARGN}")
  execute_process(COMMAND "${_exe}" ${ARGN} WORKING_DIRECTORY "${_build}" RESULT_VARIABLE _rc
                  OUTPUT_VARIABLE _out ERROR_VARIABLE _out)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "install check: ${program} failed (${_rc}):\n${_out}")
  endif()
  message(STATUS "install check: ${program} printed: ${_out}")
  if(NOT _out MATCHES "${expected}")
    message(FATAL_ERROR "install check: expected ${program} to print '${expected}', got:\n${_out}")
  endif()
endfunction()

tms_run(tms_consumer "two-sphere collision")

if("benchmark" IN_LIST _components)
  # The shared beds are not part of a clone: a simple cubic lattice of 20000 spheres of R = 1e-7 m,
  # spacing 1.99 R (neighbours overlap by 0.5 % of the diameter), in the packed-bed format.
  set(_beds "${TMS_WORK_DIR}/beds")
  file(MAKE_DIRECTORY "${_beds}")
  set(_lines "# a 28 x 28 x 26 simple cubic lattice (20000 of its 20384 sites), id x y z r in metres\n")
  set(_id 0)
  foreach(_k RANGE 25)
    foreach(_j RANGE 27)
      foreach(_i RANGE 27)
        if(_id LESS 20000)
          math(EXPR _x "${_i} * 199")
          math(EXPR _y "${_j} * 199")
          math(EXPR _z "${_k} * 199")
          string(APPEND _lines "${_id} ${_x}e-9 ${_y}e-9 ${_z}e-9 1e-7\n")
          math(EXPR _id "${_id} + 1")
        endif()
      endforeach()
    endforeach()
  endforeach()
  file(WRITE "${_beds}/packed-bed-20k.txt" "${_lines}")
  set(ENV{TMS_DATA_DIR} "${_beds}")
  set(ENV{OMP_NUM_THREADS} 2)
  tms_run(tms_consumer_benchmark "BM_MechanicsStep_LinearSpring.*particle_steps_per_s=" --benchmark_min_time=0.05)
endif()
if("toml" IN_LIST _components)
  tms_run(tms_consumer_toml "read back.*refused with the key named")
endif()
if("mpi" IN_LIST _components)  # one rank, started without mpiexec (MPI's singleton start)
  set(ENV{OMP_NUM_THREADS} 1)
  tms_run(tms_consumer_mpi "distributed two-sphere collision on 1 rank.*the same bits as")
endif()

# examples/custom_model, configured and built as its own project against the same prefix.
if(TMS_EXAMPLE_SOURCE_DIR)
  set(_build "${TMS_WORK_DIR}/custom_model")
  file(REMOVE_RECURSE "${_build}")
  tms_step("configure examples/custom_model"
    "${CMAKE_COMMAND}" -S "${TMS_EXAMPLE_SOURCE_DIR}" -B "${_build}" -G "${TMS_GENERATOR}"
    "-DCMAKE_BUILD_TYPE=${TMS_CONFIG}" "-DCMAKE_CXX_COMPILER=${TMS_CXX_COMPILER}" ${_launcher}
    "-DCMAKE_PREFIX_PATH=${_prefix}" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
  tms_step("build examples/custom_model" "${CMAKE_COMMAND}" --build "${_build}" --config "${TMS_CONFIG}" --parallel ${_jobs})
  set(ENV{OMP_NUM_THREADS} 2)
  tms_run(tms_custom_model "custom model:.*closed form")
  if("benchmark" IN_LIST _components)
    tms_run(tms_custom_model_bench "BM_Step_CapillaryBridge.*particle_steps_per_s=" --benchmark_min_time=0.05)
  endif()
endif()
