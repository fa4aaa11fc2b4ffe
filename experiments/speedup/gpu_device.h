// The GPU the speedup table ran on and what the render kernel gets from it: the FP32 peak (SM
// count x FP32 lanes per SM x 2, an FMA being two flops, x the peak SM clock) and the kernel's
// registers and theoretical occupancy. Without the CUDA backend or a usable GPU, `available` is
// false and `description` says why (the probe's line).
#pragma once

#include "cuda/render_cuda.h" // the types only: it compiles without nvcc

#include <optional>

namespace speedup {

using GpuDevice = cuda_backend::Device;
using KernelOccupancy = cuda_backend::KernelResources;

// cuda_backend::probe(), or why there is none in a build without CUDA.
GpuDevice probe_gpu();

// The render kernel's registers and local memory, and the theoretical occupancy of one block
// shape from the CUDA occupancy API (cuda_backend::kernel_resources). Absent without a usable
// GPU.
std::optional<KernelOccupancy>
kernel_occupancy(int block_x, int block_y, cuda_backend::Build build = cuda_backend::Build::Exact);

// FP32 lanes per SM by compute capability (CUDA Programming Guide, arithmetic instruction
// throughput): 64 on sm_60, sm_70/72/75 and sm_80 (A100), 128 on sm_61/62 and on sm_86 and
// later (Ampere consumer, Ada, Hopper, Blackwell); 0 where unknown.
int fp32_lanes_per_sm(int cc_major, int cc_minor);

// GFLOP/s; 0 where a figure is unknown.
double fp32_peak_gflops(const GpuDevice& d);

} // namespace speedup
