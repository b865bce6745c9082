# tests/app: tms-fire as a user runs it, as a process: killed with SIGKILL at random (seeded) moments and
# resumed to the same bits, stopped by SIGTERM and SIGHUP (fire_kill.cpp), and fed random mutations of
# a valid scenario and particle CSV (fire_fuzz.cpp). The drivers start no threads and spawn tms-fire
# with posix_spawn, so no fork happens after OpenMP threads exist. Each is bounded in runs and time
# (the seed, the count and the time budget are the arguments below).
set(TMS_FIRE_FUZZ_SEED 18 CACHE STRING "seed of the tms-fire fuzz and kill tests")

foreach(_driver fire_kill fire_fuzz)
  add_executable(tms_${_driver} ${_driver}.cpp)
  target_link_libraries(tms_${_driver} PRIVATE tms::tms)
  tms_target_warnings(tms_${_driver})
endforeach()

# Registered once tms-fire's target exists (examples/ is configured after tests/).
function(tms_add_fire_process_tests)
  if(TARGET tms_example_fast_firing)
    set(_fire tms_example_fast_firing)
  elseif(TARGET tms_example_fast_firing_cuda)
    set(_fire tms_example_fast_firing_cuda)
  else()
    message(STATUS "tms-fire is not built: the kill and fuzz tests are skipped")
    return()
  endif()
  set(_work "${PROJECT_BINARY_DIR}/tests/app")
  add_test(NAME tms_fire_kill
           COMMAND tms_fire_kill $<TARGET_FILE:${_fire}> "${_work}/kill" ${TMS_FIRE_FUZZ_SEED} 5)
  add_test(NAME tms_fire_fuzz
           COMMAND tms_fire_fuzz $<TARGET_FILE:${_fire}> "${_work}/fuzz" ${TMS_FIRE_FUZZ_SEED} 300 90)
  set_tests_properties(tms_fire_kill tms_fire_fuzz PROPERTIES LABELS app PROCESSORS 1 ENVIRONMENT "OMP_NUM_THREADS=1")
  set_tests_properties(tms_fire_kill PROPERTIES TIMEOUT 300)
  set_tests_properties(tms_fire_fuzz PROPERTIES TIMEOUT 300)
endfunction()
cmake_language(DEFER DIRECTORY "${PROJECT_SOURCE_DIR}" CALL tms_add_fire_process_tests)

# scripts/calibrate recovers a known f* from a curve tms-fire made (calibrate_recovers.cmake; issue 20): about
# a dozen 30 s scaled-down firings, one thread each.
function(tms_add_calibrate_test)
  find_package(Python3 COMPONENTS Interpreter)
  if(NOT TARGET tms_example_fast_firing OR NOT Python3_Interpreter_FOUND)
    message(STATUS "tms-fire (host) or python3 missing: the calibration test is skipped")
    return()
  endif()
  add_test(NAME tms_calibrate_recovers
           COMMAND "${CMAKE_COMMAND}" "-DPYTHON=${Python3_EXECUTABLE}"
                   "-DCALIBRATE=${PROJECT_SOURCE_DIR}/scripts/calibrate"
                   "-DTMS_FIRE=$<TARGET_FILE:tms_example_fast_firing>"
                   "-DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/instant_1050C_small.toml"
                   "-DWORK=${PROJECT_BINARY_DIR}/tests/app/calibrate"
                   -P "${CMAKE_CURRENT_FUNCTION_LIST_DIR}/calibrate_recovers.cmake")
  set_tests_properties(tms_calibrate_recovers PROPERTIES LABELS app PROCESSORS 1 TIMEOUT 600
                       ENVIRONMENT "OMP_NUM_THREADS=1")
endfunction()
cmake_language(DEFER DIRECTORY "${PROJECT_SOURCE_DIR}" CALL tms_add_calibrate_test)
