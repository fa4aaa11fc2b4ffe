// The CUDA backend's host interface: one thread per pixel running the marcher's own
// render_pixel() (the paper's Algorithm 1), with the Program's header in constant memory. No SDF,
// shading or sampling code lives in cuda/; it comes from marcher/ through MARCH_HD.
//
// This header has no CUDA types, so the rest of marchlab compiles without nvcc. When the
// build has no CUDA, or the machine no GPU or driver, probe() says so and render_cuda throws
// CudaError with one clear line.
#pragma once

#include "image/view.h"
#include "marcher/frame.h"
#include "marcher/march.h"
#include "marcher/program.h"

#include <stdexcept>
#include <string>

namespace cuda_backend {

// Why there is no CUDA backend in a build configured without nvcc (render_cuda.cu is then not
// compiled, but this header still is).
inline constexpr const char* kNotBuilt =
    "this build has no CUDA backend (nvcc was not found when it was configured)";

class CudaError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct Device {
    bool available = false;
    std::string description; // "NVIDIA H100 80GB HBM3, compute 9.0, driver 13.0", or why not
    // For peak-throughput estimates (experiments/speedup); 0 when not available.
    int sm_count = 0;
    int clock_khz = 0; // peak SM clock
    int cc_major = 0, cc_minor = 0;
};

// Whether a CUDA device can be used, and which (device 0). Never throws.
Device probe();

struct Block {
    int x = 8, y = 8; // threads per block; the paper's best was 8x8
};

// Which compilation of the kernel runs (cuda/CMakeLists.txt). Exact: the one every image of
// marchlab is made with: no fused multiply-adds (--fmad=false), IEEE division and square root,
// denormals kept, so its images equal the CPU's up to the math libraries' last bits. Fast: the
// same source under nvcc's --use_fast_math (fused multiply-adds, approximate division, square
// root and transcendentals, denormals flushed to zero), with code for compute capability 9.0
// and later only (sm_90, and compute_90 PTX that later GPUs compile; on others it throws
// CudaError saying so); timed beside the exact one in the speedup table, which states how far
// its images are from the CPU's.
enum class Build { Exact, Fast };
inline const char* build_name(Build b) {
    return b == Build::Fast ? "fast" : "exact";
}

struct Timing {
    double kernel_ms = 0.0; // CUDA events around the render kernel alone
    double total_ms = 0.0;  // including uploads, downloads, allocation
};

// The render kernel's resources as the compiler fixed them, and what they allow for one block
// shape, from the CUDA runtime (cudaFuncGetAttributes, the occupancy API): the theoretical
// occupancy ncu reports, available where ncu is not. Throws CudaError.
struct KernelResources {
    int registers = 0;         // per thread
    int local_bytes = 0;       // local memory per thread (the marcher's evaluation stack)
    int max_block_threads = 0; // the largest block this kernel launches with
    int blocks_per_sm = 0;     // resident blocks of this shape per SM; 0 if it cannot launch
    double theoretical_occupancy_pct = 0.0; // resident warps over the SM's maximum
};
KernelResources kernel_resources(Block block, Build build = Build::Exact);

// Renders into host planes (the same contract as render_cpu, settings and size included).
// Throws CudaError.
Timing render_cuda(const marcher::Program& prog, const marcher::MarchParams& mp,
                   const marcher::RenderSettings& settings, const image::View& host_out,
                   Block block = {}, Build build = Build::Exact);

} // namespace cuda_backend
