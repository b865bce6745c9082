// tms/backend/cuda.hpp: the GPU backend over Thrust/CCCL. Storage is thrust::device_vector, kernels
// are thrust::for_each over a counting iterator with device lambdas (TMS_LAMBDA).
//
// Compiled by nvcc it runs on the GPU. Compiled by a host compiler with
// -DTHRUST_DEVICE_SYSTEM=THRUST_DEVICE_SYSTEM_OMP the same code runs on Thrust's OpenMP device
// system, which is how CI (no GPU) executes the CUDA path's logic.
#pragma once

#include <cstddef>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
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

#include "tms/concepts.hpp"
#include "tms/config.hpp"
#include "tms/schedule/schedule.hpp"

// Threads per particle in tms::Cuda's default (fused) schedule: 1, 2, 4, ... 32. A build-wide setting
// (CMake: -DTMS_CUDA_FUSED_LANES=N, on every target that links tms::cuda): every translation unit of a
// program must see the same value.
#ifndef TMS_CUDA_FUSED_LANES
#define TMS_CUDA_FUSED_LANES 2
#endif

namespace tms {

struct Cuda {
#if defined(__CUDACC__) && THRUST_DEVICE_SYSTEM == THRUST_DEVICE_SYSTEM_CUDA
  static constexpr const char* name = "cuda";
#else
  static constexpr const char* name = "cuda(thrust-omp)";
#endif
  template <class T>
  using vector = thrust::device_vector<T>;
  // Evaluate each pair twice rather than store and re-read it, with the pass's registers capped at 128
  // (256 threads x 2 blocks per SM: 16 resident warps instead of 8), and TMS_CUDA_FUSED_LANES threads
  // per particle (default 2; results are the same bits for every lane count). Measured against the
  // other shapes by the BM_*_<shape> benchmarks; benchmarks/RESULTS.md has the numbers.
  using schedule = BasicFusedSchedule<LaunchShape<256, 2, TMS_CUDA_FUSED_LANES>>;
};

// raw(v) for device vectors (tms/core/execution.hpp).
template <class T, class A>
struct raw_access<thrust::device_vector<T, A>> {
  static T* get(thrust::device_vector<T, A>& v) { return thrust::raw_pointer_cast(v.data()); }
  static const T* get(const thrust::device_vector<T, A>& v) { return thrust::raw_pointer_cast(v.data()); }
};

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
// The same with __launch_bounds__: at most Threads per block, and registers capped so that MinBlocks
// blocks fit on one multiprocessor (heavy kernels trade registers for resident warps).
template <unsigned Threads, unsigned MinBlocks, class F>
__global__ void __launch_bounds__(Threads, MinBlocks) for_each_index_bounded(std::size_t n, F f) {
  const std::size_t i = static_cast<std::size_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i < n) f(i);
}
inline void check_launch(const char* what) {
  const cudaError_t e = cudaGetLastError();
  if (e != cudaSuccess) throw std::runtime_error(std::string("tms::Cuda: ") + what + ": " + cudaGetErrorString(e));
}
}  // namespace detail

template <class F, unsigned Threads, unsigned MinBlocks, unsigned Lanes>
void parallel_for(const Cuda&, std::size_t n, F f, LaunchShape<Threads, MinBlocks, Lanes>) {
  if (n == 0) return;
  const std::size_t grid = (n + Threads - 1) / Threads;
  if constexpr (MinBlocks == 0) detail::for_each_index<<<static_cast<unsigned>(grid), Threads>>>(n, f);
  else detail::for_each_index_bounded<Threads, MinBlocks><<<static_cast<unsigned>(grid), Threads>>>(n, f);
  detail::check_launch("kernel launch");
}
// 256 threads per block, no register request.
template <class F>
void parallel_for(const Cuda& b, std::size_t n, F f) {
  parallel_for(b, n, f, LaunchShape<>{});
}

// Lanes consecutive threads of a warp per item (tms/concepts.hpp: parallel_for_lanes).
template <unsigned Lanes>
struct WarpLanes {
  static constexpr unsigned size = Lanes;
  unsigned lane;  // rank within the item
  unsigned mask;  // the item's lanes within the warp
  TMS_HD TMS_INLINE unsigned rank() const { return lane; }
  // Lane `source`'s value (double, int or bool) in every lane of the item.
  template <class T>
  TMS_HD TMS_INLINE T broadcast(T x, unsigned source) const {
#if defined(__CUDA_ARCH__)
    if constexpr (std::is_same_v<T, bool>) return __shfl_sync(mask, static_cast<int>(x), source, Lanes) != 0;
    else return __shfl_sync(mask, x, source, Lanes);
#else
    (void)source;
    return x;
#endif
  }
};

template <unsigned Lanes>
struct lanes_of<Cuda, Lanes> {
  using type = WarpLanes<Lanes>;
};

namespace detail {
// All lanes of an item exist or none does (Lanes divides the warp size and the block size), so every
// shuffle of WarpLanes::broadcast has its full mask.
template <unsigned Threads, unsigned MinBlocks, unsigned Lanes, class F>
__global__ void __launch_bounds__(Threads, MinBlocks > 0 ? MinBlocks : 1) for_each_item_lanes(std::size_t n, F f) {
  const std::size_t t = static_cast<std::size_t>(blockIdx.x) * Threads + threadIdx.x;
  const std::size_t i = t / Lanes;
  const unsigned lane = static_cast<unsigned>(t % Lanes);
  const unsigned mask = Lanes == 32 ? 0xffffffffu : ((1u << Lanes) - 1u) << ((threadIdx.x % 32u) & ~(Lanes - 1u));
  if (i < n) f(i, WarpLanes<Lanes>{lane, mask});
}
}  // namespace detail

