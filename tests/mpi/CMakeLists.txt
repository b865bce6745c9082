# tests/mpi: the distributed layer (tms::mpi) in one doctest program, run by ctest under mpiexec with
# 1, 2, 3 and 4 ranks (oversubscribed on a 2-core machine: one OpenMP thread per rank). Every rank
# compares its results with a plain one-rank Simulation, bit for bit.
add_executable(tms_tests_mpi test_distributed.cpp)
target_include_directories(tms_tests_mpi PRIVATE "${PROJECT_SOURCE_DIR}/tests")
target_link_libraries(tms_tests_mpi PRIVATE tms::mpi tms::openmp doctest::doctest)
tms_target_warnings(tms_tests_mpi)

# Open MPI refuses more ranks than cores, and root, unless told (CI runs as root on 2 cores); other
# MPIs ignore these variables.
set(_tms_mpi_environment "OMP_NUM_THREADS=1" "OMPI_MCA_rmaps_base_oversubscribe=1" "OMPI_ALLOW_RUN_AS_ROOT=1"
    "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
foreach(_ranks 1 2 3 4)
  add_test(NAME tms_tests_mpi_np${_ranks}
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${_ranks} ${MPIEXEC_PREFLAGS}
                   $<TARGET_FILE:tms_tests_mpi> ${MPIEXEC_POSTFLAGS})
  set_tests_properties(tms_tests_mpi_np${_ranks} PROPERTIES LABELS mpi PROCESSORS 2 TIMEOUT 900
                       ENVIRONMENT "${_tms_mpi_environment}")
endforeach()
