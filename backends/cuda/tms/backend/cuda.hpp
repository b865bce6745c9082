// tms/backend/cuda.hpp: the GPU backend over Thrust/CCCL. Storage is thrust::device_vector, kernels
// are thrust::for_each over a counting iterator with device lambdas (TMS_LAMBDA).
//
// Compiled by nvcc it runs on the GPU. Compiled by a host compiler with
// -DTHRUST_DEVICE_SYSTEM=THRUST_DEVICE_SYSTEM_OMP the same code runs on Thrust's OpenMP device
// system, which is how CI (no GPU) executes the CUDA path's logic.
#pragma once

#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <thrust/copy.h>
#include <thrust/device_vector.h>
#include <thrust/execution_policy.h>
#include <thrust/for_each.h>
#include <thrust/functional.h>
#include <thrust/iterator/counting_iterator.h>
#include <thrust/reduce.h>
#include <thrust/scan.h>
#include <thrust/sort.h>
#include <thrust/transform_reduce.h>

#include "tms/config.hpp"
#include "tms/core/schedule.hpp"

namespace tms {

struct Cuda {
#if defined(__CUDACC__) && THRUST_DEVICE_SYSTEM == THRUST_DEVICE_SYSTEM_CUDA
  static constexpr const char* name = "cuda";
#else
  static constexpr const char* name = "cuda(thrust-omp)";
#endif
  template <class T>
  using vector = thrust::device_vector<T>;
  // Memory bandwidth bounds a GPU step: evaluate each pair twice rather than store and re-read it.
  using schedule = FusedSchedule;
};

template <class T>
T* raw(thrust::device_vector<T>& v) { return thrust::raw_pointer_cast(v.data()); }
template <class T>
const T* raw(const thrust::device_vector<T>& v) { return thrust::raw_pointer_cast(v.data()); }

template <class T>
std::vector<T> to_host(const Cuda&, const thrust::device_vector<T>& v) {
  std::vector<T> h(v.size());
  if (!h.empty()) thrust::copy(v.begin(), v.end(), h.begin());
  return h;
}
template <class T>
void from_host(const Cuda&, const std::vector<T>& h, thrust::device_vector<T>& v) {
  v.resize(h.size());
  if (!h.empty()) thrust::copy(h.begin(), h.end(), v.begin());
}

#if defined(__CUDACC__) && THRUST_DEVICE_SYSTEM == THRUST_DEVICE_SYSTEM_CUDA
namespace detail {
// One element per thread, one copy of the body: thrust::for_each inlines the body twice (full and
// partial tiles) and the compiler may contract floating-point operations differently in each copy,
// which would make a result depend on where its index falls in a tile.
template <class F>
__global__ void for_each_index(std::size_t n, F f) {
  const std::size_t i = static_cast<std::size_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i < n) f(i);
}
inline void check_launch(const char* what) {
  const cudaError_t e = cudaGetLastError();
  if (e != cudaSuccess) throw std::runtime_error(std::string("tms::Cuda: ") + what + ": " + cudaGetErrorString(e));
}
}  // namespace detail

template <class F>
void parallel_for(const Cuda&, std::size_t n, F f) {
  if (n == 0) return;
  constexpr unsigned block = 256;
  const std::size_t grid = (n + block - 1) / block;
  detail::for_each_index<<<static_cast<unsigned>(grid), block>>>(n, f);
  detail::check_launch("kernel launch");
}
#else
template <class F>
void parallel_for(const Cuda&, std::size_t n, F f) {
  if (n == 0) return;
  thrust::for_each_n(thrust::device, thrust::counting_iterator<std::size_t>(0), n, f);
}
#endif

namespace detail {
template <class F>
struct AsDouble {
  F f;
  TMS_HD double operator()(std::size_t i) const { return static_cast<double>(f(i)); }
};
template <class F>
struct NegatedAsDouble {
  F f;
  TMS_HD double operator()(std::size_t i) const { return -static_cast<double>(f(i)); }
};
struct MaxOp {
  TMS_HD double operator()(double a, double b) const { return a < b ? b : a; }
};
}  // namespace detail

// Thrust/CUB reductions are run-to-run deterministic for a given size and device.
template <class F>
double reduce_sum(const Cuda&, std::size_t n, F f) {
  if (n == 0) return 0.0;
  return thrust::transform_reduce(thrust::device, thrust::counting_iterator<std::size_t>(0),
                                  thrust::counting_iterator<std::size_t>(n), detail::AsDouble<F>{f}, 0.0,
                                  thrust::plus<double>());
}

template <class F>
double reduce_max(const Cuda&, std::size_t n, F f) {
  if (n == 0) return -std::numeric_limits<double>::infinity();
  return thrust::transform_reduce(thrust::device, thrust::counting_iterator<std::size_t>(0),
                                  thrust::counting_iterator<std::size_t>(n), detail::AsDouble<F>{f},
                                  -std::numeric_limits<double>::infinity(), detail::MaxOp{});
}

template <class F>
double reduce_min(const Cuda& b, std::size_t n, F f) {
  return -reduce_max(b, n, detail::NegatedAsDouble<F>{f});
}

template <class T>
T exclusive_scan(const Cuda&, const thrust::device_vector<T>& in, thrust::device_vector<T>& out) {
  const std::size_t n = in.size();
  if (n == 0) {
    out.clear();
    return T{};
  }
  const T last = in[n - 1];
  if (&out != &in) out.resize(n);
  thrust::exclusive_scan(thrust::device, in.begin(), in.end(), out.begin());
  return static_cast<T>(out[n - 1] + last);
}

template <class K, class V>
void stable_sort_by_key(const Cuda&, thrust::device_vector<K>& keys, thrust::device_vector<V>& values) {
  thrust::stable_sort_by_key(thrust::device, keys.begin(), keys.end(), values.begin());
}

inline void fence(const Cuda&) {
#if defined(__CUDACC__) && THRUST_DEVICE_SYSTEM == THRUST_DEVICE_SYSTEM_CUDA
  const cudaError_t e = cudaDeviceSynchronize();
  if (e != cudaSuccess) throw std::runtime_error(std::string("tms::Cuda: ") + cudaGetErrorString(e));
#endif
}

}  // namespace tms