template <class F, unsigned Threads, unsigned MinBlocks, unsigned Lanes>
void parallel_for_lanes(const Cuda&, std::size_t n, F f, LaunchShape<Threads, MinBlocks, Lanes>) {
  if (n == 0) return;
  const std::size_t grid = (n * Lanes + Threads - 1) / Threads;
  detail::for_each_item_lanes<Threads, MinBlocks, Lanes><<<static_cast<unsigned>(grid), Threads>>>(n, f);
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
// The larger of a and b, NaN if either is NaN (whatever the order the reduction pairs them in).
struct MaxOp {
  TMS_HD double operator()(double a, double b) const {
    if (a != a) return a;
    if (b != b) return b;
    return a < b ? b : a;
  }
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

#if defined(__CUDACC__) && THRUST_DEVICE_SYSTEM == THRUST_DEVICE_SYSTEM_CUDA
namespace detail {
// An order-preserving map of doubles onto 64-bit unsigned integers (negative values mirrored below the
// positive ones, every NaN, whatever its sign bit, at the top), so that a maximum over doubles is an
// atomicMax over integers: exact, the same whatever order the updates land in, and NaN if any is.
__device__ inline unsigned long long ordered_bits(double x) {
  if (x != x) return ~0ull;
  const unsigned long long b = static_cast<unsigned long long>(__double_as_longlong(x));
  return (b >> 63) ? ~b : (b | 0x8000000000000000ull);
}
inline double from_ordered_bits(unsigned long long u) {
  const unsigned long long b = (u >> 63) ? (u & 0x7fffffffffffffffull) : ~u;
  double x;
  std::memcpy(&x, &b, sizeof x);
  return x;
}
// Block-wide maximum of f(i) over a grid-stride range, then one atomicMax per block.
template <unsigned Threads, class F>
__global__ void __launch_bounds__(Threads) max_kernel(std::size_t n, F f, unsigned long long* out) {
  unsigned long long m = 0;  // below every mapped double
  const std::size_t stride = static_cast<std::size_t>(gridDim.x) * Threads;
  for (std::size_t i = static_cast<std::size_t>(blockIdx.x) * Threads + threadIdx.x; i < n; i += stride) {
    const unsigned long long v = ordered_bits(static_cast<double>(f(i)));
    m = v > m ? v : m;
  }
  for (int offset = 16; offset > 0; offset /= 2) {
    const unsigned long long o = __shfl_down_sync(0xffffffffu, m, offset);
    m = o > m ? o : m;
  }
  __shared__ unsigned long long warp_max[Threads / 32];
  if (threadIdx.x % 32 == 0) warp_max[threadIdx.x / 32] = m;
  __syncthreads();
  if (threadIdx.x == 0) {
    for (unsigned w = 1; w < Threads / 32; ++w) m = warp_max[w] > m ? warp_max[w] : m;
    atomicMax(out, m);
  }
}
// One 8-byte device word and the multiprocessor count, set up on first use (the current device).
struct MaxScratch {
  unsigned long long* word = nullptr;
  int multiprocessors = 1;
  MaxScratch() {
    int device = 0;
    cudaGetDevice(&device);
    cudaDeviceGetAttribute(&multiprocessors, cudaDevAttrMultiProcessorCount, device);
    if (cudaMalloc(&word, sizeof *word) != cudaSuccess) throw std::runtime_error("tms::Cuda: reduce_max: cudaMalloc failed");
  }
};
}  // namespace detail

// Largest f(i): one kernel with a per-block atomicMax on the order-preserving bits (exact, so the result
// does not depend on the order of the blocks) and one 8-byte copy; no temporary allocation per call.
// A NaN anywhere gives NaN.
template <class F>
double reduce_max(const Cuda&, std::size_t n, F f) {
  if (n == 0) return -std::numeric_limits<double>::infinity();
  static detail::MaxScratch scratch;
  constexpr unsigned threads = 256;
  const std::size_t wanted = (n + threads - 1) / threads, most = 4 * static_cast<std::size_t>(scratch.multiprocessors);
  cudaMemsetAsync(scratch.word, 0, sizeof *scratch.word);
  detail::max_kernel<threads><<<static_cast<unsigned>(wanted < most ? wanted : most), threads>>>(n, f, scratch.word);
  detail::check_launch("reduce_max");
  unsigned long long u = 0;
  if (cudaMemcpy(&u, scratch.word, sizeof u, cudaMemcpyDeviceToHost) != cudaSuccess)
    throw std::runtime_error("tms::Cuda: reduce_max: copy of the result failed");
  return detail::from_ordered_bits(u);
}
#else
template <class F>
double reduce_max(const Cuda&, std::size_t n, F f) {
  if (n == 0) return -std::numeric_limits<double>::infinity();
  return thrust::transform_reduce(thrust::device, thrust::counting_iterator<std::size_t>(0),
                                  thrust::counting_iterator<std::size_t>(n), detail::AsDouble<F>{f},
                                  -std::numeric_limits<double>::infinity(), detail::MaxOp{});
}
#endif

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
