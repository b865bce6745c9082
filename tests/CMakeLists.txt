# tests: one doctest executable per backend. Each driver includes a generated header that includes
# every tests/cases/*.hpp, so a case is written once and runs on every backend of the build
# (TEST_CASE_TEMPLATE over TMS_TEST_BACKENDS). Plus: every public header compiled alone
# (tests/headers), a consumer project built against the installed package (tests/install), and the
# programs shown in the README and in doc comments checked against the files that are built.
find_package(doctest QUIET)
if(NOT doctest_FOUND)
  message(FATAL_ERROR "tms tests need doctest (Debian: doctest-dev; scripts/install-deps installs it), "
                      "or configure with -DTMS_BUILD_TESTS=OFF")
endif()

set(TMS_TEST_GENERATED_DIR "${CMAKE_CURRENT_BINARY_DIR}/generated")
tms_case_list("${TMS_TEST_GENERATED_DIR}/tms_test_cases.hpp" "${CMAKE_CURRENT_SOURCE_DIR}/cases")

# Tests use 2 OpenMP threads (CI has 2 cores): results do not depend on the machine, and a driver
# claims both cores (PROCESSORS 2) so two drivers never spin against each other under ctest -j2.
set(TMS_TEST_THREADS 2 CACHE STRING "OMP_NUM_THREADS for the host test drivers")

# tms_add_test_driver(<target> <source> <ctest label> <backend targets>...)
function(tms_add_test_driver target source label)
  add_executable(${target} ${source})
  target_include_directories(${target} PRIVATE "${TMS_TEST_GENERATED_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(${target} PRIVATE ${ARGN} doctest::doctest)
  tms_target_warnings(${target})
  add_test(NAME ${target} COMMAND ${target})
  set_tests_properties(${target} PROPERTIES LABELS "${label}")
  if(NOT label STREQUAL "cuda")
    set_tests_properties(${target} PROPERTIES PROCESSORS ${TMS_TEST_THREADS}
                         ENVIRONMENT "OMP_NUM_THREADS=${TMS_TEST_THREADS}")
  endif()
endfunction()

# The CUDA-path drivers link the OpenMP backend too: cases compare each backend with the host one.
tms_add_test_driver(tms_tests_openmp driver_openmp.cpp openmp tms::openmp)
if(TARGET tms::cuda_on_cpu)
  tms_add_test_driver(tms_tests_thrust_omp driver_thrust_omp.cpp thrust_omp tms::cuda_on_cpu tms::openmp)
endif()
if(TARGET tms::cuda)
  # Registered for GPU machines; CI (no GPU) only compiles it.
  tms_add_test_driver(tms_tests_cuda driver_cuda.cu cuda tms::cuda tms::openmp)
endif()

add_subdirectory(headers)

# The distributed layer under mpiexec with 1 to 4 ranks (TMS_ENABLE_MPI=ON).
if(TARGET tms::mpi)
  add_subdirectory(mpi)
endif()

# tms-fire as a process: SIGKILL/SIGTERM/SIGHUP and resume, fuzzed input (tests/app/CMakeLists.txt).
add_subdirectory(app)

# The installed package, used as an outside project would: find_package(tms) + tms::openmp, and the
# optional components this build has (tms::benchmark, tms::toml), each asked for by COMPONENTS.
if(TMS_INSTALL)
  set(_tms_consumer_components "")
  foreach(_component benchmark toml)
    if(TARGET tms::${_component})
      list(APPEND _tms_consumer_components ${_component})
    endif()
  endforeach()
  list(JOIN _tms_consumer_components "," _tms_consumer_components)
  add_test(NAME tms_install_consumer
    COMMAND "${CMAKE_COMMAND}"
      "-DTMS_BUILD_DIR=${PROJECT_BINARY_DIR}"
      "-DTMS_CONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install"
      "-DTMS_EXAMPLE_SOURCE_DIR=${PROJECT_SOURCE_DIR}/examples/custom_model"
      "-DTMS_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-check"
      "-DTMS_CONFIG=$<CONFIG>"
      "-DTMS_GENERATOR=${CMAKE_GENERATOR}"
      "-DTMS_CXX_COMPILER=${CMAKE_CXX_COMPILER}"
      "-DTMS_CXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
      "-DTMS_COMPONENTS=${_tms_consumer_components}"
      -P "${PROJECT_SOURCE_DIR}/cmake/TmsInstallCheck.cmake")
  set_tests_properties(tms_install_consumer PROPERTIES LABELS install PROCESSORS ${TMS_TEST_THREADS})
  if(TARGET tms::mpi)  # the component mpi alone, in the MPI workflow (label mpi)
    add_test(NAME tms_install_consumer_mpi
      COMMAND "${CMAKE_COMMAND}"
        "-DTMS_BUILD_DIR=${PROJECT_BINARY_DIR}"
        "-DTMS_CONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install"
        "-DTMS_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-check-mpi"
        "-DTMS_CONFIG=$<CONFIG>"
        "-DTMS_GENERATOR=${CMAKE_GENERATOR}"
        "-DTMS_CXX_COMPILER=${CMAKE_CXX_COMPILER}"
        "-DTMS_CXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
        "-DTMS_COMPONENTS=mpi"
        -P "${PROJECT_SOURCE_DIR}/cmake/TmsInstallCheck.cmake")
    set_tests_properties(tms_install_consumer_mpi PROPERTIES LABELS "install;mpi" PROCESSORS 2
                         ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endif()
endif()

# Programs shown in the docs are the files that are built and run, byte for byte.
# tms_add_doc_snippet_test(<name> <document> <marker> <program> [comment])
function(tms_add_doc_snippet_test name doc marker program)
  set(_style markdown)
  if(ARGC GREATER 4)
    set(_style ${ARGV4})
  endif()
  add_test(NAME tms_doc_snippet_${name}
    COMMAND "${CMAKE_COMMAND}" "-DTMS_DOC=${PROJECT_SOURCE_DIR}/${doc}" "-DTMS_MARKER=${marker}"
      "-DTMS_FILE=${PROJECT_SOURCE_DIR}/${program}" "-DTMS_STYLE=${_style}"
      "-DTMS_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}" -P "${PROJECT_SOURCE_DIR}/cmake/TmsDocSnippetCheck.cmake")
  set_tests_properties(tms_doc_snippet_${name} PROPERTIES LABELS docs)
endfunction()
tms_add_doc_snippet_test(readme_library README.md "## Using the library" examples/library_snippet/main.cpp)
tms_add_doc_snippet_test(readme_benchmark README.md "### Timing a law of your own" tests/install/bench_own_law.cpp)
tms_add_doc_snippet_test(timing_header include/tms/benchmark/timing.hpp "A complete program"
                         tests/install/bench_own_law.cpp comment)

# The README's library snippet runs (built as tms-library-snippet by examples/) and prints its result.
if(TMS_BUILD_EXAMPLES)
  add_test(NAME tms_library_snippet COMMAND tms_example_library_snippet)
  set_tests_properties(tms_library_snippet PROPERTIES LABELS docs PROCESSORS ${TMS_TEST_THREADS}
    ENVIRONMENT "OMP_NUM_THREADS=${TMS_TEST_THREADS}"
    PASS_REGULAR_EXPRESSION "particles after [0-9.]+ s in the furnace at 1350 °C: mean [0-9]+ °C, outer layer [0-9]+ °C")
endif()
