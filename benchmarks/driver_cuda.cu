// The Google Benchmark main for the CUDA backend (nvcc): registers every benchmarks/cases/*.hpp with
// TMS_BENCH_BACKEND = tms::Cuda, and records the GPU in the benchmark context.
#include <benchmark/benchmark.h>
#include <cuda_runtime.h>

#include <string>

#include <tms/backend/cuda.hpp>

#include <tms/benchmark/packed_bed.hpp>

#define TMS_BENCH_BACKEND tms::Cuda
#define TMS_BENCH_BACKEND_NAME "cuda"
#include "tms_bench_cases.hpp"

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("tms_backend", TMS_BENCH_BACKEND_NAME);
  int device = 0;
  cudaDeviceProp prop{};
  if (cudaGetDevice(&device) == cudaSuccess && cudaGetDeviceProperties(&prop, device) == cudaSuccess) {
    benchmark::AddCustomContext("gpu", prop.name);
    benchmark::AddCustomContext("gpu_sm", std::to_string(prop.major) + std::to_string(prop.minor));
    benchmark::AddCustomContext("gpu_multiprocessors", std::to_string(prop.multiProcessorCount));
  } else {
    benchmark::AddCustomContext("gpu", "none found");
  }
  benchmark::AddCustomContext("tms_data_dir", tms::bench::data_dir());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
