#include "experiments/speedup/gpu_device.h"

namespace speedup {

GpuDevice probe_gpu() {
#ifdef MARCHLAB_HAVE_CUDA
    return cuda_backend::probe();
#else
    GpuDevice g;
    g.description = cuda_backend::kNotBuilt;
    return g;
#endif
}

std::optional<KernelOccupancy> kernel_occupancy(int block_x, int block_y,
                                                cuda_backend::Build build) {
#ifdef MARCHLAB_HAVE_CUDA
    if (!cuda_backend::probe().available) return std::nullopt;
    try {
        return cuda_backend::kernel_resources({block_x, block_y}, build);
    } catch (const cuda_backend::CudaError&) {
        return std::nullopt;
    }
#else
    (void)block_x, (void)block_y, (void)build;
    return std::nullopt;
#endif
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
