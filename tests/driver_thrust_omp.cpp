// The doctest main for the CUDA backend's source compiled by the host compiler over Thrust's OpenMP
// device system (tms::cuda_on_cpu): the CUDA path's logic, checked on a machine without a GPU.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <tms/backend/cuda.hpp>

#if !defined(THRUST_DEVICE_SYSTEM) || THRUST_DEVICE_SYSTEM != THRUST_DEVICE_SYSTEM_OMP
#error "driver_thrust_omp.cpp must be compiled with -DTHRUST_DEVICE_SYSTEM=THRUST_DEVICE_SYSTEM_OMP"
#endif

#define TMS_TEST_BACKENDS tms::Cuda
#include "tms_test_cases.hpp"
