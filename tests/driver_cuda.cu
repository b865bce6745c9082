// The doctest main for the CUDA backend under nvcc: runs every case in tests/cases/*.hpp with
// TMS_TEST_BACKENDS = tms::Cuda, on the GPU.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <tms/backend/cuda.hpp>

#define TMS_TEST_BACKENDS tms::Cuda
#include "tms_test_cases.hpp"
