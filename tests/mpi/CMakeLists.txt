# tests/mpi: the distributed layer (tms::mpi) in one doctest program, run by ctest under mpiexec with
# 1, 2, 3 and 4 ranks (oversubscribed on a 2-core machine: one OpenMP thread per rank). Every rank
# compares its results with a plain one-rank Simulation on the same backend, bit for bit. The cases
# (distributed_cases.hpp) run on the OpenMP backend and, with the CCCL headers (tms::cuda_on_cpu), on
# the CUDA backend over Thrust's OpenMP system too; a CUDA build compiles them for the GPU
# (tms_tests_mpi_cuda, test_distributed_cuda.cu: part of tms_cuda_binaries, run by scripts/gpu-mpi run).
add_executable(tms_tests_mpi test_distributed.cpp)
target_include_directories(tms_tests_mpi PRIVATE "${PROJECT_SOURCE_DIR}/tests")
target_link_libraries(tms_tests_mpi PRIVATE tms::mpi tms::openmp doctest::doctest)
if(TARGET tms::cuda_on_cpu)
  target_link_libraries(tms_tests_mpi PRIVATE tms::cuda_on_cpu)
else()
  message(STATUS "tests/mpi: no CCCL headers: the MPI cases run on the OpenMP backend only")
endif()
tms_target_warnings(tms_tests_mpi)
if(TARGET tms::cuda AND CMAKE_CUDA_COMPILER)
  add_executable(tms_tests_mpi_cuda test_distributed_cuda.cu)
  target_include_directories(tms_tests_mpi_cuda PRIVATE "${PROJECT_SOURCE_DIR}/tests")
  target_link_libraries(tms_tests_mpi_cuda PRIVATE tms::mpi tms::cuda tms::openmp doctest::doctest)
  tms_target_warnings(tms_tests_mpi_cuda)
  # For GPU machines (label cuda: the mpi preset's tests never include it): one rank and two sharing the GPUs.
  foreach(_ranks 1 2)
    add_test(NAME tms_tests_mpi_cuda_np${_ranks}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${_ranks} ${MPIEXEC_PREFLAGS}
                     $<TARGET_FILE:tms_tests_mpi_cuda> ${MPIEXEC_POSTFLAGS})
    set_tests_properties(tms_tests_mpi_cuda_np${_ranks} PROPERTIES LABELS cuda TIMEOUT 900
                         ENVIRONMENT "OMPI_MCA_rmaps_base_oversubscribe=1;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endforeach()
endif()

# Open MPI refuses more ranks than cores, and root, unless told (CI runs as root on 2 cores); other
# MPIs ignore these variables.
set(TMS_MPI_TEST_ENVIRONMENT "OMP_NUM_THREADS=1" "OMPI_MCA_rmaps_base_oversubscribe=1" "OMPI_ALLOW_RUN_AS_ROOT=1"
    "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1" CACHE INTERNAL "the MPI tests' environment")
foreach(_ranks 1 2 3 4)
  add_test(NAME tms_tests_mpi_np${_ranks}
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${_ranks} ${MPIEXEC_PREFLAGS}
                   $<TARGET_FILE:tms_tests_mpi> ${MPIEXEC_POSTFLAGS})
  set_tests_properties(tms_tests_mpi_np${_ranks} PROPERTIES LABELS mpi PROCESSORS 2 TIMEOUT 900
                       ENVIRONMENT "${TMS_MPI_TEST_ENVIRONMENT}")
endforeach()

# tms-fire under mpiexec (fire_mpi.cpp): 1 and 3 ranks give the same bytes, the .pvtu pieces, a 2-rank
# run stopped by SIGTERM to one rank and resumed on 3, bad input. Registered once tms-fire's target
# exists (examples/ is configured after tests/).
add_executable(tms_fire_mpi fire_mpi.cpp)
target_include_directories(tms_fire_mpi PRIVATE "${PROJECT_SOURCE_DIR}/tests/app")
target_link_libraries(tms_fire_mpi PRIVATE tms::tms)
tms_target_warnings(tms_fire_mpi)
set(TMS_PLAIN_FIRE "${PROJECT_SOURCE_DIR}/build/bin/tms-fire" CACHE FILEPATH
    "a tms-fire built without MPI that tms_fire_mpi compares with (where it exists)")
function(tms_add_fire_mpi_test)
  if(NOT TARGET tms_example_fast_firing)
    message(STATUS "tms-fire is not built: its MPI test is skipped")
    return()
  endif()
  # The host build's tms-fire (the test command's build/, as CI makes it before this one), compared with
  # where it exists.
  add_test(NAME tms_fire_mpi
           COMMAND tms_fire_mpi ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:tms_example_fast_firing> "${PROJECT_BINARY_DIR}/tests/mpi/fire"
                   "${TMS_PLAIN_FIRE}")
  set_tests_properties(tms_fire_mpi PROPERTIES LABELS mpi PROCESSORS 2 TIMEOUT 900 ENVIRONMENT "${TMS_MPI_TEST_ENVIRONMENT}")
endfunction()
cmake_language(DEFER DIRECTORY "${PROJECT_SOURCE_DIR}" CALL tms_add_fire_mpi_test)
