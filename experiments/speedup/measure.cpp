#include "experiments/speedup/measure.h"

#include "cuda/render_cuda.h"
#include "marcher/render_cpu.h"

#include <vector>

namespace speedup {
namespace {

// A colour plane of the settings' size, and the view the renderers write through.
struct ColourPlane {
    std::vector<float> rgb;
    image::View view;
    explicit ColourPlane(const marcher::RenderSettings& s)
        : rgb(3 * size_t(s.width) * size_t(s.height)) {
        view.width = s.width, view.height = s.height, view.rgb = rgb.data();
    }
};

} // namespace

Timings time_cpu(const marcher::Program& prog, const marcher::MarchParams& mp,
                 const marcher::RenderSettings& settings, int threads, int runs,
                 std::int64_t* steps) {
    ColourPlane plane(settings);
    marcher::CpuOptions opt;
    opt.threads = threads;
    Timings t;
    for (int i = 0; i < runs; ++i) {
        const marcher::RenderStats st = marcher::render_cpu(prog, mp, settings, plane.view, opt);
        t.samples.push_back(st.seconds);
        if (steps) *steps = st.steps;
    }
    return t;
}

Timings time_gpu(const marcher::Program& prog, const marcher::MarchParams& mp,
                 const marcher::RenderSettings& settings, int block_x, int block_y, int runs) {
#ifdef MARCHLAB_HAVE_CUDA
    ColourPlane plane(settings);
    const cuda_backend::Block block{block_x, block_y};
    try {
        // Warm-up: module loading, and an idle GPU's clock ramp (an H100 idles at a few hundred
        // MHz), which one small render does not outlast.
        const auto t0 = std::chrono::steady_clock::now();
        do {
            cuda_backend::render_cuda(prog, mp, settings, plane.view, block);
        } while (std::chrono::steady_clock::now() - t0 < kGpuWarmup);
        Timings t;
        for (int i = 0; i < runs; ++i)
            t.samples.push_back(
                cuda_backend::render_cuda(prog, mp, settings, plane.view, block).kernel_ms);
        return t;
    } catch (const cuda_backend::CudaError& e) {
        throw GpuError(e.what());
    }
#else
    (void)prog, (void)mp, (void)settings, (void)block_x, (void)block_y, (void)runs;
    throw GpuError(std::string("CUDA backend: ") + cuda_backend::kNotBuilt);
#endif
}

} // namespace speedup
