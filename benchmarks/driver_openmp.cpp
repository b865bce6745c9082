// The Google Benchmark main for the OpenMP backend: registers every benchmarks/cases/*.hpp with
// TMS_BENCH_BACKEND = tms::OpenMP. Run as build/bin/tms_bench_openmp [--benchmark_filter=...].
#include <benchmark/benchmark.h>
#include <omp.h>

#include <string>

#include <tms/backend/openmp.hpp>

#include <tms/benchmark/packed_bed.hpp>

#define TMS_BENCH_BACKEND tms::OpenMP
#define TMS_BENCH_BACKEND_NAME "openmp"
#include "tms_bench_cases.hpp"

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("tms_backend", TMS_BENCH_BACKEND_NAME);
  benchmark::AddCustomContext("omp_max_threads", std::to_string(omp_get_max_threads()));
  benchmark::AddCustomContext("tms_data_dir", tms::bench::data_dir());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
