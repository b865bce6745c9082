// tms/backend/cuda_device.hpp: which GPU a process's tms::Cuda runs on. tms::Cuda is stateless and
// allocates on the current CUDA device, so a process that shares a node with others (MPI ranks: one GPU
// per rank) chooses its device before it makes any tms::Cuda data:
//
//   const tms::distributed::Communicator world;
//   const tms::CudaDevice gpu = tms::select_cuda_device(tms::distributed::node_rank(world).rank);
//
// Device node_rank % (the GPUs this process sees) becomes current, so ranks on one node spread over its
// GPUs (and share them when there are more ranks than GPUs; CUDA_VISIBLE_DEVICES narrows the choice).
// Compiled over Thrust's OpenMP device system (no CUDA runtime) there is no device to choose: the
// returned CudaDevice says so and nothing is set.
#pragma once

#include <stdexcept>
#include <string>

#include "tms/backend/cuda.hpp"  // THRUST_DEVICE_SYSTEM

#if defined(__CUDACC__) && THRUST_DEVICE_SYSTEM == THRUST_DEVICE_SYSTEM_CUDA
#include <cuda_runtime.h>
#endif

namespace tms {

struct CudaDevice {
  int index = -1;       // the device made current; -1: none (Thrust's OpenMP device system)
  int count = 0;        // the GPUs this process sees
  std::string name;     // the device's name ("NVIDIA H100 80GB HBM3"), or what runs tms::Cuda instead
  std::string pci_bus;  // its PCI bus id ("0000:1b:00.0"); empty without a device
  // "GPU 0 of 2 (NVIDIA H100 80GB HBM3, PCI 0000:1b:00.0)", or the name alone without a device.
  std::string describe() const {
    if (index < 0) return name;
    return "GPU " + std::to_string(index) + " of " + std::to_string(count) + " (" + name + ", PCI " + pci_bus + ")";
  }
};

// Makes device node_rank % count current and returns it; throws std::runtime_error, with the CUDA
// runtime's words, when this process sees no usable GPU (no device, no driver, a driver too old).
inline CudaDevice select_cuda_device(int node_rank) {
  if (node_rank < 0) throw std::invalid_argument("tms::select_cuda_device: node_rank = " + std::to_string(node_rank) + "; allowed: >= 0");
  CudaDevice d;
#if defined(__CUDACC__) && THRUST_DEVICE_SYSTEM == THRUST_DEVICE_SYSTEM_CUDA
  const auto fail = [](const char* call, cudaError_t e) {
    throw std::runtime_error(std::string("no usable CUDA GPU (") + call + ": " + cudaGetErrorName(e) + ": " + cudaGetErrorString(e) +
                             ")");
  };
  if (const cudaError_t e = cudaGetDeviceCount(&d.count); e != cudaSuccess) fail("cudaGetDeviceCount", e);
  if (d.count < 1) throw std::runtime_error("no CUDA GPU found (cudaGetDeviceCount = 0)");
  d.index = node_rank % d.count;
  if (const cudaError_t e = cudaSetDevice(d.index); e != cudaSuccess) fail("cudaSetDevice", e);
  cudaDeviceProp p{};
  if (const cudaError_t e = cudaGetDeviceProperties(&p, d.index); e != cudaSuccess) fail("cudaGetDeviceProperties", e);
  d.name = p.name;
  char bus[32] = {};
  if (cudaDeviceGetPCIBusId(bus, static_cast<int>(sizeof bus), d.index) == cudaSuccess) d.pci_bus = bus;
#else
  d.name = "Thrust's OpenMP device system (the host: no GPU chosen)";
#endif
  return d;
}

}  // namespace tms
