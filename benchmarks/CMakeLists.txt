# benchmarks: one Google Benchmark executable per backend. Each driver includes a generated header that
# includes every benchmarks/cases/*.hpp; a case registers its benchmarks for TMS_BENCH_BACKEND (the
# backend type of that driver), reads the packed beds with <tms/benchmark/packed_bed.hpp> and times
# with <tms/benchmark/timing.hpp>: the installed helpers (tms::benchmark) that users time their own
# laws with.
if(NOT TARGET tms::benchmark)  # made by the top-level CMakeLists.txt where Google Benchmark is found
  message(WARNING "Google Benchmark not found (Debian: libbenchmark-dev; scripts/install-deps installs "
                  "it): the benchmarks and tms::benchmark are not built")
  return()
endif()

set(TMS_BENCH_GENERATED_DIR "${CMAKE_CURRENT_BINARY_DIR}/generated")
tms_case_list("${TMS_BENCH_GENERATED_DIR}/tms_bench_cases.hpp" "${CMAKE_CURRENT_SOURCE_DIR}/cases")

# tms_add_bench_driver(<target> <source> <backend targets>...)
function(tms_add_bench_driver target source)
  add_executable(${target} ${source})
  target_include_directories(${target} PRIVATE "${TMS_BENCH_GENERATED_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(${target} PRIVATE ${ARGN} tms::benchmark)
  target_compile_definitions(${target} PRIVATE "TMS_SHARED_DATA_DIR=\"${TMS_SHARED_DATA_DIR}\"")
  # Benchmarks are measured at -O3 whatever the build type (Release already is).
  target_compile_options(${target} PRIVATE
    $<$<AND:$<COMPILE_LANGUAGE:CXX>,$<CXX_COMPILER_ID:GNU,Clang>>:-O3>
    $<$<COMPILE_LANGUAGE:CUDA>:-O3>)
  tms_target_warnings(${target})
endfunction()

tms_add_bench_driver(tms_bench_openmp driver_openmp.cpp tms::openmp)
if(TARGET tms::mpi)  # the distributed step's strong scaling, run under mpiexec (benchmarks/mpi)
  tms_add_bench_driver(tms_bench_mpi mpi/bench_distributed.cpp tms::mpi tms::openmp)
endif()
if(TARGET tms::cuda)
  tms_add_bench_driver(tms_bench_cuda driver_cuda.cu tms::cuda tms::openmp)  # cases may compare with the host
endif()

if(TMS_BUILD_TESTS)
  # Cheap checks that run with the tests: the packed-bed reader (tms/benchmark/packed_bed.hpp), and
  # that the benchmarks register.
  find_package(doctest QUIET)
  if(doctest_FOUND)
    add_executable(tms_packed_bed_check driver_packed_bed_check.cpp)
    target_link_libraries(tms_packed_bed_check PRIVATE tms::tms doctest::doctest)
    target_compile_definitions(tms_packed_bed_check PRIVATE "TMS_SHARED_DATA_DIR=\"${TMS_SHARED_DATA_DIR}\"")
    tms_target_warnings(tms_packed_bed_check)
    add_test(NAME tms_packed_bed_check COMMAND tms_packed_bed_check)
    set_tests_properties(tms_packed_bed_check PROPERTIES LABELS bench)
  endif()
  add_test(NAME tms_bench_openmp_list COMMAND tms_bench_openmp --benchmark_list_tests=true)
  set_tests_properties(tms_bench_openmp_list PROPERTIES LABELS bench)
endif()
