// MARCH_HD marks every function of the core that runs on both host and device.
//
// Under nvcc it becomes `__host__ __device__`, elsewhere nothing, so one source serves the CPU
// renderer and the CUDA kernels (the idea of pbrt-v4's PBRT_CPU_GPU). GLM is configured here so
// that its own functions are callable from device code too.
#pragma once

#if defined(__CUDACC__)
#define MARCH_HD __host__ __device__
#else
#define MARCH_HD
#endif

// For small functions called inside the batched interpreter's lane loops: a call left out of
// line clobbers memory as far as the vectoriser knows, so its loop cannot vectorise (GCC 12's
// -fopt-info-vec-missed shows it for sdPerlinSphere). Inlining is needed, not enough: the
// pyramid's loops, udTriangle inlined, still do not vectorise (eval_batch.h).
#if defined(__CUDACC__)
#define MARCH_INLINE __forceinline__
#elif defined(__GNUC__)
#define MARCH_INLINE [[gnu::always_inline]] inline
#else
#define MARCH_INLINE inline
#endif

#if defined(__CUDACC__)
#include <cuda.h> // GLM_FORCE_CUDA makes GLM skip it, but GLM's version check needs CUDA_VERSION
#ifndef GLM_FORCE_CUDA
#define GLM_FORCE_CUDA
#endif
#endif
#define GLM_FORCE_XYZW_ONLY // plain structs, no SIMD unions: identical layout on host and device

#include <glm/glm.hpp>
