// The MPI suite on the host (tests/mpi/distributed_cases.hpp): every case on the OpenMP backend and,
// where the CCCL headers are found (tms::cuda_on_cpu), on the CUDA backend's source over Thrust's OpenMP
// device system, so that the CUDA path's staging through the host and its bits on N ranks are checked
// without a GPU.
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#if defined(THRUST_DEVICE_SYSTEM)
#if THRUST_DEVICE_SYSTEM != THRUST_DEVICE_SYSTEM_OMP
#error "test_distributed.cpp runs tms::Cuda over Thrust's OpenMP system only: -DTHRUST_DEVICE_SYSTEM=THRUST_DEVICE_SYSTEM_OMP"
#endif
#define TMS_MPI_TEST_CUDA
#define TMS_MPI_TEST_BACKENDS tms::OpenMP, tms::Cuda
#else
#define TMS_MPI_TEST_BACKENDS tms::OpenMP
#endif
#include "mpi/distributed_cases.hpp"

int main(int argc, char** argv) { return tms_test::run_distributed_cases(argc, argv); }
