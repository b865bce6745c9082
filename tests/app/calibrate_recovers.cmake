# ctest tms_calibrate_recovers (tests/app/CMakeLists.txt): scripts/calibrate recovers a value from a curve that
# tms-fire itself made (docs/calibration.md, "Check"). The 1050 °C scaled-down firing with f* = 0.4 (the
# default is 0.18) to 30 s gives the target (the centre's temperature at 10, 20 and 30 s); the fit of
# heat.resistivity_minimum from [0.1, 1] must come back within its bracket (xtol 0.01 of the range: 0.009)
# plus a margin for the RMS's flatness at the optimum, |f* - 0.4| < 0.015, with an RMS below 1 % of the
# rise. Arguments: -DPYTHON= -DCALIBRATE= -DTMS_FIRE= -DSCENARIO= -DWORK=
cmake_minimum_required(VERSION 3.25)
foreach(_v PYTHON CALIBRATE TMS_FIRE SCENARIO WORK)
  if(NOT DEFINED ${_v})
    message(FATAL_ERROR "calibrate_recovers.cmake: -D${_v}= is required")
  endif()
endforeach()
set(_known 0.4)
set(_short --set time.end_time=30 --set output.vtu_interval=0 --set output.checkpoint_interval=0 --set output.plots=false)
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

execute_process(COMMAND "${TMS_FIRE}" "${SCENARIO}" -o "${WORK}/known" -q -j 1 --set heat.resistivity_minimum=${_known} ${_short}
                RESULT_VARIABLE _rc ERROR_VARIABLE _err)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "tms-fire (the known run) failed with ${_rc}: ${_err}")
endif()
execute_process(COMMAND "${PYTHON}" "${CALIBRATE}" extract "${WORK}/known/series.csv" centre_K 10,20,30
                OUTPUT_FILE "${WORK}/target.csv" RESULT_VARIABLE _rc ERROR_VARIABLE _err)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "scripts/calibrate extract failed with ${_rc}: ${_err}")
endif()
execute_process(COMMAND "${PYTHON}" "${CALIBRATE}" fit "${WORK}/fit" --target "${WORK}/target.csv" --scenario "${SCENARIO}"
                        --param heat.resistivity_minimum=0.1:1 --xtol 0.01 --threads 1 --tms-fire "${TMS_FIRE}"
                        --quiet
                RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "scripts/calibrate fit failed with ${_rc}: ${_out} ${_err}")
endif()

file(READ "${WORK}/fit/calibration.json" _json)
string(JSON _fitted GET "${_json}" best values 0)
string(JSON _rms GET "${_json}" rms)
string(JSON _runs GET "${_json}" runs)
execute_process(COMMAND "${PYTHON}" -c
  "import sys; f, r = float(sys.argv[1]), float(sys.argv[2]); \
v = [float(l.split(',')[1]) for l in open(sys.argv[3]).read().split()[1:]]; rise = max(v) - min(v); \
print(f'fitted f* = {f:.6g} (known ${_known}), RMS {r:.4g} K over the target range {rise:.4g} K'); \
sys.exit(0 if abs(f - ${_known}) < 0.015 and r < 0.01 * rise else 1)"
  ${_fitted} ${_rms} "${WORK}/target.csv"
  RESULT_VARIABLE _rc OUTPUT_VARIABLE _msg)
string(STRIP "${_msg}" _msg)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "calibration did not recover f* = ${_known}: ${_msg} after ${_runs} runs (${WORK}/fit/result.txt)")
endif()
message(STATUS "${_msg}, ${_runs} runs")
