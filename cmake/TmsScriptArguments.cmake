# For tms's `cmake -P` scripts (TmsInstallCheck.cmake, TmsDocSnippetCheck.cmake).
# tms_require_arguments(<script name> <variable>...): stops, naming the script, at the first
# -D<variable>=... that was not given or is empty.
function(tms_require_arguments script)
  foreach(_var IN LISTS ARGN)
    if(NOT DEFINED ${_var} OR "${${_var}}" STREQUAL "")
      message(FATAL_ERROR "${script}: -D${_var}=... is required")
    endif()
  endforeach()
endfunction()
