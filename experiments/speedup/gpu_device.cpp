#include "experiments/speedup/gpu_device.h"

#include "cuda/render_cuda.h"

namespace speedup {

GpuDevice probe_gpu() {
    GpuDevice g;
#ifdef MARCHLAB_HAVE_CUDA
    const cuda_backend::Device d = cuda_backend::probe();
    g.available = d.available, g.description = d.description;
    g.sm_count = d.sm_count, g.clock_khz = d.clock_khz;
    g.cc_major = d.cc_major, g.cc_minor = d.cc_minor;
#else
    g.description = cuda_backend::kNotBuilt;
#endif
    return g;
}

std::optional<KernelOccupancy> kernel_occupancy(int block_x, int block_y, std::string* why) {
#ifdef MARCHLAB_HAVE_CUDA
    try {
        if (const cuda_backend::Device d = cuda_backend::probe(); !d.available) {
            if (why) *why = d.description;
            return std::nullopt;
        }
        const cuda_backend::KernelResources r = cuda_backend::kernel_resources({block_x, block_y});
        return KernelOccupancy{r.registers, r.local_bytes, r.max_block_threads, r.blocks_per_sm,
                               r.theoretical_occupancy_pct};
    } catch (const cuda_backend::CudaError& e) {
        if (why) *why = e.what();
    }
#else
    (void)block_x, (void)block_y;
    if (why) *why = cuda_backend::kNotBuilt;
#endif
    return std::nullopt;
}

int fp32_lanes_per_sm(int major, int minor) {
    if (major == 6) return minor == 0 ? 64 : 128;
    if (major == 7) return 64;
    if (major == 8) return minor == 0 ? 64 : 128;
    if (major >= 9) return 128;
    return 0;
}

double fp32_peak_gflops(const GpuDevice& d) {
    return double(d.sm_count) * fp32_lanes_per_sm(d.cc_major, d.cc_minor) * 2.0 *
           double(d.clock_khz) * 1e-6;
}

} // namespace speedup
