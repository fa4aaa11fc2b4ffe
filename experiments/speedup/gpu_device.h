// The GPU the speedup table ran on and what the render kernel gets from it: the FP32 peak (SM
// count x FP32 lanes per SM x 2, an FMA being two flops, x the peak SM clock) and the kernel's
// registers and theoretical occupancy. Without the CUDA backend or a usable GPU, `available` is
// false and `description` says why (the probe's line).
#pragma once

#include <optional>
#include <string>

namespace speedup {

struct GpuDevice {
    bool available = false;
    std::string description;
    int sm_count = 0, clock_khz = 0, cc_major = 0, cc_minor = 0;
};

GpuDevice probe_gpu();

// The render kernel's registers and local memory, and the theoretical occupancy of one block
// shape from the CUDA occupancy API (cuda_backend::kernel_resources). Absent without a usable
// GPU; `why` (if given) then says why.
struct KernelOccupancy {
    int registers = 0, local_bytes = 0, max_block_threads = 0, blocks_per_sm = 0;
    double theoretical_pct = 0.0;
};
std::optional<KernelOccupancy> kernel_occupancy(int block_x, int block_y,
                                                std::string* why = nullptr);

// FP32 lanes per SM by compute capability (CUDA Programming Guide, arithmetic instruction
// throughput): 64 on sm_60, sm_70/72/75 and sm_80 (A100), 128 on sm_61/62 and on sm_86 and
// later (Ampere consumer, Ada, Hopper, Blackwell); 0 where unknown.
int fp32_lanes_per_sm(int cc_major, int cc_minor);

// GFLOP/s; 0 where a figure is unknown.
double fp32_peak_gflops(const GpuDevice& d);

} // namespace speedup
