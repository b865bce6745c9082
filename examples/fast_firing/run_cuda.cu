// run_cuda.cu: tms-fire's simulation part on the CUDA backend (nvcc). Only fire_app.hpp, which has no
// toml++ (toml++ does not compile under nvcc 13); the scenario arrives resolved from main.cpp's TU.
#include <cuda_runtime.h>

#include <stdexcept>
#include <string>

#include <tms/backend/cuda.hpp>

#include "fire_app.hpp"
#include "run_cuda.hpp"

namespace fire {

namespace {

// A clear message instead of a failure deep in the first kernel launch or allocation.
void require_gpu() {
  int count = 0;
  const cudaError_t e = cudaGetDeviceCount(&count);
  if (e != cudaSuccess)
    throw std::runtime_error(std::string("--backend cuda: no usable CUDA GPU (cudaGetDeviceCount: ") + cudaGetErrorName(e) +
                             ": " + cudaGetErrorString(e) + "); run on a machine with an NVIDIA GPU and driver, or use "
                             "--backend openmp");
  if (count < 1)
    throw std::runtime_error("--backend cuda: no CUDA GPU found (cudaGetDeviceCount = 0); use --backend openmp");
}

}  // namespace

int run_cuda(const Options& opt, const tms::Scenario& sc, const std::string& resolved) {
  if (!opt.dry_run) require_gpu();  // the dry run never touches the GPU
  return run_backend(tms::Cuda{}, opt, sc, resolved);
}

}  // namespace fire
