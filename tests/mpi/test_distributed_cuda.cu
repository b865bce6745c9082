// The MPI suite on the GPU (tests/mpi/distributed_cases.hpp under nvcc): every case on tms::Cuda, one
// GPU per rank (the rank on its node modulo the GPUs it sees; ranks share a GPU when there are more), MPI
// fed from host buffers. Built by the cuda preset with MPI (tms_tests_mpi_cuda); run on a GPU machine
// under mpiexec (scripts/gpu-mpi run: 1 and 2 ranks).
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#define TMS_MPI_TEST_CUDA
#define TMS_MPI_TEST_BACKENDS tms::Cuda
#include "mpi/distributed_cases.hpp"

int main(int argc, char** argv) { return tms_test::run_distributed_cases(argc, argv); }
