// tms/config.hpp: the one portability header. Every macro of tms is defined here and carries the
// TMS_ prefix. Physics headers include this and nothing backend-specific.
#pragma once

#define TMS_VERSION_MAJOR 0
#define TMS_VERSION_MINOR 1
#define TMS_VERSION_PATCH 0
#define TMS_VERSION_STRING "0.1.0"

// Host/device annotation for functions that run inside kernels on every backend.
#if defined(__CUDACC__) || defined(__HIPCC__)
#define TMS_HD __host__ __device__
#define TMS_DEVICE_COMPILE 1
#else
#define TMS_HD
#define TMS_DEVICE_COMPILE 0
#endif

// 1 in the code compiled for a GPU (nvcc's device pass), 0 in code for host cores: for host-only tuning
// inside kernels that every backend compiles (the same results either way).
#if defined(__CUDA_ARCH__) || defined(__HIP_DEVICE_COMPILE__)
#define TMS_GPU_CODE 1
#else
#define TMS_GPU_CODE 0
#endif

// 1 where host code may compute two doubles at once in the lanes of one SSE2 register
// (tms/core/detail/two_lanes.hpp): code for host cores from GCC or Clang on x86-64 (which always has SSE2);
// 0 in GPU code and elsewhere, where the scalar paths run (the same bits either way).
#if !TMS_GPU_CODE && defined(__SSE2__) && (defined(__GNUC__) || defined(__clang__))
#define TMS_TWO_LANES 1
#else
#define TMS_TWO_LANES 0
#endif

// Forced inlining for the small evaluators called per contact and per particle.
#if defined(__CUDACC__)
#define TMS_INLINE __forceinline__
#elif defined(__GNUC__) || defined(__clang__)
#define TMS_INLINE inline __attribute__((always_inline))
#else
#define TMS_INLINE inline
#endif

// A lambda that captures by value and runs on the device of the backend that calls it.
// nvcc needs --extended-lambda for this (the tms::cuda target adds it).
#if defined(__CUDACC__)
#define TMS_LAMBDA [=] __host__ __device__
#else
#define TMS_LAMBDA [=]
#endif

// Restrict-qualified pointers in kernels (views never alias within one kernel's outputs).
#if defined(__CUDACC__) || defined(__GNUC__) || defined(__clang__)
#define TMS_RESTRICT __restrict__
#else
#define TMS_RESTRICT
#endif
