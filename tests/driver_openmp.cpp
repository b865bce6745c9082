// The doctest main for the OpenMP backend: runs every case in tests/cases/*.hpp with
// TMS_TEST_BACKENDS = tms::OpenMP.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <tms/backend/openmp.hpp>

#define TMS_TEST_BACKENDS tms::OpenMP
#include "tms_test_cases.hpp"
