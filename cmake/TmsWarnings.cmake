# tms_target_warnings(<target>): warnings for tms's own tests, examples and benchmarks only (never on
# the library targets, so a project that uses tms keeps its own flags).
function(tms_target_warnings target)
  set(_cxx -Wall -Wextra -Wpedantic -Wnon-virtual-dtor -Woverloaded-virtual)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    # GCC 12 at -O3 reports -Wrestrict inside libstdc++'s std::string operator+ (GCC bug 105329).
    list(APPEND _cxx -Wno-restrict)
    set(_cuda_host ",-Wno-restrict")
  endif()
  if(TMS_WARNINGS_AS_ERRORS)
    list(APPEND _cxx -Werror)
  endif()
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:${_cxx}>)
  endif()
  if(CMAKE_CUDA_COMPILER_ID STREQUAL "NVIDIA")
    # Host-compiler warnings only: nvcc's own front-end warnings in Thrust/CUB are not ours to fix.
    target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:-Xcompiler=-Wall,-Wextra${_cuda_host}>)
    if(TMS_WARNINGS_AS_ERRORS)
      target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:-Werror=all-warnings>)
    endif()
  endif()
endfunction()
